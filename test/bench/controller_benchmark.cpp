// One SRPAR controller step (estimate, detect, impedance, force law). Goal: median < 1 us.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "seactl/control/srpar_controller.h"

namespace {

using namespace seactl;

void run(benchmark::State& state, config::RunConfig rc) {
  SrparController c(*rc.srpar, rc.controller);
  SrparSensorReadings in{0.0, 0.0, 0.0};
  std::uint64_t k = 0;
  for (auto _ : state) {
    in.time = static_cast<double>(k) * 1e-3;
    in.motor_angle = 0.5 * std::sin(in.time);
    in.spring_deflection = 1e-4 * std::cos(3.0 * in.time);
    benchmark::DoNotOptimize(c.step(in).command);
    ++k;
  }
}

void BM_RrDmjlsImpedanceStep(benchmark::State& state) {
  run(state, config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/srpar/run_default.yaml"));
}
BENCHMARK(BM_RrDmjlsImpedanceStep)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
