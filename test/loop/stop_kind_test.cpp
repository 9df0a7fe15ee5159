// Issue 22, item 3: the stop each fault gets (fault_stop_table), the compliant stop's ramp, rest,
// timeout and escalation on the supervisor alone, and on both simulated rigs: the SRPAR's
// compliant stop leaves the spring unloaded where the quick stop holds it loaded; the rotary
// joint's position cascade (holding its payload) gets the quick stop for the same request.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>

#include "../support/fault_injection.h"
#include "../support/supervisor_fixture.h"
#include "seactl/hal/backends.h"
#include "seactl/loop/rig_loop.h"
#include "seactl/loop/supervisor.h"
#include "seactl/run/run_session.h"
#include "seactl/run/supervisor_limits.h"

namespace seactl::loop {
namespace {

constexpr std::uint32_t kLastFaultBit = 23;  // kFaultAnkleSpeed
// Bits below it that are no FaultFlag (yet).
constexpr std::uint32_t kUnusedBits = 0;

TEST(FaultStops, EveryFaultFlagHasExactlyOneRuleWithItsReason) {
  for (std::uint32_t bit = 0; bit <= kLastFaultBit; ++bit) {
    const std::uint32_t flag = 1u << bit;
    if (flag & kUnusedBits) continue;
    int rules = 0;
    for (const FaultStopRule& r : fault_stop_table()) {
      if (r.flag == flag) {
        ++rules;
        EXPECT_GT(r.reason.size(), 20u) << fault_name(flag);
        EXPECT_NE(r.stop, StopKind::kNone) << fault_name(flag);
        EXPECT_NE(r.stop, StopKind::kBraking) << fault_name(flag);  // the SRPAR cannot brake
        // The braking rig: no compliant stop; where it stops otherwise, it says why.
        EXPECT_NE(r.braking_stop, StopKind::kNone) << fault_name(flag);
        EXPECT_NE(r.braking_stop, StopKind::kCompliant) << fault_name(flag);
        if (r.braking_reason.empty()) {
          EXPECT_EQ(r.braking_stop, r.stop) << fault_name(flag);
        } else {
          EXPECT_GT(r.braking_reason.size(), 20u) << fault_name(flag);
        }
      }
    }
    EXPECT_EQ(rules, 1) << fault_name(flag);
  }
  // And no rule for a bit that is no FaultFlag.
  for (const FaultStopRule& r : fault_stop_table()) {
    EXPECT_EQ(r.flag & (r.flag - 1), 0u);
    EXPECT_LT(r.flag, 1u << (kLastFaultBit + 1));
    EXPECT_EQ(r.flag & kUnusedBits, 0u);
  }
}

TEST(FaultStops, TheDocsTableIsTheCodes) {
  // docs/safety.md prints fault_stop_table() row by row: it cannot drift from the code.
  const std::string path = std::string(SEACTL_CONFIG_DIR) + "/../docs/safety.md";
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  std::stringstream text;
  text << in.rdbuf();
  for (const FaultStopRule& r : fault_stop_table()) {
    const std::string row =
        "| " + std::string(fault_name(r.flag)) + " | " + std::string(to_string(r.stop)) + " | " +
        std::string(r.reason) + " | " + std::string(to_string(r.braking_stop)) + " | " +
        std::string(r.braking_reason.empty() ? "as for the SRPAR" : r.braking_reason) + " |\n";
    EXPECT_NE(text.str().find(row), std::string::npos) << path << " lacks the row\n" << row;
  }
}

TEST(FaultStops, TheHardestStopOfTheFlagsWins) {
  EXPECT_EQ(stop_for(kStopRequested, true), StopKind::kCompliant);
  EXPECT_EQ(stop_for(kFaultSpringForce, true), StopKind::kCompliant);
  EXPECT_EQ(stop_for(kFaultSpringForce, false), StopKind::kQuick);  // no law to release with
  EXPECT_EQ(stop_for(kStopRequested | kFaultStalePotentiometer, true), StopKind::kQuick);
  EXPECT_EQ(stop_for(kFaultAnkleAngle, true), StopKind::kQuick);
  EXPECT_EQ(stop_for(kFaultOscillation | kFaultSpringForce, true), StopKind::kQuick);
  EXPECT_EQ(stop_for(kFaultDrive | kStopRequested, true), StopKind::kDisable);
  EXPECT_EQ(stop_for(kFaultHal, false), StopKind::kDisable);
  EXPECT_EQ(stop_for(1u << 30, true), StopKind::kQuick);  // a flag with no rule
  EXPECT_EQ(stop_for(0, true), StopKind::kNone);
}

SupervisorLimits unit_limits(bool compliant) {
  SupervisorLimits l = test::unit_limits();
  l.stop_timeout_cycles = 200;
  l.compliant.available = compliant;
  l.compliant.ramp_time = 0.5;
  l.compliant.timeout = 3.0;
  l.compliant.rest_force = 10.0;
  return l;
}

// What the supervisor sees at cycle k: every sensor fresh, the spring at `force`.
SupervisorObservation seen(std::uint64_t k, double force) {
  SupervisorObservation o = test::fresh_observation(k);
  o.spring_force = force;
  return o;
}

TEST(CompliantStop, RampsTheReferenceOnAHalfCosineThenRestsThenDisables) {
  Supervisor s(unit_limits(true));
  std::uint64_t k = 0;
  s.observe(k, seen(k, 50.0));
  EXPECT_EQ(s.act(2.0, 5.0).command, 2.0);
  s.request_stop();
  ++k;
  s.observe(k, seen(k, 50.0));
  EXPECT_EQ(s.state(), telemetry::SupervisorState::kReleasing);
  EXPECT_EQ(s.stop_kind(), StopKind::kCompliant);
  // The law's command goes through, no quick stop, while the reference ramps.
  SupervisorAction a = s.act(2.0, 5.0);
  EXPECT_EQ(a.command, 2.0);
  EXPECT_FALSE(a.quick_stop);
  EXPECT_FALSE(a.disable);
  const double T = 0.5;
  for (int i = 2; i <= 500; ++i) {
    const ForceRelease r = s.force_release();
    const double t = (i - 1) * 0.001;  // the cycles the release has run
    ASSERT_NEAR(r.scale, 0.5 * (1.0 + std::cos(std::numbers::pi * t / T)), 1e-12) << i;
    ASSERT_NEAR(r.scale_rate, -0.5 * std::numbers::pi / T * std::sin(std::numbers::pi * t / T),
                1e-9)
        << i;
    ++k;
    s.observe(k, seen(k, 50.0 * r.scale));
    a = s.act(1.0, 3.0);
    ASSERT_EQ(a.command, 1.0) << i;
    ASSERT_EQ(s.state(), telemetry::SupervisorState::kReleasing) << i;
  }
  EXPECT_EQ(s.force_release().scale, 0.0);
  EXPECT_EQ(s.force_release().scale_rate, 0.0);
  // At zero force but the motor still moving: not at rest yet.
  ++k;
  s.observe(k, seen(k, 2.0));
  EXPECT_EQ(s.act(0.5, 3.0).command, 0.5);
  // At rest at zero force: the quick stop (from rest) on its own cycle, so that the drive passes
  // through quick stop active, and the disable in the next.
  ++k;
  s.observe(k, seen(k, 2.0));
  a = s.act(0.5, 0.2);
  EXPECT_EQ(a.command, 0.0);
  EXPECT_TRUE(a.quick_stop);
  EXPECT_FALSE(a.disable);
  EXPECT_FALSE(s.stopped());
  s.observe(k + 1, seen(k + 1, 2.0));
  a = s.act(0.5, 0.2);
  EXPECT_EQ(a.command, 0.0);
  EXPECT_FALSE(a.quick_stop);
  EXPECT_TRUE(a.disable);
  EXPECT_TRUE(s.stopped());
  // Stopped, the law's reference stays released (what telemetry shows is what is asked: 0).
  EXPECT_EQ(s.force_release().scale, 0.0);
  EXPECT_EQ(s.force_release().scale_rate, 0.0);
  EXPECT_FALSE(s.compliant_timed_out());
  EXPECT_NEAR(s.compliant_release_time(), 0.502, 1e-12);
  EXPECT_EQ(s.quick_stop_cycle(), k);
  EXPECT_EQ(s.stop_kind(), StopKind::kCompliant);
}

TEST(CompliantStop, NotAtRestByItsTimeoutIsTheQuickStop) {
  Supervisor s(unit_limits(true));
  s.observe(0, seen(0, 50.0));
  s.request_stop();
  s.observe(1, seen(1, 50.0));
  ASSERT_EQ(s.state(), telemetry::SupervisorState::kReleasing);
  // The patient keeps pushing: 50 N on the spring all along, the law's command goes through
  // until the timeout (3 s), then the quick stop.
  int acts = 0;
  SupervisorAction a;
  for (std::uint64_t k = 2; k < 5000; ++k) {
    a = s.act(1.0, 3.0);
    ++acts;
    if (s.state() != telemetry::SupervisorState::kReleasing) break;
    ASSERT_EQ(a.command, 1.0);
    s.observe(k, seen(k, 50.0));
  }
  EXPECT_NEAR(acts, 3000, 1);
  EXPECT_TRUE(a.quick_stop);
  EXPECT_EQ(a.command, 0.0);
  EXPECT_TRUE(s.compliant_timed_out());
  EXPECT_EQ(s.first_stop_kind(), StopKind::kCompliant);
  EXPECT_EQ(s.stop_kind(), StopKind::kQuick);
  EXPECT_EQ(s.state(), telemetry::SupervisorState::kStopping);
  s.observe(5000, seen(5000, 50.0));
  EXPECT_TRUE(s.act(1.0, 0.0).disable);  // the quick stop ends at rest as ever
  EXPECT_TRUE(s.stopped());
}

// A supervisor whose stop request at cycle 1 began a compliant stop, its first cycle of release
// done (the law's command went through).
Supervisor releasing(bool compliant = true) {
  Supervisor s(unit_limits(compliant));
  s.observe(0, seen(0, 50.0));
  s.request_stop();
  s.observe(1, seen(1, 50.0));
  s.act(1.0, 3.0);
  return s;
}

TEST(CompliantStop, AHarderFaultDuringTheReleaseTakesOver) {
  {  // the potentiometer at its rail: the quick stop
    Supervisor s = releasing();
    ASSERT_EQ(s.state(), telemetry::SupervisorState::kReleasing);
    SupervisorObservation o = seen(2, 50.0);
    o.potentiometer_status = hal::HalStatus::kOutOfRange;
    o.has_potentiometer = true;
    s.observe(2, o);
    const SupervisorAction a = s.act(1.0, 3.0);
    EXPECT_EQ(a.command, 0.0);
    EXPECT_TRUE(a.quick_stop);
    EXPECT_EQ(s.stop_kind(), StopKind::kQuick);
    EXPECT_EQ(s.quick_stop_cycle(), 2u);
  }
  {  // the drive faults: disabled at once
    Supervisor s = releasing();
    SupervisorObservation o = seen(2, 50.0);
    o.drive.state = hal::DriveState::kFault;
    s.observe(2, o);
    const SupervisorAction a = s.act(1.0, 3.0);
    EXPECT_TRUE(a.disable);
    EXPECT_TRUE(s.stopped());
    EXPECT_EQ(s.stop_kind(), StopKind::kDisable);
  }
  // The law's command not a number, or above the limit (refused, not clamped): the quick stop.
  for (const auto& [command, flag] :
       {std::pair{std::nan(""), kFaultNonFiniteCommand}, std::pair{101.0, kFaultCommandLimit}}) {
    Supervisor s = releasing();
    s.observe(2, seen(2, 50.0));
    const SupervisorAction a = s.act(command, 3.0);
    EXPECT_EQ(a.command, 0.0);
    EXPECT_TRUE(a.quick_stop);
    EXPECT_TRUE(s.faults() & flag) << fault_name(flag);
    EXPECT_EQ(s.stop_kind(), StopKind::kQuick);
  }
}

TEST(CompliantStop, WithoutAControllerThatCanReleaseTheStopIsQuick) {
  Supervisor s(unit_limits(false));
  s.observe(0, seen(0, 50.0));
  s.request_stop();
  s.observe(1, seen(1, 50.0));
  EXPECT_EQ(s.state(), telemetry::SupervisorState::kStopping);
  EXPECT_EQ(s.first_stop_kind(), StopKind::kQuick);
  const SupervisorAction a = s.act(1.0, 3.0);
  EXPECT_EQ(a.command, 0.0);
  EXPECT_TRUE(a.quick_stop);
}

TEST(CompliantStop, ResetClearsTheStopKind) {
  Supervisor s(unit_limits(true));
  s.observe(0, seen(0, 0.0));
  s.request_stop();
  s.observe(1, seen(1, 0.0));
  for (std::uint64_t k = 2; k < 1000 && !s.stopped(); ++k) {
    s.act(0.0, 0.0);
    s.observe(k, seen(k, 0.0));
  }
  ASSERT_TRUE(s.stopped());
  EXPECT_TRUE(s.reset());
  EXPECT_EQ(s.stop_kind(), StopKind::kNone);
  EXPECT_EQ(s.first_stop_kind(), StopKind::kNone);
  EXPECT_EQ(s.force_release().scale, 1.0);
}

// ---- closed loop, on the simulated rigs -------------------------------------------------

struct SimRig {
  config::RunConfig rc;
  std::unique_ptr<hal::HardwareBackend> sim;
  test::FaultInjectingBackend hw;
  std::unique_ptr<RigController> controller;
  SupervisorLimits limits;
  Supervisor supervisor;
  RigLoop loop;
  std::uint64_t cycle = 0;
  double max_abs_written = 0.0;
  bool all_finite = true;

