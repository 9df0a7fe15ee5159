// Issue 22, item 4: the operator's emergency-stop input. Its press (or its circuit opening) is
// the quick stop in the cycle that reads it; a lost input (no new samples) is the quick stop
// after supervisor.stale_cycles; a latched stop cannot be reset while the switch is pressed. On
// the supervisor alone, on both simulated rigs (sim.emergency_stop), and at the loader.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../support/rig_case.h"
#include "../support/supervisor_fixture.h"
#include "seactl/config/run_config.h"
#include "seactl/hal/backends.h"
#include "seactl/loop/supervisor.h"
#include "seactl/run/run_session.h"

namespace seactl::loop {
namespace {

SupervisorLimits unit_limits() {
  SupervisorLimits l = test::unit_limits();
  l.stale_cycles = 2;
  return l;
}

// Cycle k with every sensor fresh and the switch as given (its sample advancing unless frozen).
SupervisorObservation seen(std::uint64_t k, bool released, std::uint64_t estop_sample) {
  SupervisorObservation o = test::fresh_observation(k);
  o.has_emergency_stop = true;
  o.emergency_stop_released = released;
  o.emergency_stop_sample = estop_sample;
  return o;
}

TEST(EmergencyStop, APressIsTheQuickStopInTheCycleThatReadsIt) {
  Supervisor s(unit_limits());
  for (std::uint64_t k = 0; k < 10; ++k) {
    s.observe(k, seen(k, true, k + 1));
    ASSERT_TRUE(s.running()) << k;
    ASSERT_EQ(s.act(3.0, 50.0).command, 3.0);
  }
  s.observe(10, seen(10, false, 11));
  const SupervisorAction a = s.act(3.0, 50.0);
  EXPECT_EQ(a.command, 0.0);
  EXPECT_TRUE(a.quick_stop);
  EXPECT_EQ(s.fault_cycle(), 10u);
  EXPECT_EQ(s.first_faults(), kFaultEmergencyStop);
  EXPECT_EQ(s.stop_kind(), StopKind::kQuick);
  EXPECT_EQ(fault_name(s.faults()), "emergency stop pressed (or its circuit open)");
}

TEST(EmergencyStop, DuringACompliantStopItTurnsIntoTheQuickStop) {
  Supervisor s(unit_limits());
  s.observe(0, seen(0, true, 1));
  s.act(1.0, 50.0);
  s.request_stop();
  s.observe(1, seen(1, true, 2));
  ASSERT_EQ(s.state(), telemetry::SupervisorState::kReleasing);
  EXPECT_EQ(s.act(1.0, 50.0).command, 1.0);  // the release runs through the law
  s.observe(2, seen(2, false, 3));
  const SupervisorAction a = s.act(1.0, 50.0);
  EXPECT_TRUE(a.quick_stop);
  EXPECT_EQ(a.command, 0.0);
  EXPECT_EQ(s.first_stop_kind(), StopKind::kCompliant);
  EXPECT_EQ(s.stop_kind(), StopKind::kQuick);
}

TEST(EmergencyStop, ALostInputIsTheQuickStopAfterTheStaleCycles) {
  Supervisor s(unit_limits());
  // Its last sample at cycle 4; stale_cycles 2: cycles 5 and 6 pass, cycle 7 stops.
  for (std::uint64_t k = 0; k < 7; ++k) {
    s.observe(k, seen(k, true, std::min<std::uint64_t>(k, 4) + 1));
    ASSERT_TRUE(s.running()) << k;
    s.act(1.0, 50.0);
  }
  s.observe(7, seen(7, true, 5));
  EXPECT_TRUE(s.act(1.0, 50.0).quick_stop);
  EXPECT_EQ(s.first_faults(), kFaultStaleEmergencyStop);
  EXPECT_EQ(s.fault_cycle(), 7u);
}

TEST(EmergencyStop, ItsReadErrorIsAHalFault) {
  Supervisor s(unit_limits());
  SupervisorObservation o = seen(0, true, 1);
  o.emergency_stop_status = hal::HalStatus::kCommunicationError;
  s.observe(0, o);
  EXPECT_EQ(s.first_faults(), kFaultHal);
}

TEST(EmergencyStop, NoResetWhileItIsPressed) {
  Supervisor s(unit_limits());
  s.observe(0, seen(0, false, 1));
  SupervisorAction a = s.act(0.0, 50.0);
  for (std::uint64_t k = 1; !s.stopped() && k < 100; ++k) {
    s.observe(k, seen(k, false, k + 1));
    a = s.act(0.0, 0.0);
  }
  ASSERT_TRUE(s.stopped());
  s.observe(100, seen(100, false, 101));
  EXPECT_FALSE(s.reset());  // still pressed
  s.observe(101, seen(101, true, 102));
  EXPECT_TRUE(s.reset());  // released: the operator may start again
  EXPECT_TRUE(s.running());
}

TEST(EmergencyStop, ARigWithoutTheInputIsNotWatched) {
  Supervisor s(unit_limits());
  for (std::uint64_t k = 0; k < 20; ++k) {
    SupervisorObservation o = seen(k, false, 1);  // nonsense values the loop never sets
    o.has_emergency_stop = false;
    s.observe(k, o);
    ASSERT_TRUE(s.running()) << k;
    s.act(1.0, 50.0);
  }
}

// Both simulated rigs, their default run files: the switch pressed at 2 s stops the run in the
// cycle of 2 s (the sim's digital input has no delay), with the quick stop (the rotary joint's
// every stop is one; the SRPAR's press gets it although its compliant stop is available).
using test::RigCase;
class EmergencyStopOnTheSimulatedRig : public ::testing::TestWithParam<RigCase> {};

config::RunConfig simulated(const char* file) {
  config::RunConfig rc = config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/" + file);
  rc.loop.clock = config::ClockKind::kSimulated;
  return rc;
}

TEST_P(EmergencyStopOnTheSimulatedRig, APressStopsInItsCycleWithTheQuickStop) {
  config::RunConfig rc = simulated(GetParam().file);
  rc.loop.duration = 4.0;
  rc.telemetry.enabled = false;
  rc.sim.emergency_stop.wired = true;
  rc.sim.emergency_stop.press_at = 2.0;
  const run::RunSummary s = hal::run_rig(rc);
  ASSERT_EQ(s.outcome, run::RunOutcome::kFault) << s.stop_reason;
  EXPECT_EQ(s.fault_flags, kFaultEmergencyStop) << s.supervisor;
  EXPECT_EQ(s.fault_cycle, 2000u);
  EXPECT_EQ(s.first_stop_kind, StopKind::kQuick);
  EXPECT_EQ(s.stop_kind, StopKind::kQuick);
  EXPECT_NE(s.stop_reason.find("safe stop at cycle 2000 (quick stop): emergency stop pressed"),
            std::string::npos)
      << s.stop_reason;
  // The drive came to rest on its ramp and was disabled: the run ended well before its 4 s.
  EXPECT_LT(s.cycles, 2000u + 400u);
  std::printf(
      "[ measured ] %s: pressed at 2.000 s, stop latched at cycle %llu, %llu cycles to "
      "rest and disable\n",
      GetParam().name, static_cast<unsigned long long>(s.fault_cycle),
      static_cast<unsigned long long>(s.cycles - 1 - s.fault_cycle));
}

TEST_P(EmergencyStopOnTheSimulatedRig, ALostInputStopsAfterTheStaleCycles) {
  config::RunConfig rc = simulated(GetParam().file);
  rc.loop.duration = 4.0;
  rc.telemetry.enabled = false;
  rc.sim.emergency_stop.wired = true;
  rc.sim.emergency_stop.lost_at = 1.5;
  const run::RunSummary s = hal::run_rig(rc);
  ASSERT_EQ(s.outcome, run::RunOutcome::kFault) << s.stop_reason;
  EXPECT_EQ(s.fault_flags, kFaultStaleEmergencyStop) << s.supervisor;
  // Its last sample is cycle 1499's; stale after stale_cycles more.
  EXPECT_EQ(s.fault_cycle, 1499u + static_cast<std::uint64_t>(rc.supervisor.stale_cycles) + 1u);
  EXPECT_EQ(s.stop_kind, StopKind::kQuick);
}

TEST_P(EmergencyStopOnTheSimulatedRig, AReleasedSwitchChangesNothing) {
  config::RunConfig rc = simulated(GetParam().file);
  rc.loop.duration = 2.0;
  rc.telemetry.enabled = false;
  const run::RunSummary without = hal::run_rig(rc);
  rc.sim.emergency_stop.wired = true;
  const run::RunSummary with = hal::run_rig(rc);
  ASSERT_EQ(with.outcome, run::RunOutcome::kCompleted) << with.stop_reason;
  EXPECT_EQ(with.figures.max_abs_motor_velocity, without.figures.max_abs_motor_velocity);
  EXPECT_EQ(with.cycles, without.cycles);
}

INSTANTIATE_TEST_SUITE_P(BothRigs, EmergencyStopOnTheSimulatedRig,
                         ::testing::Values(RigCase{"srpar/run_default.yaml", "SRPAR", true},
                                           RigCase{"fourbythree/run_default.yaml", "rotary",
                                                   false}),
                         [](const auto& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace seactl::loop
