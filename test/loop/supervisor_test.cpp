// Every fault class on both simulated rigs (the SRPAR and the rotary joint, the same rig loop):
// detected within 3 cycles, no command outside the limits, no NaN ever written to the HAL, and
// the drive brought to a stop and disabled.
#include "seactl/loop/supervisor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <string>

#include "../support/config_sandbox.h"
#include "../support/fault_injection.h"
#include "../support/supervisor_fixture.h"
#include "seactl/hal/backends.h"
#include "seactl/hal/sim/rotary_sim_backend.h"
#include "seactl/hal/sim/srpar_sim_backend.h"
#include "seactl/loop/rig_loop.h"
#include "seactl/run/run_session.h"
#include "seactl/run/supervisor_limits.h"

namespace seactl::loop {
namespace {

using Fault = test::FaultInjectingBackend::Fault;

config::RunConfig load_run(const std::string& file) {
  config::RunConfig rc = config::load_run_config(std::string(SEACTL_CONFIG_DIR) + file);
  rc.loop.clock = config::ClockKind::kSimulated;
  return rc;
}

/// The rig under test: its default run file.
std::string g_rig_file = "/srpar/run_default.yaml";
config::RunConfig default_run() { return load_run(g_rig_file); }

hal::sim::SimDrive& sim_drive_of(hal::HardwareBackend& b) {
  if (auto* s = dynamic_cast<hal::sim::SrparSimBackend*>(&b)) return s->sim_drive();
  return dynamic_cast<hal::sim::RotarySimBackend&>(b).sim_drive();
}

struct Rig {
  config::RunConfig rc;
  std::unique_ptr<hal::HardwareBackend> sim_backend;
  hal::sim::SimDrive& sim_drive;
  test::FaultInjectingBackend hw;
  std::unique_ptr<RigController> controller;
  SupervisorLimits limits;
  Supervisor supervisor;
  RigLoop loop;
  std::uint64_t cycle = 0;