  static config::RunConfig load(const std::string& file) {
    config::RunConfig rc = config::load_run_config(std::string(SEACTL_CONFIG_DIR) + file);
    rc.loop.clock = config::ClockKind::kSimulated;
    return rc;
  }
  SimRig(const std::string& file, bool compliant, double spring_force_limit = 0.0)
      : rc(load(file)),
        sim(hal::make_backend(rc)),
        hw(*sim),
        controller(run::make_rig_controller(rc)),
        limits(make_limits(rc, compliant, spring_force_limit, *controller)),
        supervisor(limits),
        loop(hw, *controller, supervisor, nullptr, {}, rc.sample_time()) {
    EXPECT_EQ(hw.configure_all(), hal::HalStatus::kOk);
    EXPECT_EQ(hw.activate_all(), hal::HalStatus::kOk);
    EXPECT_EQ(hw.drive().enable(), hal::HalStatus::kOk);
  }
  static SupervisorLimits make_limits(const config::RunConfig& c, bool compliant, double force,
                                      const RigController& ctl) {
    SupervisorLimits l = run::supervisor_limits(c);
    l.compliant.available = compliant;
    run::fit_controlled_stop(l, ctl);
    if (force > 0.0) l.spring_force = force;
    return l;
  }
  CycleVerdict step() {
    const CycleTiming t{cycle, static_cast<std::int64_t>(cycle) * 1'000'000,
                        static_cast<std::int64_t>(cycle) * 1'000'000, 0, 0};
    ++cycle;
    const CycleVerdict v = loop.cycle(t);
    const double c = loop.last_sample().command;
    all_finite = all_finite && std::isfinite(c);
    max_abs_written = std::max(max_abs_written, std::abs(c));
    return v;
  }
  double spring_force() const { return loop.last_sample().spring_force; }
  /// The true spring force, from the simulator (the measured one carries the potentiometer's
  /// noise).
  double true_spring_force() { return sim->ground_truth()->spring_force; }
  void run_to_the_end() {
    for (int k = 0; k < 10000 && step() == CycleVerdict::kContinue; ++k) {
    }
  }
};

/// Runs the SRPAR's default run until the spring carries at least `force` [N], then asks for a
/// stop; returns the true spring force once the rig is stopped and disabled.
double srpar_spring_force_after_a_stop_request(bool compliant, double force, SimRig** out) {
  static std::unique_ptr<SimRig> keep[2];
  keep[compliant] = std::make_unique<SimRig>("/srpar/run_default.yaml", compliant);
  SimRig& r = *keep[compliant];
  *out = &r;
  for (int k = 0; k < 10000 && std::abs(r.true_spring_force()) < force; ++k) r.step();
  EXPECT_GE(std::abs(r.true_spring_force()), force);
  r.loop.request_stop();
  r.run_to_the_end();
  EXPECT_TRUE(r.supervisor.stopped());
  return r.true_spring_force();
}

TEST(CompliantStopOnTheRig, TheSrparsStopRequestReleasesTheSpringWhereTheQuickStopHoldsIt) {
  SimRig* quick = nullptr;
  SimRig* compliant = nullptr;
  const double f_quick = srpar_spring_force_after_a_stop_request(false, 60.0, &quick);
  const double f_compliant = srpar_spring_force_after_a_stop_request(true, 60.0, &compliant);
  ASSERT_TRUE(quick && compliant);
  EXPECT_EQ(quick->supervisor.first_stop_kind(), StopKind::kQuick);
  EXPECT_EQ(compliant->supervisor.first_stop_kind(), StopKind::kCompliant);
  EXPECT_EQ(compliant->supervisor.stop_kind(), StopKind::kCompliant);  // at rest, in time
  EXPECT_FALSE(compliant->supervisor.compliant_timed_out());
  // The quick stop freezes the motor with the spring loaded (more than half the force it had);
  // the compliant stop ends with it below the rest force (10 N, the measured force's test; the
  // true one within the potentiometer's noise of it).
  EXPECT_GT(std::abs(f_quick), 30.0) << f_quick;
  EXPECT_LT(std::abs(f_compliant), 12.0) << f_compliant;
  const double t = compliant->supervisor.compliant_release_time();
  EXPECT_GE(t, compliant->limits.compliant.ramp_time);
  EXPECT_LT(t, compliant->limits.compliant.timeout);
  EXPECT_TRUE(compliant->all_finite);
  EXPECT_LE(compliant->max_abs_written, compliant->limits.command);
  std::printf(
      "stop request at >= 60 N: the quick stop leaves %.1f N on the spring, the "
      "compliant stop %.1f N, at rest %.3f s after the request\n",
      f_quick, f_compliant, t);
}

TEST(CompliantStopOnTheRig, TheSrparsSpringForceFaultIsReleased) {
  // A limit below what the run reaches (~90 N): the compliant stop brings the force under the
  // rest force instead of holding it above the limit.
  SimRig r("/srpar/run_default.yaml", true, 60.0);
  for (int k = 0; k < 10000 && r.supervisor.running(); ++k) r.step();
  ASSERT_FALSE(r.supervisor.running());
  EXPECT_TRUE(r.supervisor.first_faults() & kFaultSpringForce);
  EXPECT_EQ(r.supervisor.first_stop_kind(), StopKind::kCompliant);
  r.run_to_the_end();
  EXPECT_TRUE(r.supervisor.stopped());
  EXPECT_EQ(r.supervisor.stop_kind(), StopKind::kCompliant);
  EXPECT_LT(std::abs(r.true_spring_force()), 12.0);
  std::printf("spring force above 60 N: released to %.1f N (true), at rest %.3f s after\n",
              r.true_spring_force(), r.supervisor.compliant_release_time());
}

TEST(CompliantStopOnTheRig, TheSrparsSensorFaultIsTheQuickStop) {
  // A potentiometer at its rail is no force sensing: the quick stop, at once.
  SimRig r("/srpar/run_default.yaml", true);
  for (int k = 0; k < 500; ++k) r.step();
  r.hw.pot_fault = test::FaultInjectingBackend::Fault::kRail;
  for (int k = 0; k < 10 && r.supervisor.running(); ++k) r.step();
  ASSERT_FALSE(r.supervisor.running());
  EXPECT_EQ(r.supervisor.first_stop_kind(), StopKind::kQuick);
  EXPECT_EQ(r.supervisor.quick_stop_cycle(), r.supervisor.fault_cycle());
}

TEST(BrakingStopOnTheRig, TheRotaryJointsStopRequestBrakesItToRestWhereTheQuickStopCoasts) {
  // Its cascade holds a payload: releasing it would drop it. The same request mid-move (1 s
  // into the first move, cruising at 1 rad/s) brakes it on the run file's braking deceleration
  // to rest (half-cosine: T = pi / 2 x v0 / a), then the torque goes off; with the braking stop
  // not available the quick stop takes the torque off at once and the joint coasts on its
  // friction. Measured with the simulator's true link velocity.
  auto run = [](bool braking, double& peak, double& at_stop, double& coast_angle) {
    SimRig r("/fourbythree/run_default.yaml", braking);
    EXPECT_TRUE(r.controller->can_brake());
    for (int k = 0; k < 1500; ++k) r.step();
    r.loop.request_stop();
    r.step();
    const double angle_at_request = r.sim->ground_truth()->angle;
    peak = 0.0;
    at_stop = -1.0;
    while (!r.supervisor.stopped() && r.cycle < 8000) {
      r.step();
      peak = std::max(peak, std::abs(r.sim->ground_truth()->velocity));
      if (at_stop < 0.0 && r.supervisor.state() == telemetry::SupervisorState::kStopping) {
        at_stop = std::abs(r.sim->ground_truth()->velocity);
      }
    }
    coast_angle = r.sim->ground_truth()->angle - angle_at_request;
    return std::make_pair(
        r.supervisor.first_stop_kind(),
        static_cast<double>(r.supervisor.quick_stop_cycle() - r.supervisor.fault_cycle()) *
            r.rc.sample_time());
  };
  double peak = 0.0, at_quick = 0.0, travel = 0.0;
  const auto [kind, brake_time] = run(true, peak, at_quick, travel);
  std::printf(
      "[ measured ] rotary stop request, braking: %s, %.3f s to rest (link at %.4f rad/s then, "
      "peak %.3f), %.4f rad travelled after the request\n",
      std::string(to_string(kind)).c_str(), brake_time, at_quick, peak, travel);
  const double a =
      *SimRig::load("/fourbythree/run_default.yaml").supervisor.braking_stop.deceleration;
  const double T = 0.5 * std::numbers::pi * 1.0 / a;
  EXPECT_EQ(kind, StopKind::kBraking);
  // Not at rest before the brake's end; after it the cascade may hunt a little on the joint's
  // Coulomb friction and backlash (the link creeping at 0.06-0.09 rad/s for up to 0.6 s, a
  // stick-slip cycle of the PI at a hold) before a quarter spring period at rest: within the
  // braking stop's timeout.
  EXPECT_GT(brake_time, T - 0.02);
  EXPECT_LT(brake_time,
            SimRig::load("/fourbythree/run_default.yaml").supervisor.braking_stop.timeout);
  EXPECT_LT(at_quick, 0.05 + 0.01);  // rest_velocity, and the estimate's lag
  EXPECT_LT(peak, 1.05);             // never faster than the 1 rad/s cruise
  // Half the stop's duration at the cruise speed, v0 T / 2, within the cascade's lag (the link
  // trails its reference by up to 25 mrad in this run).
  EXPECT_NEAR(travel, 0.5 * 1.0 * T, 0.03);

  double coast_peak = 0.0, coast_at = 0.0, coast_travel = 0.0;
  const auto [quick_kind, quick_time] = run(false, coast_peak, coast_at, coast_travel);
  std::printf(
      "[ measured ] the same with the quick stop: %s after %.3f s, link still at %.3f rad/s "
      "when the drive is disabled, %.4f rad travelled after the request\n",
      std::string(to_string(quick_kind)).c_str(), quick_time, coast_at, coast_travel);
  EXPECT_EQ(quick_kind, StopKind::kQuick);
}

TEST(CompliantStopOnTheRig, TheRunFilesSettingsReachTheStopAndTheSummary) {
  // A run of the SRPAR's default file with a 1 s ramp, through the session as `seactl run`.
  config::RunConfig rc = SimRig::load("/srpar/run_default.yaml");
  rc.supervisor.compliant_stop.ramp_time = 1.0;
  rc.loop.duration = 2.0;
  rc.telemetry.enabled = false;
  const std::unique_ptr<hal::HardwareBackend> hw = hal::make_backend(rc);
  const run::RunSummary s = run::run_session(rc, *hw);
  EXPECT_EQ(s.outcome, run::RunOutcome::kCompleted) << s.stop_reason;
  EXPECT_EQ(s.first_stop_kind, StopKind::kCompliant);
  EXPECT_EQ(s.stop_kind, StopKind::kCompliant);
  EXPECT_FALSE(s.compliant_timed_out);
  EXPECT_GE(s.compliant_release_time, 1.0);
  EXPECT_LT(s.compliant_release_time, rc.supervisor.compliant_stop.timeout);
  // The run's own cycles, then the release (counted in the run's cycles, not in its figures).
  EXPECT_GE(s.cycles, 3000u);
}

TEST(BrakingStopOnTheRig, TheRunFilesSettingsReachTheStopAndTheSummary) {
  // The rotary joint's default file cut at 1.5 s (cruising): the end of the run brakes it, and
  // a rest velocity above the cruise speed ends the braking stop at once, with its settings.
  config::RunConfig rc = SimRig::load("/fourbythree/run_default.yaml");
  rc.loop.duration = 1.5;
  rc.telemetry.enabled = false;
  const SupervisorLimits l = run::supervisor_limits(rc);
  EXPECT_TRUE(l.compliant.available && l.compliant.braking);
  EXPECT_EQ(l.compliant.timeout, rc.supervisor.braking_stop.timeout);
  EXPECT_EQ(l.compliant.rest_velocity, rc.supervisor.braking_stop.rest_velocity);
  const auto run = [](const config::RunConfig& c) {
    const std::unique_ptr<hal::HardwareBackend> hw = hal::make_backend(c);
    return run::run_session(c, *hw);
  };
  const run::RunSummary s = run(rc);
  std::printf("[ measured ] rotary run cut at 1.5 s: %s, at rest %.3f s after the end\n",
              std::string(to_string(s.stop_kind)).c_str(), s.compliant_release_time);
  EXPECT_EQ(s.outcome, run::RunOutcome::kCompleted) << s.stop_reason;
  EXPECT_EQ(s.first_stop_kind, StopKind::kBraking);
  EXPECT_EQ(s.stop_kind, StopKind::kBraking);
  EXPECT_FALSE(s.compliant_timed_out);
  // From ~1 rad/s on the run file's deceleration: T = pi / 2 x 1 / a.
  EXPECT_GT(s.compliant_release_time,
            0.5 * 0.5 * std::numbers::pi / *rc.supervisor.braking_stop.deceleration);
  EXPECT_LT(s.compliant_release_time, rc.supervisor.braking_stop.timeout);
  // "At rest" already at the cruise speed (link and motor):
  rc.supervisor.braking_stop.rest_velocity = 1.5;
  rc.supervisor.standstill_velocity = 1.5;
  const run::RunSummary at_once = run(rc);
  EXPECT_EQ(at_once.stop_kind, StopKind::kBraking);
  EXPECT_LT(at_once.compliant_release_time, l.compliant.rest_dwell + 0.005);
  rc.supervisor.braking_stop.rest_velocity = 0.05;
  rc.supervisor.standstill_velocity = 1.0;
  rc.supervisor.braking_stop.timeout = 0.05;  // shorter than the brake: the quick stop follows
  const run::RunSummary timed_out = run(rc);
  EXPECT_EQ(timed_out.first_stop_kind, StopKind::kBraking);
  EXPECT_EQ(timed_out.stop_kind, StopKind::kQuick);
  EXPECT_TRUE(timed_out.compliant_timed_out);
}

}  // namespace
}  // namespace seactl::loop
