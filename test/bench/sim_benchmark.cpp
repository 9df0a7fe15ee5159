// One simulated millisecond of each rig, with its sensors, as the loop drives it: every
// sensor read, one drive write, one sync. Goal for the SRPAR: >= 2,000x faster than real time,
// i.e. <= 500 us per simulated millisecond.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "seactl/config/run_config.h"
#include "seactl/hal/sim/rotary_sim_backend.h"
#include "seactl/hal/sim/srpar_sim_backend.h"

namespace {

using namespace seactl;

void srpar_millisecond(benchmark::State& state, config::SimDriveModel drive) {
  const config::RunConfig rc =
      config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/srpar/run_open_loop.yaml");
  config::SimOptions o = rc.sim;
  o.substeps = static_cast<int>(state.range(0));
  o.drive_model = drive;
  o.command_delay = drive == config::SimDriveModel::kRig ? 1 : 0;
  hal::sim::SrparSimBackend hw(*rc.srpar, o);
  hw.configure_all();
  hw.activate_all();
  hw.drive().enable();
  std::uint64_t k = 0;
  for (auto _ : state) {
    hal::EncoderSample e;
    hal::PotentiometerSample p;
    hal::DriveStatus d;
    hw.motor_encoder().read(e);
    hw.spring_potentiometer()->read(p);
    hw.drive().read(d);
    hw.drive().write({60.0 * std::cos(3.14159 * 1e-3 * static_cast<double>(k++))});
    hw.sync();
    benchmark::DoNotOptimize(p.deflection);
  }
  state.counters["x_real_time"] = benchmark::Counter(1e-3 * static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
void BM_SrparSimulatedMillisecond(benchmark::State& state) {
  srpar_millisecond(state, config::SimDriveModel::kPaper);
}
BENCHMARK(BM_SrparSimulatedMillisecond)->Arg(10)->Arg(50);

// The default run's drive: the EPOS's current loop at 10 kHz and velocity loop at 1 kHz.
void BM_SrparRigDriveSimulatedMillisecond(benchmark::State& state) {
  srpar_millisecond(state, config::SimDriveModel::kRig);
}
BENCHMARK(BM_SrparRigDriveSimulatedMillisecond)->Arg(10);

void BM_RotarySimulatedMillisecond(benchmark::State& state) {
  const config::RunConfig rc =
      config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/fourbythree/run_open_loop.yaml");
  hal::sim::RotarySimBackend hw(*rc.rotary, rc.sim);
  hw.configure_all();
  hw.activate_all();
  hw.drive().enable();
  std::uint64_t k = 0;
  for (auto _ : state) {
    hal::EncoderSample m, l;
    hw.motor_encoder().read(m);
    hw.link_encoder()->read(l);
    hw.drive().write({8.0 * std::sin(3.14159 * 1e-3 * static_cast<double>(k++))});
    hw.sync();
    benchmark::DoNotOptimize(l.angle);
  }
  state.counters["x_real_time"] = benchmark::Counter(1e-3 * static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RotarySimulatedMillisecond);

}  // namespace

BENCHMARK_MAIN();