  explicit Rig(config::RunConfig c, std::function<void(SupervisorLimits&)> tweak = {})
      : rc(std::move(c)),
        sim_backend(hal::make_backend(rc)),
        sim_drive(sim_drive_of(*sim_backend)),
        hw(*sim_backend),
        controller(run::make_rig_controller(rc)),
        limits(make_limits(rc, tweak)),
        supervisor(limits),
        loop(hw, *controller, supervisor, nullptr, {}, rc.sample_time()) {
    EXPECT_EQ(hw.configure_all(), hal::HalStatus::kOk);
    EXPECT_EQ(hw.activate_all(), hal::HalStatus::kOk);
    EXPECT_EQ(hw.drive().enable(), hal::HalStatus::kOk);
  }
  static SupervisorLimits make_limits(const config::RunConfig& c,
                                      const std::function<void(SupervisorLimits&)>& tweak) {
    SupervisorLimits l = run::supervisor_limits(c);
    if (tweak) tweak(l);
    return l;
  }
  CycleVerdict step() {
    const CycleTiming t{cycle, static_cast<std::int64_t>(cycle) * 1'000'000,
                        static_cast<std::int64_t>(cycle) * 1'000'000, 0, 0};
    ++cycle;
    return loop.cycle(t);
  }
  /// Runs until the supervisor latches; returns the cycle it latched at (or -1).
  long run_until_fault(long max_cycles) {
    for (long k = 0; k < max_cycles; ++k) {
      step();
      if (!supervisor.running()) return static_cast<long>(supervisor.fault_cycle());
    }
    return -1;
  }
  /// After a fault: the stop completes, the drive is disabled, and nothing bad was written.
  void expect_safe_stop() {
    // A compliant (braking) stop takes at most its timeout before the quick stop's own.
    for (int k = 0; k < 5000 && step() == CycleVerdict::kContinue; ++k) {
    }
    EXPECT_TRUE(supervisor.stopped());
    hal::DriveStatus s;
    sim_drive.read(s);
    EXPECT_TRUE(s.state == hal::DriveState::kDisabled || s.state == hal::DriveState::kFault)
        << hal::to_string(s.state);
    for (double c : hw.written) {
      ASSERT_TRUE(std::isfinite(c));
      ASSERT_LE(std::abs(c), limits.command);
    }
    // From the quick stop on (the fault's cycle, or a compliant or braking stop's end), only
    // zeros.
    const auto quick = static_cast<std::size_t>(supervisor.quick_stop_cycle());
    EXPECT_GE(quick, supervisor.fault_cycle());
    if (supervisor.first_stop_kind() != StopKind::kCompliant &&
        supervisor.first_stop_kind() != StopKind::kBraking) {
      EXPECT_EQ(quick, supervisor.fault_cycle());
    }
    for (std::size_t i = quick; i < hw.written.size(); ++i) ASSERT_EQ(hw.written[i], 0.0) << i;
  }
};

/// Runs the rig 0.5 s, breaks it with `inject`, and expects `flag` latched within 3 cycles and
/// a clean safe stop.
void expect_detected_within_3_cycles(const std::function<void(Rig&)>& inject, std::uint32_t flag) {
  Rig rig(default_run());
  ASSERT_EQ(rig.run_until_fault(500), -1);
  inject(rig);
  const long injected = static_cast<long>(rig.cycle);
  const long detected = rig.run_until_fault(100);
  ASSERT_GE(detected, 0);
  EXPECT_LE(detected - injected, 3);
  EXPECT_TRUE(rig.supervisor.first_faults() & flag) << fault_name(rig.supervisor.first_faults());
  rig.expect_safe_stop();
}

/// Each test runs on both rigs; a rig's own sensors decide which tests apply.
class SupervisedRig : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override { g_rig_file = GetParam(); }
  bool srpar() const { return g_rig_file.starts_with("/srpar"); }
};

TEST_P(SupervisedRig, RunsCleanWithoutFaults) {
  Rig rig(default_run());
  EXPECT_EQ(rig.run_until_fault(3000), -1) << fault_name(rig.supervisor.faults());
}

TEST_P(SupervisedRig, StaleEncoderWithin3Cycles) {
  expect_detected_within_3_cycles([](Rig& rig) { rig.hw.encoder_fault = Fault::kFreeze; },
                                  kFaultStaleEncoder);
}

TEST_P(SupervisedRig, TheLongestSensorWaitIsCountedAndAWaitAtTheLimitPasses) {
  // A clean run: every sample advances each cycle, so no wait at all.
  Rig rig(default_run());
  ASSERT_EQ(rig.run_until_fault(500), -1);
  EXPECT_EQ(rig.supervisor.longest_stale(), 0u);
  // The encoder frozen for exactly stale_cycles (2) cycles, then moving again: no stop, and
  // the wait is counted as 2 (what the run summary calls the longest sensor wait).
  ASSERT_EQ(rig.limits.stale_cycles, 2);
  rig.hw.encoder_fault = Fault::kFreeze;
  rig.step();
  rig.step();
  rig.hw.encoder_fault = Fault::kNone;
  EXPECT_EQ(rig.run_until_fault(100), -1) << fault_name(rig.supervisor.faults());
  EXPECT_EQ(rig.supervisor.longest_stale(), 2u);
}

TEST_P(SupervisedRig, StalePotentiometerWithin3Cycles) {
  if (!srpar()) GTEST_SKIP() << "the rotary joint has no potentiometer";
  expect_detected_within_3_cycles([](Rig& rig) { rig.hw.pot_fault = Fault::kFreeze; },
                                  kFaultStalePotentiometer);
}

TEST_P(SupervisedRig, StaleDriveStatusWithin3Cycles) {
  expect_detected_within_3_cycles([](Rig& rig) { rig.hw.drive_fault = Fault::kFreeze; },
                                  kFaultStaleDrive);
}

TEST_P(SupervisedRig, HalReadErrorAtOnce) {
  expect_detected_within_3_cycles([](Rig& rig) { rig.hw.encoder_fault = Fault::kReadError; },
                                  kFaultHal);
}

TEST_P(SupervisedRig, StaleLinkEncoderWithin3Cycles) {
  if (srpar()) GTEST_SKIP() << "the SRPAR has no link encoder";
  expect_detected_within_3_cycles([](Rig& rig) { rig.hw.link_fault = Fault::kFreeze; },
                                  kFaultStaleLinkEncoder);
}

TEST_P(SupervisedRig, NaNMeasurementNeverBecomesACommand) {
  const bool pot = srpar();
  expect_detected_within_3_cycles(
      [pot](Rig& rig) { (pot ? rig.hw.pot_fault : rig.hw.link_fault) = Fault::kNaN; },
      (kFaultNonFiniteMeasurement | kFaultNonFiniteCommand));
}

TEST_P(SupervisedRig, InfiniteMeasurementNeverBecomesACommand) {
  const bool pot = srpar();
  expect_detected_within_3_cycles(
      [pot](Rig& rig) { (pot ? rig.hw.pot_fault : rig.hw.link_fault) = Fault::kInf; },
      (kFaultNonFiniteMeasurement | kFaultNonFiniteCommand));
}

TEST_P(SupervisedRig, SensorAtItsRailWithin3Cycles) {
  if (!srpar()) GTEST_SKIP() << "the rotary joint's encoders have no rail";
  expect_detected_within_3_cycles([](Rig& rig) { rig.hw.pot_fault = Fault::kRail; },
                                  kFaultSensorRange);
}

TEST_P(SupervisedRig, OverrunsUnderTheFaultPolicyEndInTheSafeStop) {
  // From cycle 200 on the HAL blocks 1.5 ms per cycle on a 1 ms grid (a simulated clock the
  // stall advances, so the machine's own load cannot add overruns): every cycle overruns, the
  // third consecutive one is the fault, and the supervisor stops the drive.
  config::RunConfig rc = default_run();
  rc.loop.duration = 2.0;
  rc.loop.overrun_policy = OverrunPolicy::kFault;
  rc.loop.overrun_fault_after = 3;
  rc.telemetry.enabled = false;
  std::unique_ptr<test::FaultInjectingBackend> faulty;
  SimulatedClock clock;
  run::RunHooks hooks;
  hooks.clock = &clock;
  hooks.decorate_backend = [&](hal::HardwareBackend& inner) -> hal::HardwareBackend& {
    faulty = std::make_unique<test::FaultInjectingBackend>(inner);
    faulty->active_from = 200;
    faulty->stall = [&clock] { clock.advance(1'500'000); };
    return *faulty;
  };
  const run::RunSummary s = hal::run_rig(rc, hooks);
  EXPECT_EQ(s.outcome, run::RunOutcome::kFault) << s.stop_reason;
  EXPECT_EQ(s.supervisor, "deadline overruns") << s.stop_reason;
  EXPECT_GE(s.fault_cycle, 200u);
  EXPECT_LE(s.fault_cycle, 200u + 3u);  // the cycle after the third overrun
  EXPECT_EQ(faulty->quick_stops, 1);
  EXPECT_GE(faulty->disables, 1);
  for (std::size_t i = s.fault_cycle + 1; i < faulty->written.size(); ++i) {
    ASSERT_EQ(faulty->written[i], 0.0) << i;
  }
}

TEST_P(SupervisedRig, DriveFaultWithin3Cycles) {
  expect_detected_within_3_cycles([](Rig& rig) { rig.sim_drive.inject_fault(0x8611); },
                                  kFaultDrive);
}

TEST_P(SupervisedRig, AngleLimitWithin3Cycles) {
  // Tighten the URDF's limits to +-0.01 rad: the impedance-driven ankle (SRPAR) and the
  // cascade's link on its trapezoid (rotary, from 0.5 s) cross it.
  Rig rig(default_run(), [](SupervisorLimits& l) {
    l.angle_lower = -0.01;
    l.angle_upper = 0.01;
  });
  long first_outside = -1;
  for (long k = 0; k < 5000 && rig.supervisor.running(); ++k) {
    rig.step();
    if (first_outside < 0 && std::abs(rig.controller->output().angle) > 0.01) {
      first_outside = static_cast<long>(rig.cycle);
    }
  }
  ASSERT_FALSE(rig.supervisor.running());
  ASSERT_GE(first_outside, 0);
  EXPECT_LE(static_cast<long>(rig.supervisor.fault_cycle()) - first_outside, 3);
  EXPECT_TRUE(rig.supervisor.first_faults() & kFaultAnkleAngle);
  rig.expect_safe_stop();
}

TEST_P(SupervisedRig, SpringForceLimit) {
  // Below what each run reaches: ~90 N on the SRPAR, ~11 N m measured on the rotary joint's
  // cascade (the estimate k (theta - q) counts the backlash gap, ~6 N m true).
  const double limit = srpar() ? 20.0 : 1.0;
  Rig rig(default_run(), [limit](SupervisorLimits& l) { l.spring_force = limit; });
  const long detected = rig.run_until_fault(5000);
  ASSERT_GE(detected, 0);
  EXPECT_TRUE(rig.supervisor.first_faults() & kFaultSpringForce);
  rig.expect_safe_stop();
}

TEST_P(SupervisedRig, MotorSpeedLimit) {
  const double limit = srpar() ? 5.0 : 0.2;  // the runs reach ~90 rad/s and ~1 rad/s (trapezoid)
  Rig rig(default_run(), [limit](SupervisorLimits& l) { l.motor_speed = limit; });
  const long detected = rig.run_until_fault(5000);
  ASSERT_GE(detected, 0);
  EXPECT_TRUE(rig.supervisor.first_faults() & kFaultMotorSpeed);
  rig.expect_safe_stop();
}

TEST_P(SupervisedRig, CommandAboveTheLimitIsNotWritten) {
  // A command limit below what the controller asks for: the command is refused, not clamped.
  Rig rig(default_run(), [](SupervisorLimits& l) { l.command = 0.5; });
  const long detected = rig.run_until_fault(5000);
  ASSERT_GE(detected, 0);
  EXPECT_TRUE(rig.supervisor.first_faults() & kFaultCommandLimit);
  rig.expect_safe_stop();
}

TEST_P(SupervisedRig, StopRequestIsASafeStopNotAFault) {
  Rig rig(default_run());
  rig.run_until_fault(1000);
  rig.loop.request_stop();
  rig.step();
  EXPECT_EQ(rig.supervisor.first_faults(), static_cast<std::uint32_t>(kStopRequested));
  rig.expect_safe_stop();
}

TEST_P(SupervisedRig, LatchedUntilResetAndResetOnlyWhenClear) {
  Rig rig(default_run());
  rig.run_until_fault(500);
  rig.hw.encoder_fault = Fault::kReadError;
  rig.run_until_fault(100);
  rig.expect_safe_stop();
  EXPECT_FALSE(rig.loop.reset());  // the encoder still fails
  rig.hw.encoder_fault = Fault::kNone;
  rig.step();
  EXPECT_EQ(rig.supervisor.active_faults(), 0u) << fault_name(rig.supervisor.active_faults());
  EXPECT_TRUE(rig.loop.reset());
  EXPECT_TRUE(rig.supervisor.running());
}

INSTANTIATE_TEST_SUITE_P(BothRigs, SupervisedRig,
                         ::testing::Values("/srpar/run_default.yaml",
                                           "/fourbythree/run_default.yaml"),
                         [](const auto& p) {
                           return std::string(p.param).starts_with("/srpar") ? "srpar"
                                                                             : "rotary_joint";
                         });

TEST(SupervisorUnit, CommandGuard) {
  SupervisorLimits l;
  l.command = 10.0;
  l.angle_lower = -1;
  l.angle_upper = 1;
  l.motor_speed = 100;
  l.spring_force = 100;
  Supervisor s(l);
  s.observe(0, {});
  EXPECT_EQ(s.act(3.0, 0.0).command, 3.0);
  const SupervisorAction a = s.act(std::nan(""), 0.0);
  EXPECT_EQ(a.command, 0.0);
  EXPECT_TRUE(a.quick_stop);
  EXPECT_TRUE(s.faults() & kFaultNonFiniteCommand);
}

// Issue 21 item 4: the limit-cycle watchdog watches feedback. An 80 Hz command that is all
// feedforward from a known reference (a chirp's top) is commanded motion and passes; the same
// command as feedback is a buzz and trips within the watchdog's window (0.2 s) plus its time.
TEST(SupervisorUnit, TheLimitCycleWatchdogLeavesTheFeedforwardOut) {
  SupervisorLimits l = test::unit_limits();
  l.watchdogs.stop = true;
  l.watchdogs.oscillation_cutoff = 50.0;
  l.watchdogs.oscillation_window = 0.2;
  l.watchdogs.oscillation_share = 0.2;
  l.watchdogs.oscillation_floor = 1.0;
  for (const bool as_feedforward : {true, false}) {
    Supervisor s(l);
    std::uint64_t tripped_at = 0;
    for (std::uint64_t k = 0; k < 2000 && tripped_at == 0; ++k) {
      s.observe(k, test::fresh_observation(k));
      const double u = 20.0 * std::sin(2.0 * std::numbers::pi * 80.0 * 1e-3 * k);
      s.act(u, 0.0, as_feedforward ? u : 0.0);
      if (!s.running()) tripped_at = k;
    }
    if (as_feedforward) {
      EXPECT_EQ(tripped_at, 0u) << fault_name(s.faults());
      EXPECT_TRUE(s.running());
    } else {
      EXPECT_GT(tripped_at, 200u);
      EXPECT_LT(tripped_at, 1000u);
      EXPECT_TRUE(s.faults() & kFaultOscillation) << fault_name(s.faults());
    }
  }
}

// Issue 24: every limit on a signed quantity, on both sides and with both signs, on an
// asymmetric range (a check that uses the wrong side, or only one sign, fails here).
TEST(SupervisorUnit, EveryLimitHoldsOnBothSidesAndBothSigns) {
  SupervisorLimits l;
  l.angle_lower = -0.6;  // asymmetric: plantar- and dorsiflexion differ
  l.angle_upper = 0.3;
  l.motor_speed = 100.0;
  l.spring_force = 500.0;
  l.command = 80.0;
  l.watchdogs.stop = false;
  struct Case {
    const char* name;
    double angle, velocity, force, command;
    std::uint32_t expected;  // 0: no fault
  };
  const Case cases[] = {
      {"inside everything", 0.0, 0.0, 0.0, 0.0, 0},
      {"angle just inside the lower limit", -0.599, 0.0, 0.0, 0.0, 0},
      {"angle just below the lower limit", -0.601, 0.0, 0.0, 0.0, kFaultAnkleAngle},
      {"angle just inside the upper limit", 0.299, 0.0, 0.0, 0.0, 0},
      {"angle just above the upper limit", 0.301, 0.0, 0.0, 0.0, kFaultAnkleAngle},
      {"angle at the mirror of the lower limit", 0.45, 0.0, 0.0, 0.0, kFaultAnkleAngle},
      {"motor speed above, positive", 0.0, 100.5, 0.0, 0.0, kFaultMotorSpeed},
      {"motor speed above, negative", 0.0, -100.5, 0.0, 0.0, kFaultMotorSpeed},
      {"motor speed inside, negative", 0.0, -99.5, 0.0, 0.0, 0},
      {"spring force above, tension", 0.0, 0.0, 501.0, 0.0, kFaultSpringForce},
      {"spring force above, compression", 0.0, 0.0, -501.0, 0.0, kFaultSpringForce},
      {"spring force inside, compression", 0.0, 0.0, -499.0, 0.0, 0},
      {"command above, positive", 0.0, 0.0, 0.0, 80.5, kFaultCommandLimit},
      {"command above, negative", 0.0, 0.0, 0.0, -80.5, kFaultCommandLimit},
      {"command inside, negative", 0.0, 0.0, 0.0, -79.5, 0},
  };
  for (const Case& c : cases) {
    Supervisor s(l);
    SupervisorObservation o;
    o.angle = c.angle;
    o.spring_force = c.force;
    o.drive.velocity = c.velocity;
    s.observe(0, o);
    const SupervisorAction a = s.act(c.command, c.velocity);
    if (c.expected == 0) {
      EXPECT_TRUE(s.running()) << c.name << ": " << fault_name(s.faults());
      EXPECT_EQ(a.command, c.command) << c.name;
    } else {
      EXPECT_EQ(s.first_faults(), c.expected) << c.name << ": " << fault_name(s.first_faults());
      EXPECT_EQ(a.command, 0.0) << c.name;
    }
  }
}

// Issue 24, item 3: the shipped URDFs are symmetric, so a loader that took one side for both
// (or swapped them) passed every test. An asymmetric URDF joint, through the loader and the run's
// supervisor limits, keeps each side its own on both rigs; the prescription likewise.
TEST(SupervisorLimitsFromFiles, AnAsymmetricUrdfKeepsEachSideItsOwn) {
  test::ConfigSandbox box;
  box.replace("urdf/srpar.urdf", "lower=\"-0.35\" upper=\"0.35\"",
              "lower=\"-0.35\" upper=\"0.25\"");
  box.replace("srpar/prescriptions/table1_subject.yaml", "  upper: 0.30", "  upper: 0.20");
  const SupervisorLimits a =
      run::supervisor_limits(config::load_run_config(box.path("srpar/run_open_loop.yaml")));
  EXPECT_EQ(a.angle_lower, -0.35);
  EXPECT_EQ(a.angle_upper, 0.25);
  EXPECT_EQ(a.prescription.angle_lower, -0.30);
  EXPECT_EQ(a.prescription.angle_upper, 0.20);
  box.replace("urdf/fourbythree_joint1.urdf", "lower=\"-2.0\" upper=\"2.0\"",
              "lower=\"-1.5\" upper=\"2.0\"");
  const SupervisorLimits b =
      run::supervisor_limits(config::load_run_config(box.path("fourbythree/run_open_loop.yaml")));
  EXPECT_EQ(b.angle_lower, -1.5);
  EXPECT_EQ(b.angle_upper, 2.0);
}

}  // namespace
}  // namespace seactl::loop
