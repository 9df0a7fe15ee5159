// The EPOS backend end to end over the unix hub against the virtual EPOS4 (hub and drive in
// threads of this process here; test/epos/epos_processes.sh runs them as processes): the run
// matches the simulated backend with one sample of measurement delay, every injected fault ends
// in the supervisor's safe stop within 3 cycles with its reason, start-up failures are named.
#include "seactl/hal/epos/epos_backend.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <thread>

#include "../support/epos_fault_cases.h"
#include "../support/virtual_rig.h"
#include "seactl/hal/backends.h"
#include "seactl/hal/can/can_hub.h"
#include "seactl/hal/canopen/frames.h"
#include "seactl/hal/epos/epos_objects.h"
#include "seactl/hal/epos/virtual_epos.h"
#include "seactl/loop/loop_observer.h"
#include "seactl/loop/supervisor.h"
#include "seactl/run/run_session.h"

namespace seactl {
namespace {

using hal::epos::VirtualEposFault;
using test::epos_config;
using test::VirtualRig;

config::RunConfig base_config(double duration) {
  return test::lockstep_run_config("srpar/run_paper.yaml", duration);
}

struct EposRun {
  run::RunSummary summary;
  hal::epos::EposLinkStats stats;
  std::uint64_t start_up_syncs = 0;  ///< the SYNCs homing and the home check sent
};

EposRun run_epos(const config::RunConfig& rc) {
  hal::epos::EposBackend backend(*rc.srpar, rc.epos, true);
  EposRun r;
  r.summary = run::run_session(rc, backend);
  r.stats = backend.stats();
  r.start_up_syncs = backend.home_report().syncs;
  return r;
}

/// The simulated backend with the CANopen path's one sample of measurement delay, 10 s.
run::RunSummary simulated_with_one_sample_of_delay() {
  config::RunConfig rc = base_config(10.0);
  // CANopen: the drive samples at SYNC k and applies at SYNC k the command computed from
  // SYNC k-1's sample: the simulated backend's one-sample measurement delay.
  rc.sim.measurement_delay = 1;
  return hal::run_rig(rc);
}

/// The tolerances of the comparison, derived in the first test below.
void expect_figures_match(const loop::RunFigures& a, const loop::RunFigures& b) {
  EXPECT_NEAR(a.force_tracking_rms_error, b.force_tracking_rms_error,
              0.02 * b.force_tracking_rms_error);
  EXPECT_NEAR(a.max_abs_spring_force, b.max_abs_spring_force, 0.03 * b.max_abs_spring_force);
  EXPECT_NEAR(a.max_abs_motor_velocity, b.max_abs_motor_velocity, 0.05 * b.max_abs_motor_velocity);
}

/// The drive's current as the master reports it (0x30D1 / 0x6078 in mA, to A) against what the
/// simulated backend's drive reports for the same run (issue 24: units on the rig's path; a
/// factor of 1000 on the current passed every test). Measured: RMS 12.297 (EPOS4 CSV) and
/// 12.308 (EPOS2 PVM) vs 12.139 A, 1.3 % apart for the reasons the tracking figures differ (the
/// noise draws one sample apart, the potentiometer's mV rounding); the peak is the drive's
/// 25 A current limit in all three runs, to the mA. Hence 3 % on the RMS (twice the measured
/// difference) and 1 % on the peak (the limit, with the 1 mA resolution of 0x30D1 / 0x6078
/// far inside it).
void expect_drive_current_matches(const char* what, const loop::RunFigures& a,
                                  const loop::RunFigures& b) {
  std::printf("[ measured ] %s vs sim: drive current RMS %.4f vs %.4f A, max %.4f vs %.4f A\n",
              what, a.rms_drive_current, b.rms_drive_current, a.max_abs_drive_current,
              b.max_abs_drive_current);
  EXPECT_NEAR(a.rms_drive_current, b.rms_drive_current, 0.03 * b.rms_drive_current);
  EXPECT_NEAR(a.max_abs_drive_current, b.max_abs_drive_current, 0.01 * b.max_abs_drive_current);
}

TEST(EposBackend, ForceTrackingMatchesTheSimulatedBackendWithOneSampleOfDelay) {
  // 10 s of the default run: RR-DMJLS impedance control, resistive then passive at 5 s.
  const run::RunSummary sim = simulated_with_one_sample_of_delay();
  ASSERT_EQ(sim.outcome, run::RunOutcome::kCompleted) << sim.stop_reason;

  VirtualRig rig(base_config(10.0));
  const EposRun epos = run_epos(epos_config(base_config(10.0), rig.spec()));
  ASSERT_EQ(epos.summary.outcome, run::RunOutcome::kCompleted) << epos.summary.stop_reason;
  EXPECT_EQ(epos.summary.figures.controlled_cycles, sim.figures.controlled_cycles);
  // Every cycle had its TPDOs (lock-step): nothing was missing or late.
  EXPECT_EQ(epos.stats.missing_cycles, 0u);
  EXPECT_EQ(epos.stats.late_tpdos, 0u);
  EXPECT_EQ(epos.stats.bus_load.frames, 4);
  EXPECT_LT(epos.stats.bus_load.load_worst_case, 0.5);
  // What differs: the potentiometer reaches the master in whole mV (the sim's 12-bit ADC step
  // is 1.22 mV: the extra rounding is at most 0.5 mV), the noise draws are one sample apart (the
  // drive's plant runs one SYNC ahead, the priming one), the mode switch comes one sample
  // earlier, the velocity command is rounded to 0.001 rpm. Measured (lock-step, deterministic):
  // RMS 12.91 vs 13.03 N, max |F_s| 93.5 vs 94.8 N, max |w_m| 110.0 vs 109.6 rad/s (13.04 N and
  // 111.4 rad/s before the home check's 0.1 s of SYNCs moved the noise draws). The RMS
  // error does not tell the delay apart (the sim without delay gives 13.01 N), the peak motor
  // velocity does: 90.6 rad/s without the delay, 21 % below. Hence 2 % on the RMS (the rounding
  // and noise effects, with room), 3 % on the peak force (a single-sample extreme of a
  // different noise draw), 5 % on the peak motor velocity (a quarter of what a missing sample
  // of delay would move it).
  const loop::RunFigures& a = epos.summary.figures;
  std::printf(
      "[ measured ] EPOS4 CSV vs sim: tracking %.2f vs %.2f N, max |F_s| %.1f vs %.1f N, max "
      "|w_m| %.1f vs %.1f rad/s\n",
      a.force_tracking_rms_error, sim.figures.force_tracking_rms_error, a.max_abs_spring_force,
      sim.figures.max_abs_spring_force, a.max_abs_motor_velocity,
      sim.figures.max_abs_motor_velocity);
  expect_figures_match(epos.summary.figures, sim.figures);
  expect_drive_current_matches("EPOS4 CSV", epos.summary.figures, sim.figures);
  EXPECT_FALSE(epos.summary.figures.has_ground_truth);  // a rig backend has no ground truth
  // The drive got every command before the SYNC that applies it.
  rig.stop_drive();
  const hal::epos::VirtualEposReport vr = rig.drive().report();
  EXPECT_EQ(vr.missed_rpdos, 0u);
  EXPECT_GE(vr.rpdos, epos.summary.cycles);
  // A normal stop: the master disarmed the drive's heartbeat consumer before its heartbeat
  // stopped, so the drive saw no dead master: no EMCY, and it ends switch on disabled.
  EXPECT_FALSE(vr.heartbeat_lost);
  EXPECT_EQ(vr.emcy_sent, 0u);
  EXPECT_EQ(rig.drive().state(), hal::canopen::cia402::State::kSwitchOnDisabled);
}

/// The cycle of the controller's first gain-row change and how many there were.
class ModeChanges final : public loop::LoopObserver {
 public:
  void on_cycle(const loop::CycleRecord& r) noexcept override {
    if (!r.controlled || !r.control.mode_changed) return;
    if (count++ == 0) first = r.timing.cycle;
  }
  std::uint64_t first = 0;
  int count = 0;
};

TEST(EposBackend, TheRigDesignMatchesTheSimulatedBackend) {
  // Issue 24, item 3: the product's own run (run_default.yaml: the rig design's RR-DMJLS gains,
  // the impedance law, the impedance detector choosing the gain row, the rig drive model; the
  // sim section's command_delay 1 is the CANopen sample the EPOS path has by itself) over the
  // EPOS backend against the simulated backend, 7 s: resistive, then passive from 5 s.
  const double duration = 7.0;
  config::RunConfig base = test::lockstep_run_config("srpar/run_default.yaml", duration);
  ModeChanges sim_modes, epos_modes;
  run::RunHooks sim_hooks, epos_hooks;
  sim_hooks.observers.push_back(&sim_modes);
  epos_hooks.observers.push_back(&epos_modes);
  const std::unique_ptr<hal::HardwareBackend> hw = hal::make_backend(base);
  const run::RunSummary sim = run::run_session(base, *hw, sim_hooks);
  ASSERT_EQ(sim.outcome, run::RunOutcome::kCompleted) << sim.stop_reason;
  VirtualRig rig(base);
  const config::RunConfig rc = epos_config(base, rig.spec());
  hal::epos::EposBackend backend(*rc.srpar, rc.epos, true);
  const run::RunSummary epos = run::run_session(rc, backend, epos_hooks);
  ASSERT_EQ(epos.outcome, run::RunOutcome::kCompleted) << epos.stop_reason;
  EXPECT_EQ(backend.stats().missing_cycles, 0u);
  const loop::RunFigures& a = epos.figures;
  const loop::RunFigures& b = sim.figures;
  std::printf(
      "[ measured ] rig design, EPOS4 CSV vs sim: tracking %.4f vs %.4f N, max |F_s| %.2f vs "
      "%.2f N, max |w_m| %.2f vs %.2f rad/s, drive current RMS %.4f vs %.4f A (max %.3f vs "
      "%.3f), command change RMS %.4f vs %.4f rad/s; mode changes %d vs %d, first at cycle %llu "
      "vs %llu\n",
      a.force_tracking_rms_error, b.force_tracking_rms_error, a.max_abs_spring_force,
      b.max_abs_spring_force, a.max_abs_motor_velocity, b.max_abs_motor_velocity,
      a.rms_drive_current, b.rms_drive_current, a.max_abs_drive_current, b.max_abs_drive_current,
      a.command_change_rms, b.command_change_rms, epos_modes.count, sim_modes.count,
      static_cast<unsigned long long>(epos_modes.first),
      static_cast<unsigned long long>(sim_modes.first));
  // What differs is what differs in ForceTrackingMatchesTheSimulatedBackendWithOneSampleOfDelay:
  // the potentiometer in whole mV (0.29 mV rms of rounding on its 0.5 mV of noise, so the
  // force's noise and the command's rise: tracking 1.384 vs 1.355 N, command change 0.974 vs
  // 0.904 rad/s, +2 % and +8 %), the noise draws one sample apart. Hence 15 % on the two
  // noise-borne figures, 5 % on the peak force (94.6 vs 96.2 N) and the drive current's RMS
  // (1.375 vs 1.351 A: a unit error of the current is off by orders), the same one gain-row
  // change, each detected within 30 cycles of its own switch (the virtual drive's patient
  // switches at its SYNC 5000, which the loop's cycle counts less the start-up's SYNCs:
  // measured 5 and 11 cycles after).
  //
  // The loop's delay is not checked here but on the open loop, which nothing confounds
  // (EposIdentification.OverCanopenTheDriveAndTheSpringReadAsOnTheSimulator, on this same run
  // file: 3.078 against the simulator's 3.100 samples). The peak motor velocity cannot tell it:
  // the drive measures the velocity from 2000 counts/rev differenced at its 1 kHz velocity loop
  // (one count a sample is 3.14 rad/s) through its 250 Hz low-pass, whose first step passes
  // a = 1 - exp(-2 pi 250 / 1000) = 0.792 of it: 2.49 rad/s. At the resistive-to-passive switch
  // the command peaks at 59.7-60.4 rad/s; the motor's true peak is 60.40 rad/s with the
  // simulator's sample of delay and 59.53 without it (0.87 apart, a third of a count), and the
  // measured peaks, 62.17 and 59.69 (EPOS: 59.69), are 2.49 apart: whether one more count fell
  // in one velocity sample. Hence the peak within one such step of the simulator's, plus 5 % of
  // its true peak: a velocity notation or unit off would be off by a factor of ten.
  config::RunConfig undelayed = base;
  undelayed.sim.command_delay = 0;
  const std::unique_ptr<hal::HardwareBackend> hw0 = hal::make_backend(undelayed);
  const run::RunSummary sim0 = run::run_session(undelayed, *hw0);
  std::printf(
      "[ measured ] max |w_m|: the simulator undelayed %.2f rad/s (true %.2f; delayed %.2f)\n",
      sim0.figures.max_abs_motor_velocity, sim0.figures.true_max_abs_motor_velocity,
      b.true_max_abs_motor_velocity);
  const SrparPlatform& platform = base.srpar->platform;
  const double velocity_sample = 1.0 / platform.rig_drive.velocity_loop_rate;
  const double one_count =
      2.0 * std::numbers::pi / static_cast<double>(platform.motor_encoder.counts_per_rev) /
      velocity_sample *
      (1.0 -
       std::exp(-2.0 * std::numbers::pi * platform.rig_drive.velocity_filter * velocity_sample));
  EXPECT_LE(std::abs(a.max_abs_motor_velocity - b.max_abs_motor_velocity),
            one_count + 0.05 * b.true_max_abs_motor_velocity);
  EXPECT_NEAR(a.force_tracking_rms_error, b.force_tracking_rms_error,
              0.15 * b.force_tracking_rms_error);
  EXPECT_NEAR(a.command_change_rms, b.command_change_rms, 0.15 * b.command_change_rms);
  EXPECT_NEAR(a.max_abs_spring_force, b.max_abs_spring_force, 0.05 * b.max_abs_spring_force);
  EXPECT_NEAR(a.rms_drive_current, b.rms_drive_current, 0.05 * b.rms_drive_current);
  ASSERT_EQ(epos_modes.count, 1);
  ASSERT_EQ(sim_modes.count, 1);
  const std::uint64_t sim_switch = 5000;
  const std::uint64_t epos_switch = sim_switch - backend.home_report().syncs;
  EXPECT_GE(sim_modes.first, sim_switch);
  EXPECT_LE(sim_modes.first, sim_switch + 30);
  EXPECT_GE(epos_modes.first, epos_switch);
  EXPECT_LE(epos_modes.first, epos_switch + 30);
}

TEST(EposBackend, Epos2InProfileVelocityModeRunsTheSameLoop) {
  // The EPOS2 path: PVM (mode 3), velocity in rpm, current in 0x6078 and the potentiometer in
  // 0x207C, and PVM's profile ramp written at configure. The same 10 s as above against the sim.
  const run::RunSummary sim = simulated_with_one_sample_of_delay();
  ASSERT_EQ(sim.outcome, run::RunOutcome::kCompleted) << sim.stop_reason;
  config::RunConfig epos2 = base_config(10.0);
  epos2.epos.device = config::EposDevice::kEpos2;  // the virtual drive has an EPOS2's dictionary
  VirtualRig rig(epos2);
  config::RunConfig rc = epos_config(base_config(10.0), rig.spec());
  rc.epos.device = config::EposDevice::kEpos2;
  rc.epos.velocity_notation = 0;  // rpm
  const EposRun epos = run_epos(rc);
  ASSERT_EQ(epos.summary.outcome, run::RunOutcome::kCompleted) << epos.summary.stop_reason;
  EXPECT_EQ(epos.stats.missing_cycles, 0u);
  EXPECT_EQ(epos.stats.late_tpdos, 0u);
  // The master wrote the platform's profile acceleration, in rpm/s (27,400 rad/s^2).
  const std::uint32_t expected_rpm_s = static_cast<std::uint32_t>(
      std::lround(rc.srpar->platform.drive.profile_acceleration * 60.0 / (2.0 * std::numbers::pi)));
  EXPECT_EQ(rig.drive().dictionary().get(hal::epos::od::kProfileAcceleration, 0), expected_rpm_s);
  EXPECT_EQ(rig.drive().dictionary().get(hal::epos::od::kProfileDeceleration, 0), expected_rpm_s);
  EXPECT_EQ(static_cast<std::int8_t>(
                rig.drive().dictionary().get(hal::epos::od::kModesOfOperationDisplay, 0)),
            3);
  // As the EPOS4 run, but the velocity command is rounded to whole rpm (0.105 rad/s, against
  // 0.001 rpm): on a force law whose K_2 is ~11-17 rad/s per N this is 0.01 N of force command
  // per sample, a fraction of the 0.5 mV potentiometer rounding the EPOS4 run already has; the
  // same tolerances hold.
  expect_figures_match(epos.summary.figures, sim.figures);
  const loop::RunFigures& a = epos.summary.figures;
  const loop::RunFigures& b = sim.figures;
  EXPECT_GT(a.rms_drive_current, 0.0);  // 0x6078 reached the master
  expect_drive_current_matches("EPOS2 PVM", a, b);
  std::printf("[ measured ] EPOS2 PVM vs sim: tracking %.3f vs %.3f N, max |F_s| %.1f vs %.1f N\n",
              a.force_tracking_rms_error, b.force_tracking_rms_error, a.max_abs_spring_force,
              b.max_abs_spring_force);
}

using test::EposFaultCase;

class EposFaults : public ::testing::TestWithParam<EposFaultCase> {};

TEST_P(EposFaults, EndInTheSafeStopWithinThreeCyclesWithTheirReason) {
  const EposFaultCase& c = GetParam();
  const VirtualEposFault f = hal::epos::parse_virtual_epos_fault(c.fault);
  VirtualRig rig(base_config(3.0), {f});
  config::RunConfig rc = epos_config(base_config(3.0), rig.spec());
  rc.epos.lockstep_window_ms = 20;  // a late TPDO (50 ms) is outside it
  const EposRun r = run_epos(rc);
  ASSERT_EQ(r.summary.outcome, run::RunOutcome::kFault) << c.fault << ": " << r.summary.stop_reason;
  EXPECT_TRUE(r.summary.fault_flags & c.expected_flag) << c.fault << ": " << r.summary.supervisor;
  EXPECT_EQ(r.summary.supervisor, c.reason) << c.fault;
  // SYNC n is the loop's cycle n - 2's (the first is sent before the loop, then those of homing
  // and the home check), and what the drive does at it the master reads in cycle n - 1: the
  // first cycle that can see the fault.
  ASSERT_GT(r.start_up_syncs, 0u);
  const std::uint64_t first_seen = f.at_sync - 1 - r.start_up_syncs;
  std::uint64_t within = 3;
  if (f.kind == VirtualEposFault::Kind::kHeartbeatLoss) {
    // The consumer fires heartbeat_timeout_ms after the last heartbeat, which came at most
    // drive_heartbeat_ms before the loss: within 3 cycles of that expiry.
    const std::uint64_t earliest =
        first_seen +
        static_cast<std::uint64_t>(rc.epos.heartbeat_timeout_ms - rc.epos.drive_heartbeat_ms);
    EXPECT_GE(r.summary.fault_cycle, earliest);
    within = static_cast<std::uint64_t>(rc.epos.drive_heartbeat_ms) + 3;
    EXPECT_LT(r.summary.fault_cycle, earliest + within) << c.fault;
  } else {
    EXPECT_GE(r.summary.fault_cycle, first_seen) << c.fault;
    EXPECT_LT(r.summary.fault_cycle, first_seen + within) << c.fault;
  }
  if (f.kind == VirtualEposFault::Kind::kEmcy) {
    EXPECT_EQ(r.stats.last_emcy_code, f.value);
    // The summary names the EPOS error (the backend's report).
    EXPECT_NE(r.summary.backend_report.find(
                  std::string(hal::canopen::emcy_name(static_cast<std::uint16_t>(f.value)))),
              std::string::npos)
        << r.summary.backend_report;
  }
  // The master sent the safe stop: the drive ended disabled.
  rig.stop_drive();
  EXPECT_NE(rig.drive().state(), hal::canopen::cia402::State::kOperationEnabled);
}

INSTANTIATE_TEST_SUITE_P(Injected, EposFaults, ::testing::ValuesIn(test::kEposFaultCases),
                         test::epos_fault_case_name);

TEST(EposBackend, AnSdoAbortAtConfigureNamesTheObjectAndTheCode) {
  VirtualRig rig(base_config(1.0), {hal::epos::parse_virtual_epos_fault("sdo-abort:0x60C2")});
  const EposRun r = run_epos(epos_config(base_config(1.0), rig.spec()));
  EXPECT_EQ(r.summary.outcome, run::RunOutcome::kStartFailed);
  EXPECT_NE(
      r.summary.stop_reason.find("epos_velocity_drive: configure failed (communication error): "
                                 "node 1: SDO abort 0x08000020 (data cannot be transferred or "
                                 "stored to the application) writing 0x60C2:01"),
      std::string::npos)
      << r.summary.stop_reason;
}

TEST(EposBackend, AVirtualDriveSimulatingAnotherPlantIsRefusedNamingIt) {
  // The drive simulates run_default.yaml's plant (the rig drive model), the master runs
  // run_paper.yaml (the paper's drive): the run would give figures of neither. Refused at boot.
  VirtualRig rig(test::lockstep_run_config("srpar/run_default.yaml", 1.0));
  const config::RunConfig rc = epos_config(base_config(1.0), rig.spec());
  ASSERT_NE(rc.plant_hash, test::lockstep_run_config("srpar/run_default.yaml", 1.0).plant_hash);
  const EposRun r = run_epos(rc);
  EXPECT_EQ(r.summary.outcome, run::RunOutcome::kStartFailed);
  EXPECT_NE(r.summary.stop_reason.find("node 1: the virtual drive simulates another plant"),
            std::string::npos)
      << r.summary.stop_reason;
  EXPECT_NE(r.summary.stop_reason.find("of run_default.yaml"), std::string::npos)
      << r.summary.stop_reason;
  EXPECT_NE(r.summary.stop_reason.find("this run file's plant is " + rc.plant_hash),
            std::string::npos)
      << r.summary.stop_reason;
  // The same run file's plant on both sides starts (the clock and the duration are not the plant).
  VirtualRig same(base_config(5.0));
  const EposRun ok = run_epos(epos_config(base_config(0.5), same.spec()));
  EXPECT_EQ(ok.summary.outcome, run::RunOutcome::kCompleted) << ok.summary.stop_reason;
}

TEST(EposBackend, ANodeThatNeverBootsIsNamed) {
  VirtualRig rig(base_config(1.0), {}, /*with_drive=*/false);
  config::RunConfig rc = epos_config(base_config(1.0), rig.spec());
  rc.epos.boot_timeout_ms = 100;
  rc.epos.boot_attempts = 2;
  const EposRun r = run_epos(rc);
  EXPECT_EQ(r.summary.outcome, run::RunOutcome::kStartFailed);
  EXPECT_NE(r.summary.stop_reason.find("node 1: no boot-up message within 100 ms of NMT reset "
                                       "communication (2 attempts)"),
            std::string::npos)
      << r.summary.stop_reason;
}

TEST(EposBackend, ABusWithoutHubIsNamed) {
  config::RunConfig rc = epos_config(base_config(1.0), "unix:/nonexistent/seactl.sock");
  const EposRun r = run_epos(rc);
  EXPECT_EQ(r.summary.outcome, run::RunOutcome::kStartFailed);
  EXPECT_NE(r.summary.stop_reason.find("unix:/nonexistent/seactl.sock: cannot connect to the hub"),
            std::string::npos)
      << r.summary.stop_reason;
}

// A drive power cycle in the loop is seen (a boot-up message: the read fails, the supervisor
// stops the rig), and the backend recovers through its lifecycle: error -> recover ->
// configure (boot-up, the whole SDO configuration again) -> activate -> enable, then the PDO
// exchange runs again. The run session itself does not restart a stopped rig on its own.
TEST(EposBackend, RecoversFromADrivePowerCycleThroughItsLifecycle) {
  const config::RunConfig base = base_config(1.0);
  VirtualRig rig(base, {hal::epos::parse_virtual_epos_fault("power-cycle@300")});
  const config::RunConfig rc = epos_config(base, rig.spec());
  hal::epos::EposBackend hw(*rc.srpar, rc.epos, true);
  ASSERT_EQ(hw.configure_all(), hal::HalStatus::kOk) << hw.error_detail();
  ASSERT_EQ(hw.activate_all(), hal::HalStatus::kOk) << hw.error_detail();
  ASSERT_EQ(hw.drive().enable(), hal::HalStatus::kOk) << hw.error_detail();
  hal::DriveStatus ds;
  hal::EncoderSample enc;
  const std::uint64_t start_up_syncs = hw.home_report().syncs;
  int lost_at = -1;
  for (int k = 0; k < 400 && lost_at < 0; ++k) {
    if (hw.drive().read(ds) == hal::HalStatus::kCommunicationError) lost_at = k;
    hw.drive().write({1.0});
    hw.sync();
  }
  // SYNC 300 is cycle 298's (less the start-up's SYNCs); the boot-up comes before its TPDOs
  // would, read in cycle 299.
  EXPECT_EQ(lost_at, 299 - static_cast<int>(start_up_syncs));
  for (hal::HardwareComponent* c : hw.components()) {
    c->mark_error();
    ASSERT_EQ(c->recover(), hal::HalStatus::kOk) << c->name();
  }
  ASSERT_EQ(hw.configure_all(), hal::HalStatus::kOk) << hw.error_detail();
  ASSERT_EQ(hw.activate_all(), hal::HalStatus::kOk) << hw.error_detail();
  ASSERT_EQ(hw.drive().enable(), hal::HalStatus::kOk) << hw.error_detail();
  for (int k = 0; k < 200; ++k) {
    ASSERT_EQ(hw.drive().read(ds), hal::HalStatus::kOk) << k;
    ASSERT_EQ(hw.motor_encoder().read(enc), hal::HalStatus::kOk) << k;
    EXPECT_EQ(ds.state, hal::DriveState::kEnabled) << k;
    hw.drive().write({1.0});
    hw.sync();
  }
  EXPECT_NEAR(ds.velocity, 1.0, 0.05);  // the re-enabled drive follows the command again
  hw.drive().disable();
  hw.deactivate_all();
}

// Issue 24 (one-sided checks): a command beyond the drive's limit goes out as the limit with
// its own sign, on both sides; a command inside goes out as it is. The target the virtual
// drive received (0x60FF, in the drive's velocity units) is compared with the one of a command
// at the limit, so that no unit is assumed. A clamp with the sign taken from the limit sends a
// negative command beyond the limit as the positive limit (the motor reverses); one that keeps
// the command's magnitude sends it unlimited.
TEST(EposBackend, ACommandBeyondTheDriveLimitGoesOutAsTheLimitWithItsSign) {
  const config::RunConfig base = base_config(1.0);
  struct Written {
    std::int32_t raw = 0;
    bool limited = false;
  };
  auto write = [&base](double times_the_limit) {
    Written w;
    VirtualRig rig(base);
    const config::RunConfig rc = epos_config(base, rig.spec());
    hal::epos::EposBackend hw(*rc.srpar, rc.epos, true);
    EXPECT_EQ(hw.configure_all(), hal::HalStatus::kOk) << hw.error_detail();
    EXPECT_EQ(hw.activate_all(), hal::HalStatus::kOk) << hw.error_detail();
    EXPECT_EQ(hw.drive().enable(), hal::HalStatus::kOk) << hw.error_detail();
    const double limit = hw.drive().command_limit();
    EXPECT_GT(limit, 0.0);
    hal::DriveStatus ds;
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(hw.drive().read(ds), hal::HalStatus::kOk) << k;
      EXPECT_EQ(hw.drive().write({times_the_limit * limit}), hal::HalStatus::kOk) << k;
      hw.sync();
    }
    EXPECT_EQ(hw.drive().read(ds), hal::HalStatus::kOk);
    w.limited = ds.command_limited;
    hw.drive().disable();
    hw.deactivate_all();  // over SDO: the last RPDO's target stays in the dictionary
    rig.stop_drive();
    w.raw = rig.drive().dictionary().get_signed(hal::epos::od::kTargetVelocity, 0);
    return w;
  };
  const Written at = write(1.0), above = write(3.0), below = write(-3.0), inside = write(-0.5);
  std::printf("[ measured ] 0x60FF at the limit %d, at 3x %d, at -3x %d, at -0.5x %d\n", at.raw,
              above.raw, below.raw, inside.raw);
  ASSERT_GT(at.raw, 0);
  EXPECT_FALSE(at.limited);
  EXPECT_TRUE(above.limited);
  EXPECT_TRUE(below.limited);
  EXPECT_FALSE(inside.limited);
  EXPECT_EQ(above.raw, at.raw);
  EXPECT_EQ(below.raw, -at.raw);
  // Half the limit, rounded to the drive's unit: within one unit of half the limit's.
  EXPECT_NEAR(inside.raw, -0.5 * at.raw, 1.0);
}

TEST(VirtualEpos, FaultSpecsAreParsedOrNamed) {
  const VirtualEposFault e = hal::epos::parse_virtual_epos_fault("emcy@2000:0x8611");
  EXPECT_EQ(e.kind, VirtualEposFault::Kind::kEmcy);
  EXPECT_EQ(e.at_sync, 2000u);
  EXPECT_EQ(e.value, 0x8611u);
  EXPECT_EQ(hal::epos::parse_virtual_epos_fault("drop-tpdo@5:3").value, 3u);
  EXPECT_THROW(hal::epos::parse_virtual_epos_fault("emcy@2000"), std::invalid_argument);
  EXPECT_THROW(hal::epos::parse_virtual_epos_fault("explode@1"), std::invalid_argument);
  EXPECT_THROW(hal::epos::parse_virtual_epos_fault("bus-off@1:3"), std::invalid_argument);
  EXPECT_THROW(hal::epos::parse_virtual_epos_fault("late-tpdo@x:3"), std::invalid_argument);
}

}  // namespace
}  // namespace seactl
