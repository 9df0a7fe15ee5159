// The supervisor's watchdogs on whole runs (issue 22): the two loops that once buzzed to the
// end of their run now end in a named safe stop within a second of the onset, on both rigs;
// and no shipped run file of the simulated backend trips any of them, by the margin printed.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "../support/config_sandbox.h"
#include "seactl/config/discrete_filter_file.h"
#include "seactl/experiments/chirp_experiments.h"
#include "seactl/experiments/srpar_experiments.h"
#include "seactl/hal/backends.h"
#include "seactl/loop/supervisor.h"
#include "seactl/run/run_session.h"

namespace seactl::experiments {
namespace {

constexpr std::uint32_t kWatchdogFaults =
    loop::kFaultCurrentRms | loop::kFaultI2t | loop::kFaultOscillation | loop::kFaultTracking;

config::RunConfig load(const std::string& rel) {
  return config::load_run_config(std::string(SEACTL_CONFIG_DIR) + rel);
}

/// The stop a misbehaving loop must end in: a watchdog's, named, within 1 s of the onset (the
/// runs below misbehave from their first cycles: the onset is the start).
void expect_watchdog_stop(const run::RunSummary& s, const char* what) {
  std::printf("[ measured ] %s: %s at cycle %llu (%.3f s), %s\n", what,
              std::string(to_string(s.outcome)).c_str(),
              static_cast<unsigned long long>(s.fault_cycle),
              static_cast<double>(s.fault_cycle) * 1e-3, s.stop_reason.c_str());
  std::printf(
      "[ measured ]   current RMS %.2f A (window peak %.2f), I2t %.3f, command power above "
      "50 Hz %.1f %% (window share peak %.1f %% for %.3f s), at the current limit %.2f %%\n",
      s.figures.rms_drive_current, s.watchdog_peaks.current_rms, s.watchdog_peaks.i2t_load,
      100.0 * s.figures.command_power_above_50hz, 100.0 * s.watchdog_peaks.oscillation_share,
      s.watchdog_peaks.oscillation_over_time, 100.0 * s.figures.current_limited_time);
  EXPECT_EQ(s.outcome, run::RunOutcome::kFault) << what;
  EXPECT_NE(s.fault_flags & kWatchdogFaults, 0u) << what << ": " << s.supervisor;
  EXPECT_EQ(s.fault_flags & ~(kWatchdogFaults | loop::kStopRequested), 0u)
      << what << ": another limit first: " << s.supervisor;
  EXPECT_LE(s.fault_cycle, 1000u) << what;
  EXPECT_NE(s.stop_reason.find(std::string(loop::fault_name(s.fault_flags))), std::string::npos);
}

TEST(WatchdogStops, PaperEq53OnTheRigDriveWithTheCanOpenDelay) {
  // run_hinf_paper.yaml with sim.drive_model: rig and sim.command_delay: 1: 12.4 A RMS against
  // 5.77 A rated and 59 % of the command's power above 50 Hz when it ran its 10 s
  // (HinfRig.PaperEq53OnTheHarshPlantChattersAtTheCurrentLimit keeps that record).
  config::RunConfig rc = load("/srpar/run_hinf_paper.yaml");
  rc.sim.drive_model = config::SimDriveModel::kRig;
  rc.sim.command_delay = 1;
  rc.supervisor.watchdogs.stop = true;  // the file's 'report' is for the paper's drive only
  prepare_experiment(rc, "watchdog_hinf_paper_rig");
  expect_watchdog_stop(record_srpar_run(rc).run, "Eq. 53, rig drive, delay 1");
}

TEST(WatchdogStops, TheRigDesignOnASpringThreeTimesStiffer) {
  // The shipped rig design (its gain table designed for K_s = 320 kN/m) on a rig whose spring
  // is 3 times stiffer, the platform's K_s changed and the table kept (as a test may: a run
  // file would be refused by the table's inputs_hash). Measured with the watchdogs reporting:
  // x2.45 and x2.5 stay stable (1.9 A RMS, 6.5-7 % of the command's power above 50 Hz), x2.6
  // limit-cycles after ~2 s (the oscillation watchdog stops it at 2.34 s), x3 from the start.
  config::RunConfig rc = load("/srpar/run_default.yaml");
  rc.srpar->platform.spring_stiffness *= 3.0;
  prepare_experiment(rc, "watchdog_stiff_spring");
  expect_watchdog_stop(record_srpar_run(rc).run, "rig design, K_s x3");
}

TEST(WatchdogStops, TheRotaryCascadeOnAPlantItWasNotTunedFor) {
  // The rotary joint's cascade tuned (Tables 1-8's rules) for the joint file's motor, run on a
  // joint whose motor inertia is a tenth of it and whose torque comes two samples late: the
  // inner velocity loop's gain is ten times the tuned one and rings. (The rules' margins hold
  // for a spring 0.2-20 times the file's and a motor inertia 0.3-3 times: tried, no trip.)
  // The controller comes from one configuration, the simulated plant from another.
  config::RunConfig rc = load("/fourbythree/run_default.yaml");
  config::RunConfig plant = rc;
  plant.rotary->joint.motor_inertia *= 0.1;
  plant.sim.command_delay = 2;
  const auto backend = hal::make_backend(plant);
  rc.loop.clock = config::ClockKind::kSimulated;
  rc.telemetry.enabled = false;
  expect_watchdog_stop(run::run_session(rc, *backend), "rotary cascade, plant J_m x0.1, delay 2");
}

/// Every shipped run file of the simulated backend, on the simulated clock: completed, no
/// watchdog tripped (in report mode neither), with the margins printed.
void expect_no_trip(const std::string& rel) {
  config::RunConfig rc = load(rel);
  if (rc.backend != config::BackendKind::kSim) return;
  rc.loop.clock = config::ClockKind::kSimulated;
  rc.telemetry.enabled = false;
  const auto backend = hal::make_backend(rc);
  const run::RunSummary s = run::run_session(rc, *backend);
  const loop::WatchdogPeaks& p = s.watchdog_peaks;
  const loop::WatchdogLimits& l = s.watchdog_limits;
  std::printf(
      "[ measured ] %-32s %s: current RMS %.2f / %.2f A, I2t %.3f / %.2f, oscillation %.3f / "
      "%.2f s, tracking %.3g (%.3f s beyond %.3g)\n",
      rel.c_str(), l.stop ? "stop" : "report", p.current_rms, l.current_rms_limit, p.i2t_load,
      l.i2t_limit, p.oscillation_over_time, l.oscillation_window, p.tracking_error,
      p.tracking_over_time, l.tracking_bound);
  if (!l.stop) return;  // the paper's idealized drive: its trips are its record (README)
  EXPECT_EQ(s.outcome, run::RunOutcome::kCompleted) << rel << ": " << s.stop_reason;
  EXPECT_EQ(p.tripped, 0u) << rel;
}

TEST(WatchdogStops, NoShippedRunTripsThem) {
  for (const char* rig : {"/srpar", "/fourbythree"}) {
    for (const auto& e :
         std::filesystem::directory_iterator(std::string(SEACTL_CONFIG_DIR) + rig)) {
      const std::string name = e.path().filename().string();
      if (name.starts_with("run_") && e.path().extension() == ".yaml") {
        expect_no_trip(std::string(rig) + "/" + name);
      }
    }
  }
}

// A legitimate excitation is no limit cycle: the small-signal force chirp to 40 Hz on the
// product (README), whose command carries most of its power at 30-40 Hz at the sweep's end,
// trips no watchdog in any mode (a second-order 50 Hz high-pass tripped it at 36 Hz).
TEST(WatchdogStops, TheProductsSmallSignalChirpTo40HzTripsNone) {
  const config::RunConfig base =
      config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/srpar/run_default.yaml");
  experiments::ChirpOptions o;
  o.f_end = 40.0;
  o.amplitude = 5.0;
  for (OperationMode m : kAllOperationModes) {
    const experiments::ForceChirpReport r = experiments::experiment_force_chirp(base, m, o);
    EXPECT_TRUE(r.completed()) << mode_name(m) << ": " << r.run.stop_reason;
    EXPECT_EQ(r.run.watchdog_peaks.tripped, 0u) << mode_name(m);
    EXPECT_LT(r.run.watchdog_peaks.oscillation_share, r.run.watchdog_limits.oscillation_share)
        << mode_name(m);
    std::printf(
        "[ measured ] chirp 5 N to 40 Hz, %s: oscillation share peak %.3f of %.2f, "
        "I2t %.3f\n",
        std::string(mode_name(m)).c_str(), r.run.watchdog_peaks.oscillation_share,
        r.run.watchdog_limits.oscillation_share, r.run.watchdog_peaks.i2t_load);
  }
}

}  // namespace
}  // namespace seactl::experiments
