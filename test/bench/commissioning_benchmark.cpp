// Commissioning one SRPAR rig (issue 21's goal: identification and design in under 30 s): the
// identification run against the simulated rig on the simulated clock (as fast as the machine
// allows; on a rig it takes its run's real time, the counter rig_s: the experiment, not the
// computation), then the design from its file: the identification file read and checked,
// the RR-DMJLS recursion (Eqs. 41-46), the modes' Kalman filters, the rows the runtime holds,
// the closed loop's mean-square stability. The rotary joint's too: its identification over the
// trapezoid, the tuning rules on the measured link (with both loops' margins, as design tune
// prints them), and its verify (the run and the files' joint simulated). A report, not a test:
// these machines are noisy.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "seactl/config/identification_file.h"
#include "seactl/config/rrdmjls_design_config.h"
#include "seactl/config/rrdmjls_rig_rows.h"
#include "seactl/config/run_config.h"
#include "seactl/config/srpar_platform.h"
#include "seactl/control/mjls_stability.h"
#include "seactl/control/rrdmjls_design.h"
#include "seactl/control/sea_loop_analysis.h"
#include "seactl/experiments/drive_identification.h"
#include "seactl/experiments/rotary_identification.h"
#include "seactl/experiments/rotary_verification.h"

namespace {

using namespace seactl;

const std::string kConfig = SEACTL_CONFIG_DIR;

config::RunConfig identification_run() {
  config::RunConfig rc = config::load_run_config(kConfig + "/srpar/run_default.yaml");
  rc.loop.clock = config::ClockKind::kSimulated;
  rc.telemetry.enabled = false;
  return rc;
}

/// What `seactl identify --out` writes, once, in a file of this process's own.
const std::filesystem::path& identification_file() {
  static const std::filesystem::path p = [] {
    const config::RunConfig rc = identification_run();
    const experiments::DriveIdentificationOptions o;
    const std::filesystem::path f =
        std::filesystem::temp_directory_path() /
        ("seactl_commissioning_bench_" + std::to_string(getpid()) + ".yaml");
    std::ofstream(f) << experiments::identification_yaml(experiments::identify_srpar(rc, o), rc, o);
    return f;
  }();
  return p;
}

/// `seactl design rrdmjls --identified`: returns the design's mean-square spectral radius.
double design_from(const std::filesystem::path& id_file) {
  const std::string design_file = kConfig + "/srpar/design_rrdmjls_rig.yaml";
  const config::RrDmjlsDesign shipped = config::load_rrdmjls_design(design_file);
  const config::SrparIdentificationFile id = config::load_srpar_identification(
      id_file, config::load_srpar_platform(shipped.platform_file));
  const config::RrDmjlsDesign d = config::load_rrdmjls_design(design_file, nullptr, nullptr, &id);
  const RrDmjlsSolution sol = solve_rrdmjls(d.problem);
  bool converged = false;
  const std::vector<Eigen::MatrixXd> kalman = config::rig_kalman_gains(d, converged);
  const RrDmjlsRigRows rows = config::rig_rows(d, sol, kalman);
  benchmark::DoNotOptimize(rows.delay);
  return closed_loop_mean_square_stability(d.problem, sol.k).reduced_radius;
}

void BM_IdentifySrparRig(benchmark::State& state) {
  const config::RunConfig rc = identification_run();
  const experiments::DriveIdentificationOptions o;
  double rig_s = 0.0;
  for (auto _ : state) {
    const experiments::SrparIdentification id = experiments::identify_srpar(rc, o);
    benchmark::DoNotOptimize(id.equivalent_delay_samples);
    rig_s = id.record.run.simulated_time;
  }
  state.counters["rig_s"] = rig_s;
}
BENCHMARK(BM_IdentifySrparRig)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_DesignFromIdentification(benchmark::State& state) {
  const std::filesystem::path& f = identification_file();
  for (auto _ : state) benchmark::DoNotOptimize(design_from(f));
}
BENCHMARK(BM_DesignFromIdentification)->Unit(benchmark::kMillisecond)->Iterations(3);

/// The whole path, as a lab runs it for a new rig: identify, write, design.
void BM_IdentifyAndDesignOneRig(benchmark::State& state) {
  const config::RunConfig rc = identification_run();
  const experiments::DriveIdentificationOptions o;
  const std::filesystem::path f =
      std::filesystem::temp_directory_path() /
      ("seactl_commissioning_bench_whole_" + std::to_string(getpid()) + ".yaml");
  for (auto _ : state) {
    std::ofstream(f) << experiments::identification_yaml(experiments::identify_srpar(rc, o), rc, o);
    benchmark::DoNotOptimize(design_from(f));
  }
  std::filesystem::remove(f);
}
BENCHMARK(BM_IdentifyAndDesignOneRig)->Unit(benchmark::kMillisecond)->Iterations(3);

config::RunConfig rotary_run() {
  config::RunConfig rc = config::load_run_config(kConfig + "/fourbythree/run_default.yaml");
  rc.loop.clock = config::ClockKind::kSimulated;
  rc.telemetry.enabled = false;
  return rc;
}

/// The rotary joint as a lab commissions it: identify, then the rules' gains and margins for the
/// measured J_l, J_m, f_m and h (design tune --identified).
void BM_IdentifyAndTuneRotaryJoint(benchmark::State& state) {
  const config::RunConfig rc = rotary_run();
  double rig_s = 0.0;
  for (auto _ : state) {
    const experiments::RotaryIdentification id = experiments::identify_rotary(rc);
    const RotaryJointLinearModel m{id.motor.inertia.value, id.link.inertia.value,
                                   id.motor.viscous.value, rc.rotary->joint.spring_stiffness,
                                   id.link.damping.value};
    LoopSampling s;
    s.sampled = true;
    s.sample_time = rc.sample_time();
    s.delay_samples = 1;
    s.velocity_cutoff = rc.controller.rotary.velocity_cutoff;
    const CascadeRobustness r =
        analyse_cascade(m, rc.controller.rotary.cascade.velocity_crossover, s);
    benchmark::DoNotOptimize(r.gains.kp_v);
    rig_s = id.run.simulated_time;
  }
  state.counters["rig_s"] = rig_s;
}
BENCHMARK(BM_IdentifyAndTuneRotaryJoint)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_VerifyRotaryJoint(benchmark::State& state) {
  const config::RunConfig rc = rotary_run();
  double rig_s = 0.0;
  for (auto _ : state) {
    const experiments::RotaryVerificationReport r = experiments::verify_rotary(rc);
    benchmark::DoNotOptimize(r.pass);
    rig_s = r.run.simulated_time;
  }
  state.counters["rig_s"] = rig_s;
}
BENCHMARK(BM_VerifyRotaryJoint)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::filesystem::remove(identification_file());
  return 0;
}
