// Homing and the home check of the EPOS backend, end to end over the unix hub against the
// virtual EPOS4 (hub and drive in threads of this process): a drive booted away from neutral is
// homed to the right zero, or refused by the check before anything closes a loop; homing errors
// and timeouts are named.
#include "seactl/hal/epos/epos_homing.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>

#include "../support/virtual_rig.h"
#include "seactl/config/epos_homing_config.h"
#include "seactl/hal/epos/epos_backend.h"
#include "seactl/hal/epos/virtual_epos.h"
#include "seactl/run/run_session.h"

namespace seactl {
namespace {

using config::EposHomingMethod;
using hal::epos::parse_virtual_epos_fault;
using test::epos_config;
using test::VirtualRig;

config::RunConfig base_config(double duration) {
  return test::lockstep_run_config("srpar/run_paper.yaml", duration);
}

struct Started {
  hal::HalStatus status = hal::HalStatus::kOk;
  std::string error;
  hal::epos::HomeReport home;
  double true_angle = 0.0;  ///< the plant's phi_l when the drive was stopped
  hal::epos::VirtualEposReport drive;
};

/// configure + activate (homing and its check) against a virtual drive with `faults`; the
/// drive is stopped right after, so that its plant can be read.
/// `linger`: after the start, wait past the drive's heartbeat-consumer time (epos_config: 500 ms)
/// with the backend still alive, so that the drive's report says whether it saw a dead master.
Started start_with(config::RunConfig rc, const std::vector<std::string>& faults,
                   bool linger = false) {
  std::vector<hal::epos::VirtualEposFault> f;
  for (const std::string& s : faults) f.push_back(parse_virtual_epos_fault(s));
  VirtualRig rig(rc, f);
  const config::EposHomingOptions homing = rc.epos.homing;
  rc = epos_config(rc, rig.spec());
  rc.epos.homing = homing;
  hal::epos::EposBackend hw(*rc.srpar, rc.epos, true);
  Started s;
  s.status = hw.configure_all();
  if (s.status == hal::HalStatus::kOk) s.status = hw.activate_all();
  s.error = hw.error_detail();
  s.home = hw.home_report();
  if (linger) std::this_thread::sleep_for(std::chrono::milliseconds(800));
  rig.stop_drive();
  s.drive = rig.drive().report();
  s.true_angle = rig.drive().plant().ground_truth()->angle;
  return s;
}

config::RunConfig with_method(config::RunConfig rc, EposHomingMethod m) {
  rc.epos.homing.method = m;
  return rc;
}

TEST(EposHoming, PlanConvertsTheAnkleUnitsAndTheStopToTheDrive) {
  const config::RunConfig rc = base_config(1.0);
  config::EposOptions o;
  o.homing.search_speed = 0.05;
  const auto plan = hal::epos::plan_homing(rc.srpar->platform, rc.srpar->ankle, o,
                                           EposHomingMethod::kCurrentThresholdNegative);
  // 1 rad of ankle = J rho N_p = 0.03 * 5026.5 = 150.8 rad of motor = 48,000 increments.
  EXPECT_NEAR(hal::epos::counts_per_ankle_radian(rc.srpar->platform), 48000.0, 1.0);
  EXPECT_EQ(plan.method, -4);
  EXPECT_DOUBLE_EQ(plan.stop_angle, -0.35);  // the URDF's lower limit
  EXPECT_EQ(plan.home_offset, 16800);        // 0.35 rad back to neutral
  // 0.05 rad/s of ankle = 7.54 rad/s of motor = 72.0 rpm = 720 units of 10^-1 rpm (the default
  // notation; maxon's range for 0x6099:01 is 1..50,000).
  EXPECT_NEAR(static_cast<double>(plan.search_speed), 720.0, 1.0);
  EXPECT_EQ(plan.current_threshold, 1200u);
  // (0.0302 * 1.2 - 0.00287 * 7.54) * 5026.5 / 320000 / 0.03 = 7.7 mrad.
  EXPECT_NEAR(plan.expected_error, 7.7e-3, 0.1e-3);
  o.homing.stop_angle = 0.2;  // an upper stop for a negative-speed method
  EXPECT_THROW(hal::epos::plan_homing(rc.srpar->platform, rc.srpar->ankle, o,
                                      EposHomingMethod::kCurrentThresholdNegative),
               std::invalid_argument);
}

/// The platform without a patient strapped in: no ankle impedance, no torque.
config::RunConfig unloaded(config::RunConfig rc) {
  for (AnkleImpedance& m : rc.srpar->patient.modes) m = AnkleImpedance{};
  return rc;
}

TEST(EposHoming, HardStopHomingFromABootAwayFromNeutralFindsTheZero) {
  // The drive boots with its counter 0.3 rad of ankle (14,400 increments) off: without homing
  // the controller would pull the foot toward phi_l = -0.3 rad. Homed unloaded.
  const Started s = start_with(
      with_method(unloaded(base_config(1.0)), EposHomingMethod::kCurrentThresholdNegative),
      {"encoder-offset:0.3"});
  ASSERT_EQ(s.status, hal::HalStatus::kOk) << s.error;
  ASSERT_TRUE(s.home.done);
  // The virtual stop is rigid and found at contact (one sample of search, 0.05 mrad), the
  // offset move lands within one increment (0.02 mrad); what remains is the spring at rest
  // and the landing's settling: 1 mrad bounds it with room.
  EXPECT_NEAR(s.home.ankle_angle, 0.0, 1e-3);
  EXPECT_NEAR(s.home.ankle_angle, s.true_angle, 1e-3);
  // 0.35 rad at 0.05 rad/s, back at 0.1 rad/s, with the ramps: 10.5 s and a little.
  EXPECT_GT(s.home.homing_time, 10.0);
  EXPECT_LT(s.home.homing_time, 12.0);
  EXPECT_LT(s.home.max_spring_force, 20.0);
  std::printf(
      "[ measured ] hard-stop homing from +0.3 rad: phi_l %.5f rad (true %.5f), in %.2f s\n",
      s.home.ankle_angle, s.true_angle, s.home.homing_time);
}

TEST(EposHoming, AnEmergencyStopPressedDuringTheSearchQuickStopsItToRest) {
  // Issue 22, item 4: the switch pressed 3000 SYNCs into the start-up, in the middle of the
  // 10.5 s hard-stop search (the SYNCs before it: the start-up's few). The master reads the
  // press from TPDO3 at that SYNC's answer, quick-stops the search (0x6085's ramp), then
  // disables; the zero is not set and the drive never reaches the stop.
  config::RunConfig rc =
      with_method(unloaded(base_config(1.0)), EposHomingMethod::kCurrentThresholdNegative);
  rc.epos.emergency_stop_bit = 16;  // what the virtual drive's input sets
  rc.sim.emergency_stop.wired = true;
  rc.sim.emergency_stop.press_at = 1000.0;  // released unless the fault presses it
  std::vector<hal::epos::VirtualEposFault> f = {parse_virtual_epos_fault("encoder-offset:0.3"),
                                                parse_virtual_epos_fault("estop-press@3000")};
  VirtualRig rig(rc, f);
  const config::EposHomingOptions homing = rc.epos.homing;
  const std::optional<unsigned> bit = rc.epos.emergency_stop_bit;
  rc = epos_config(rc, rig.spec());
  rc.epos.homing = homing;
  rc.epos.emergency_stop_bit = bit;
  hal::epos::EposBackend hw(*rc.srpar, rc.epos, true);
  hal::HalStatus st = hw.configure_all();
  if (st == hal::HalStatus::kOk) st = hw.activate_all();
  const std::string error = hw.error_detail();
  const hal::epos::HomeReport home = hw.home_report();
  rig.stop_drive();
  const hal::epos::VirtualEposReport drive = rig.drive().report();
  EXPECT_NE(st, hal::HalStatus::kOk);
  EXPECT_NE(error.find("the emergency stop was pressed (or its circuit opened) during homing: "
                       "quick stop to rest, then disable voltage; the encoder's zero is not set"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("; at rest ("), std::string::npos) << error;  // below standstill
  EXPECT_FALSE(home.done);
  EXPECT_EQ(rig.drive().state(), hal::canopen::cia402::State::kSwitchOnDisabled);
  bool quick_stopped = false, pressed = false;
  for (const std::string& e : drive.events) {
    pressed = pressed || e.find("emergency stop pressed at SYNC 3000") != std::string::npos;
    quick_stopped = quick_stopped || e.find("-> quick stop active") != std::string::npos;
  }
  EXPECT_TRUE(pressed);
  EXPECT_TRUE(quick_stopped);
  // Stopped mid-search (measured -0.1475 rad, ~3 s at 0.05 rad/s from neutral): short of the
  // lower stop at -0.35 rad, and away from neutral, where a completed homing would have left it.
  const double angle = rig.drive().plant().ground_truth()->angle;
  EXPECT_GT(angle, -0.34);
  EXPECT_LT(angle, -0.05);
  std::printf(
      "[ measured ] e-stop at SYNC 3000 of a homing search: stopped at phi_l %.4f rad; %s\n", angle,
      error.c_str());
}

TEST(EposHoming, HardStopHomingWithAPatientStrappedInIsRefused) {
  // The patient's ankle (table1_subject, resistive first) resists the run to the stop: the
  // spring carries more than the threshold current could push, and the zero would be off by
  // F / (K_s J) (measured without this guard: 24.7 mrad, which the home check after it could
  // not see: the spring is relaxed again at neutral).
  const Started s =
      start_with(with_method(base_config(1.0), EposHomingMethod::kCurrentThresholdNegative), {});
  EXPECT_NE(s.status, hal::HalStatus::kOk);
  EXPECT_NE(s.error.find("during the search, above the 182 N that epos.homing.current_threshold "
                         "1.20 A pushes: the platform is loaded"),
            std::string::npos)
      << s.error;
}

TEST(EposHoming, ActualPositionHomingSetsTheZeroWhereThePlatformStands) {
  const Started s = start_with(base_config(1.0), {"encoder-offset:0.3"});
  ASSERT_EQ(s.status, hal::HalStatus::kOk) << s.error;
  EXPECT_EQ(s.home.method, EposHomingMethod::kActualPosition);  // the default
  EXPECT_NEAR(s.home.ankle_angle, 0.0, 1e-3);
  EXPECT_NEAR(s.home.ankle_angle, s.true_angle, 1e-3);
}

TEST(EposHoming, TheCheckRefusesAWrongZeroBeforeAnythingMoves) {
  // No homing and a counter 0.5 rad off: phi_l reads outside the URDF's +-0.35 rad.
  config::RunConfig base = with_method(base_config(1.0), EposHomingMethod::kNone);
  VirtualRig rig(base, {parse_virtual_epos_fault("encoder-offset:0.5")});
  config::RunConfig rc = epos_config(base, rig.spec());
  rc.epos.homing.method = EposHomingMethod::kNone;
  hal::epos::EposBackend hw(*rc.srpar, rc.epos, true);
  const run::RunSummary r = run::run_session(rc, hw);
  EXPECT_EQ(r.outcome, run::RunOutcome::kStartFailed);
  EXPECT_EQ(r.cycles, 0u);
  EXPECT_NE(r.stop_reason.find("epos_velocity_drive: activate failed (communication error): node "
                               "1: home check: the ankle angle phi_l = 0.500 rad (motor encoder "
                               "and potentiometer) lies outside the URDF limits [-0.350, 0.350] "
                               "rad of joint 'ankle': the encoder's zero is wrong "
                               "(epos.homing.method none)"),
            std::string::npos)
      << r.stop_reason;
  // Never enabled: the drive is not in operation enabled.
  rig.stop_drive();
  EXPECT_NE(rig.drive().state(), hal::canopen::cia402::State::kOperationEnabled);
}

TEST(EposHoming, TheCheckRefusesALoadedPlatform) {
  // The patient pushes with 1.5 N m (50 N through J if the ankle were rigid; its stiffness
  // takes part of it): the spring carries more than the 20 N bound at rest.
  config::RunConfig rc = base_config(1.0);
  rc.sim.disturbance_torque.type = SignalProfile::Type::kConstant;
  rc.sim.disturbance_torque.offset = 1.5;
  const Started s = start_with(rc, {}, /*linger=*/true);
  EXPECT_NE(s.status, hal::HalStatus::kOk);
  EXPECT_NE(s.error.find("home check: spring force up to "), std::string::npos) << s.error;
  EXPECT_NE(s.error.find("above epos.home_check.max_rest_force 20.0 N: the platform is loaded"),
            std::string::npos)
      << s.error;
  // The refused start left the drive quiet: the master cleared its heartbeat consumer (the
  // lifecycle does not deactivate a component in error), so its heartbeat stopping after the
  // home check's SYNCs is no dead master to the drive.
  EXPECT_FALSE(s.drive.heartbeat_lost) << s.drive.heartbeat_silence_ms << " ms of silence";
  EXPECT_EQ(s.drive.emcy_sent, 0u);
}

TEST(EposHoming, AHomingErrorIsNamed) {
  const Started s = start_with(
      with_method(base_config(1.0), EposHomingMethod::kCurrentThresholdNegative), {"homing-error"});
  EXPECT_NE(s.status, hal::HalStatus::kOk);
  EXPECT_NE(s.error.find("node 1: homing error (statusword 0x2237, bit 13"), std::string::npos)
      << s.error;
  EXPECT_NE(s.error.find("with method -4 (current_threshold_negative)"), std::string::npos)
      << s.error;
}

TEST(EposHoming, AHomingTimeoutIsNamed) {
  config::RunConfig rc = with_method(base_config(1.0), EposHomingMethod::kCurrentThresholdNegative);
  rc.epos.homing.timeout = 0.5;  // the stop is 7 s away
  const Started s = start_with(rc, {});
  EXPECT_NE(s.status, hal::HalStatus::kOk);
  EXPECT_NE(s.error.find("node 1: homing not attained within epos.homing.timeout_s = 0.5 s"),
            std::string::npos)
      << s.error;
}

TEST(EposHoming, ConfigKeysAreReadAndBadOnesNamed) {
  config::EposOptions e;
  config::parse_epos_homing(config::Node::parse("homing:\n  method: current_threshold_positive\n"
                                                "  stop_angle: 0.3\n  timeout_s: 12\n"
                                                "home_check:\n  max_rest_force: 15\n"
                                                "restart_after_power_cycle:\n  max_restarts: 2\n"
                                                "  hold_s: 2.5\n",
                                                "run.yaml"),
                            e);
  EXPECT_EQ(e.homing.method, EposHomingMethod::kCurrentThresholdPositive);
  EXPECT_DOUBLE_EQ(*e.homing.stop_angle, 0.3);
  EXPECT_DOUBLE_EQ(e.homing.timeout, 12.0);
  EXPECT_DOUBLE_EQ(e.home_check.max_rest_force, 15.0);
  EXPECT_EQ(e.restart_after_power_cycle.max_restarts, 2);
  EXPECT_DOUBLE_EQ(e.restart_after_power_cycle.hold, 2.5);
  try {
    config::parse_epos_homing(config::Node::parse("homing:\n  method: index_pulse\n", "run.yaml"),
                              e);
    FAIL() << "accepted an unknown method";
  } catch (const config::ConfigError& err) {
    EXPECT_NE(std::string(err.what()).find("homing.method"), std::string::npos) << err.what();
    EXPECT_NE(std::string(err.what()).find("actual_position"), std::string::npos) << err.what();
  }
}

}  // namespace
}  // namespace seactl
