// The rotary joint's EPOS4 in Cyclic Synchronous Torque (mode 10) end to end over the unix hub
// against the virtual EPOS4's rotary personality (hub and drive in threads of this process;
// test/epos/epos_rotary_processes.sh runs them as processes): the trapezoid matches the
// simulated backend with one sample of command delay, the per-mille units round trip, the
// quick stop takes the torque away, every injected fault ends in the safe stop within 3 cycles,
// a drive whose motor data disagree with the joint file is named at configure.
#include "seactl/hal/epos/epos_torque_axis.h"

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <string>

#include "../support/epos_fault_cases.h"
#include "../support/virtual_rig.h"
#include "seactl/experiments/trapezoid_experiment.h"
#include "seactl/hal/backends.h"
#include "seactl/hal/canopen/frames.h"
#include "seactl/hal/canopen/sdo_client.h"
#include "seactl/hal/epos/epos_backend.h"
#include "seactl/hal/epos/epos_objects.h"
#include "seactl/loop/supervisor.h"
#include "seactl/run/run_session.h"

namespace seactl {
namespace {

using hal::epos::VirtualEposFault;
using test::epos_config;
using test::VirtualRig;

/// The default rotary run: the PD-PI cascade on Sec. 4's trapezoid, the 2 kg disk at 3 s.
config::RunConfig base_config(double duration) {
  return test::lockstep_run_config("fourbythree/run_default.yaml", duration);
}

struct TorqueRun {
  run::RunSummary summary;
  experiments::TrapezoidFigures trapezoid;
  hal::epos::EposLinkStats stats;
};

TorqueRun run_with_metrics(const config::RunConfig& rc, hal::HardwareBackend& hw) {
  experiments::TrapezoidMetrics metrics;
  run::RunHooks hooks;
  hooks.observers.push_back(&metrics);
  TorqueRun r;
  r.summary = run::run_session(rc, hw, hooks);
  r.trapezoid = metrics.figures();
  return r;
}

TorqueRun run_epos(const config::RunConfig& rc) {
  hal::epos::EposBackend backend(*rc.rotary, rc.epos, true);
  TorqueRun r = run_with_metrics(rc, backend);
  r.stats = backend.stats();
  return r;
}

/// The simulated backend with the CANopen path's delay: the drive applies at SYNC k+1 the
/// command computed from SYNC k's sample, which is the sim's command_delay 1.
TorqueRun simulated_with_command_delay(double duration, int delay) {
  config::RunConfig rc = base_config(duration);
  rc.sim.command_delay = delay;
  const std::unique_ptr<hal::HardwareBackend> hw = hal::make_backend(rc);
  return run_with_metrics(rc, *hw);
}

TEST(EposTorqueAxis, PdoLayoutIsFourFramesAndUnder50PercentAt1Mbit) {
  config::EposOptions o;
  o.node_id = 1;
  const auto pdos = hal::epos::torque_axis_pdos(o);
  ASSERT_EQ(pdos.size(), 3u);
  EXPECT_EQ(pdos[0].bytes(), 4u);  // controlword + target torque
  EXPECT_EQ(pdos[1].bytes(), 8u);  // statusword + position actual + torque actual
  EXPECT_EQ(pdos[2].bytes(), 8u);  // link encoder + velocity actual
  const hal::canopen::BusLoad load = hal::canopen::cycle_bus_load(pdos, 1e-3, 1e6);
  EXPECT_EQ(load.frames, 4);
  // SYNC 47, RPDO 47 + 32, two TPDOs 47 + 64 each: 348 bits.
  EXPECT_EQ(load.bits_nominal, 348);
  EXPECT_LT(load.load_worst_case, 0.5);
  std::printf("[ measured ] CST layout: %d frames, %d bits (%d stuffed), %.1f %% (%.1f %%)\n",
              load.frames, load.bits_nominal, load.bits_worst_case, 100.0 * load.load_nominal,
              100.0 * load.load_worst_case);
}

TEST(EposTorqueAxis, TorqueUnitsArePerMilleOfTheMotorRatedTorqueThroughTheGear) {
  const config::RunConfig rc = base_config(1.0);
  const hal::epos::TorqueUnits u = hal::epos::TorqueUnits::of(rc.rotary->joint);
  // joint1.yaml: N = 100, 0x6076 = 0.2 N m: one per mille is 0.02 N m at theta.
  EXPECT_DOUBLE_EQ(u.per_mille, 0.02);
  EXPECT_EQ(u.rated_torque_unm, 200000u);  // 0x6076 is in uN m (maxon's DCF)
  EXPECT_EQ(u.to_target(1.0), 50);
  EXPECT_EQ(u.to_target(1.013), 51);
  EXPECT_EQ(u.to_target(-40.0), -2000);  // the drive's limit
  EXPECT_EQ(u.to_target(1e9), 32767);    // clamped, never wrapped
  EXPECT_DOUBLE_EQ(u.amperes_per_torque, 1.0 / (100.0 * 0.05));
}

TEST(EposTorqueAxis, TrapezoidMatchesTheSimulatedBackendWithOneSampleOfCommandDelay) {
  // 7 s of the default rotary run: 0 -> 1.5708 -> 0 rad with the 0.5 kg disk, the 2 kg disk at
  // 3 s (the gains rescheduled in the loop).
  const TorqueRun sim = simulated_with_command_delay(7.0, 1);
  ASSERT_EQ(sim.summary.outcome, run::RunOutcome::kCompleted) << sim.summary.stop_reason;
  const TorqueRun undelayed = simulated_with_command_delay(7.0, 0);
  ASSERT_EQ(undelayed.summary.outcome, run::RunOutcome::kCompleted);
  VirtualRig rig(base_config(7.0));
  const TorqueRun epos = run_epos(epos_config(base_config(7.0), rig.spec()));
  ASSERT_EQ(epos.summary.outcome, run::RunOutcome::kCompleted) << epos.summary.stop_reason;
  EXPECT_EQ(epos.summary.figures.controlled_cycles, sim.summary.figures.controlled_cycles);
  EXPECT_EQ(epos.stats.missing_cycles, 0u);
  EXPECT_EQ(epos.stats.late_tpdos, 0u);
  EXPECT_EQ(epos.stats.bus_load.frames, 4);
  EXPECT_LT(epos.stats.bus_load.load_worst_case, 0.5);
  EXPECT_FALSE(epos.summary.figures.has_ground_truth);
  const experiments::TrapezoidFigures& a = epos.trapezoid;
  const experiments::TrapezoidFigures& b = sim.trapezoid;
  const loop::RunFigures& fa = epos.summary.figures;
  const loop::RunFigures& fb = sim.summary.figures;
  std::printf(
      "[ measured ] CST vs sim (command delay 1): |e|_p %.7f vs %.7f rad, |e|_v %.6f vs %.6f "
      "rad/s, c_e %.5f vs %.5f N m, max |e|_p %.7f vs %.7f rad, max |tau| %.3f vs %.3f N m, "
      "tau_s vs J_l q_d'' RMS %.5f vs %.5f N m, max |tau_s| %.4f vs %.4f N m, max |w_m| %.5f vs "
      "%.5f rad/s\n",
      a.mean_abs_position_error, b.mean_abs_position_error, a.mean_abs_velocity_error,
      b.mean_abs_velocity_error, a.control_effort, b.control_effort, a.max_abs_position_error,
      b.max_abs_position_error, a.max_abs_torque, b.max_abs_torque, fa.force_tracking_rms_error,
      fb.force_tracking_rms_error, fa.max_abs_spring_force, fb.max_abs_spring_force,
      fa.max_abs_motor_velocity, fb.max_abs_motor_velocity);
  const experiments::TrapezoidFigures& c = undelayed.trapezoid;
  std::printf(
      "[ measured ] sim without the delay: |e|_p %.6f rad, |e|_v %.5f rad/s, c_e %.5f N m, "
      "max |e|_p %.6f rad, tau_s vs J_l q_d'' RMS %.4f N m\n",
      c.mean_abs_position_error, c.mean_abs_velocity_error, c.control_effort,
      c.max_abs_position_error, undelayed.summary.figures.force_tracking_rms_error);
  // What differs is only the drive's units: the torque reaches the plant rounded to 1 per mille
  // (0.02 N m at theta), the velocity actual to 10^-3 rpm (it feeds no law); encoder counts,
  // timing, the payload change and the gains are the same. Measured (lock-step, deterministic):
  // |e|_p 0.006209 vs 0.006209 rad, |e|_v 0.01892 vs 0.01892 rad/s, max |e|_p 0.020445 both,
  // tau_s RMS 4.9392 vs 4.9390 N m, max |w_m| 1.0372 vs 1.0371 rad/s: within 2e-4. A
  // missing sample of delay moves them by 0.7 % (tau_s RMS) to 2.9 % (max |e|_p): 0.2 % holds
  // the rounding with a margin of 10 and tells the delay apart by 3.5x at least (asserted below
  // on the undelayed sim). The control effort and the peak torque see the rounding itself
  // (c_e 0.21510 vs 0.21409 N m, +0.5 %: at most one quantum, 9 %, per sample; max |tau| 14.136
  // vs 14.072 N m, +3 quanta): 2 % and 1 %.
  constexpr double kTight = 0.002;
  const auto near = [](double x, double ref, double rel) {
    return std::abs(x - ref) <= rel * std::abs(ref);
  };
  EXPECT_TRUE(near(a.mean_abs_position_error, b.mean_abs_position_error, kTight));
  EXPECT_TRUE(near(a.mean_abs_velocity_error, b.mean_abs_velocity_error, kTight));
  EXPECT_TRUE(near(a.max_abs_position_error, b.max_abs_position_error, kTight));
  EXPECT_TRUE(near(fa.force_tracking_rms_error, fb.force_tracking_rms_error, kTight));
  EXPECT_TRUE(near(fa.max_abs_spring_force, fb.max_abs_spring_force, kTight));
  EXPECT_TRUE(near(fa.max_abs_motor_velocity, fb.max_abs_motor_velocity, kTight));
  EXPECT_TRUE(near(a.control_effort, b.control_effort, 0.02));
  EXPECT_TRUE(near(a.max_abs_torque, b.max_abs_torque, 0.01));
  // The tolerances can fail: the sim without the CANopen sample is outside them.
  EXPECT_FALSE(near(c.mean_abs_position_error, b.mean_abs_position_error, kTight));
  EXPECT_FALSE(near(c.mean_abs_velocity_error, b.mean_abs_velocity_error, kTight));
  EXPECT_FALSE(near(c.max_abs_position_error, b.max_abs_position_error, kTight));
  EXPECT_FALSE(near(undelayed.summary.figures.force_tracking_rms_error, fb.force_tracking_rms_error,
                    kTight));
  rig.stop_drive();
  const hal::epos::VirtualEposReport vr = rig.drive().report();
  EXPECT_EQ(vr.missed_rpdos, 0u);
  EXPECT_GE(vr.rpdos, epos.summary.cycles);
}

/// One backend against one virtual drive, driven by hand (no run session).
struct HandRig {
  explicit HandRig(const config::RunConfig& base, std::vector<VirtualEposFault> faults = {})
      : rig(base, std::move(faults)),
        rc(epos_config(base, rig.spec())),
        hw(*rc.rotary, rc.epos, true) {}
  VirtualRig rig;
  config::RunConfig rc;
  hal::epos::EposBackend hw;
  hal::DriveStatus ds;
  hal::EncoderSample motor, link;
  void cycle(double torque) {
    ASSERT_EQ(hw.drive().read(ds), hal::HalStatus::kOk) << hw.error_detail();
    ASSERT_EQ(hw.motor_encoder().read(motor), hal::HalStatus::kOk);
    ASSERT_EQ(hw.link_encoder()->read(link), hal::HalStatus::kOk);
    hw.drive().write({torque});
    hw.sync();
  }
};

TEST(EposTorqueAxis, TorqueRoundTripsInPerMilleAndTheQuickStopTakesItAway) {
  HandRig h(base_config(3.0));
  ASSERT_EQ(h.hw.configure_all(), hal::HalStatus::kOk) << h.hw.error_detail();
  ASSERT_EQ(h.hw.activate_all(), hal::HalStatus::kOk) << h.hw.error_detail();
  ASSERT_EQ(h.hw.drive().enable(), hal::HalStatus::kOk) << h.hw.error_detail();
  EXPECT_EQ(h.hw.drive().mode(), hal::DriveMode::kTorque);
  ASSERT_NE(h.hw.link_encoder(), nullptr);
  EXPECT_EQ(h.hw.spring_potentiometer(), nullptr);
  // 1.013 N m is 50.65 per mille: the drive applies 51 (1.02 N m) and reports it in 0x6077; the
  // current is tau / (N K_t). The command of cycle k is applied at SYNC k+1 and sampled at SYNC
  // k+2, read in cycle k+2.
  for (int k = 0; k < 5; ++k) h.cycle(1.013);
  EXPECT_EQ(h.ds.state, hal::DriveState::kEnabled);
  EXPECT_DOUBLE_EQ(h.ds.torque, 51 * 0.02);
  EXPECT_NEAR(h.ds.current, 1.02 / 5.0, 1e-12);
  // 25 N m for 0.4 s spins the joint up (Coulomb 2.3 N m, f_m 6.97 N m s/rad).
  for (int k = 0; k < 400; ++k) h.cycle(25.0);
  const double spun_up = h.ds.velocity;
  EXPECT_GT(spun_up, 1.5);
  // The quick stop: torque to zero at once, the joint coasts to a stop on its own friction (no
  // motor brake winding the spring up against the link), the drive stays in quick stop active.
  ASSERT_EQ(h.hw.drive().quick_stop(), hal::HalStatus::kOk);
  int quick_stop_seen = -1, standstill = -1;
  for (int k = 0; k < 1000; ++k) {
    h.cycle(25.0);  // what the loop writes is ignored: the RPDO carries 0 outside enabled
    if (h.ds.state == hal::DriveState::kQuickStopActive && quick_stop_seen < 0) quick_stop_seen = k;
    // The sample of the SYNC that entered the quick stop closes the last enabled step (its
    // torque actual is that step's); from the next one on the torque is zero.
    if (quick_stop_seen >= 0 && k > quick_stop_seen) {
      EXPECT_EQ(h.ds.torque, 0.0) << k;
    }
    if (quick_stop_seen >= 0 && standstill < 0 && std::abs(h.ds.velocity) < 0.05) standstill = k;
  }
  // Sent with cycle 0's RPDO, applied at its SYNC, seen in cycle 1.
  EXPECT_EQ(quick_stop_seen, 1);
  ASSERT_GE(standstill, 0) << "no standstill within 1 s of the quick stop";
  EXPECT_EQ(h.ds.state, hal::DriveState::kQuickStopActive);
  EXPECT_LT(std::abs(h.ds.velocity), 0.05);
  std::printf(
      "[ measured ] CST quick stop from %.2f rad/s: torque 0 from the next sample, "
      "motor below 0.05 rad/s after %d ms\n",
      spun_up, standstill);
  ASSERT_EQ(h.hw.drive().disable(), hal::HalStatus::kOk);
  for (int k = 0; k < 3; ++k) h.cycle(0.0);
  EXPECT_EQ(h.ds.state, hal::DriveState::kDisabled);
  h.hw.deactivate_all();
}

TEST(EposTorqueAxis, ADriveWhoseRatedTorqueDisagreesWithTheJointFileIsNamed) {
  // The drive's motor data say 177 mN m, the joint file 200: every torque would be 11 % off.
  config::RunConfig drive_side = base_config(1.0);
  drive_side.rotary->joint.motor_rated_torque = 0.177;
  VirtualRig rig(drive_side);
  const config::RunConfig rc = epos_config(base_config(1.0), rig.spec());
  hal::epos::EposBackend hw(*rc.rotary, rc.epos, true);
  const run::RunSummary s = run::run_session(rc, hw);
  EXPECT_EQ(s.outcome, run::RunOutcome::kStartFailed);
  EXPECT_NE(s.stop_reason.find("epos_torque_drive: configure failed (communication error): node "
                               "1: 0x6076 (motor rated torque) is 177000 uN m, the joint file's "
                               "drive.motor_rated_torque is 200000 uN m"),
            std::string::npos)
      << s.stop_reason;
}

TEST(EposTorqueAxis, TheLoaderTakesBackendEposForTheRotaryJointWithAnEpos4Only) {
  const config::RunConfig rc = config::load_run_config(std::string(SEACTL_CONFIG_DIR) +
                                                       "/fourbythree/run_epos_virtual.yaml");
  EXPECT_EQ(rc.backend, config::BackendKind::kEpos);
  EXPECT_EQ(rc.epos.device, config::EposDevice::kEpos4);
  const std::unique_ptr<hal::HardwareBackend> hw = hal::make_backend(rc);
  EXPECT_EQ(hw->drive().mode(), hal::DriveMode::kTorque);
  EXPECT_NE(hw->link_encoder(), nullptr);
}

TEST(EposTorqueAxis, TheVirtualDriveAnswersAsACstDrive) {
  // What a master other than ours meets: mode 10 only, 0x6076 from the joint file, the link
  // encoder at 0x60E4:02.
  VirtualRig rig(base_config(1.0));
  const std::unique_ptr<hal::can::CanBus> bus = hal::can::open_bus(rig.spec());
  hal::canopen::SdoClient sdo(*bus, 1, hal::canopen::SdoClientOptions{200, 2});
  try {
    sdo.download_u8(hal::epos::od::kModesOfOperation, 0, 9);  // CSV: not this plant's
    ADD_FAILURE() << "mode 9 accepted";
  } catch (const hal::canopen::SdoError& e) {
    EXPECT_EQ(e.code(), hal::canopen::sdo_abort::kValueRange) << e.what();
  }
  sdo.download_u8(hal::epos::od::kModesOfOperation, 0, 10);
  EXPECT_EQ(sdo.upload_u32(hal::epos::od::kModesOfOperationDisplay, 0), 10u);
  EXPECT_EQ(sdo.upload_u32(hal::epos::od::kMotorRatedTorque, 0), 200000u);  // [uN m]
  EXPECT_EQ(sdo.upload_u32(hal::epos::od::kAdditionalPositionActual, 0), 3u);
  EXPECT_EQ(sdo.upload_u32(hal::epos::od::kAdditionalPositionActual, 2), 0u);  // at rest
}

using test::EposFaultCase;

class EposTorqueFaults : public ::testing::TestWithParam<EposFaultCase> {};

TEST_P(EposTorqueFaults, EndInTheSafeStopWithinThreeCyclesWithTheirReason) {
  const EposFaultCase& c = GetParam();
  const VirtualEposFault f = hal::epos::parse_virtual_epos_fault(c.fault);
  // 1.5 s: the fault strikes at 1 s, while the joint accelerates out of the first waypoint.
  VirtualRig rig(base_config(1.5), {f});
  config::RunConfig rc = epos_config(base_config(1.5), rig.spec());
  rc.epos.lockstep_window_ms = 20;  // a late TPDO (1 s) is outside it
  const TorqueRun r = run_epos(rc);
  ASSERT_EQ(r.summary.outcome, run::RunOutcome::kFault) << c.fault << ": " << r.summary.stop_reason;
  EXPECT_TRUE(r.summary.fault_flags & c.expected_flag) << c.fault << ": " << r.summary.supervisor;
  EXPECT_EQ(r.summary.supervisor, c.reason) << c.fault;
  // SYNC n is the loop's cycle n - 2's (the first is sent before the loop); what the drive does
  // at it the master reads in cycle n - 1: the first cycle that can see the fault.
  const std::uint64_t first_seen = f.at_sync - 1;
  if (f.kind == VirtualEposFault::Kind::kHeartbeatLoss) {
    // The consumer fires heartbeat_timeout_ms after the last heartbeat, which came at most
    // drive_heartbeat_ms before the loss: within 3 cycles of that expiry.
    const std::uint64_t earliest =
        first_seen +
        static_cast<std::uint64_t>(rc.epos.heartbeat_timeout_ms - rc.epos.drive_heartbeat_ms);
    EXPECT_GE(r.summary.fault_cycle, earliest) << c.fault;
    EXPECT_LT(r.summary.fault_cycle,
              earliest + static_cast<std::uint64_t>(rc.epos.drive_heartbeat_ms) + 3)
        << c.fault;
  } else {
    EXPECT_GE(r.summary.fault_cycle, first_seen) << c.fault;
    EXPECT_LT(r.summary.fault_cycle, first_seen + 3) << c.fault;
  }
  if (f.kind == VirtualEposFault::Kind::kEmcy) {
    EXPECT_EQ(r.stats.last_emcy_code, f.value);
    EXPECT_NE(r.summary.backend_report.find(
                  std::string(hal::canopen::emcy_name(static_cast<std::uint16_t>(f.value)))),
              std::string::npos)
        << r.summary.backend_report;
  }
  // The master sent the safe stop: the drive ended out of operation enabled, its joint without
  // torque.
  rig.stop_drive();
  EXPECT_NE(rig.drive().state(), hal::canopen::cia402::State::kOperationEnabled) << c.fault;
  ASSERT_NE(rig.drive().rotary_plant(), nullptr);
  EXPECT_NE(rig.drive().rotary_plant()->sim_drive().power_state(), hal::DriveState::kEnabled);
}

INSTANTIATE_TEST_SUITE_P(Injected, EposTorqueFaults, ::testing::ValuesIn(test::kEposFaultCases),
                         test::epos_fault_case_name);

}  // namespace
}  // namespace seactl
