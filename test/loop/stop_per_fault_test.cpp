// Issue 22, item 3's measurement: each fault, on both simulated rigs (their default run files),
// gets the stop fault_stop_table() gives it, and the stop ends at rest; the force and the motor
// velocity during the stop are measured from the simulator's truth and printed, one row a
// fault (docs/safety.md quotes them). A fault is injected 2 s into the run (a limit is lowered
// to below what the run reaches, so its fault comes when the run reaches it).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>

#include "../support/fault_injection.h"
#include "seactl/hal/backends.h"
#include "seactl/loop/rig_loop.h"
#include "seactl/loop/supervisor.h"
#include "seactl/run/run_session.h"
#include "seactl/run/supervisor_limits.h"

namespace seactl::loop {
namespace {

using Fault = test::FaultInjectingBackend::Fault;

struct StopCase {
  const char* name;
  const char* file;  // relative to config/
  std::uint32_t flag;
  std::function<void(config::RunConfig&, SupervisorLimits&)> before;  // limits, the sim's switch
  std::function<void(test::FaultInjectingBackend&, RigLoop&)> at_2s;  // an injected fault
};
void PrintTo(const StopCase& c, std::ostream* os) { *os << c.name; }

struct StopFigures {
  std::uint32_t faults = 0;
  StopKind first = StopKind::kNone, kind = StopKind::kNone;
  double time = 0.0;                                         ///< from the fault to stopped [s]
  double force_at = 0.0, force_peak = 0.0, force_end = 0.0;  // true |F_s| [N] / [N m]
  double velocity_at = 0.0, velocity_peak = 0.0, velocity_end = 0.0;  // true |w_m| [rad/s]
  double angle_at = 0.0, angle_end = 0.0;  // true ankle / link angle [rad]
  bool stopped = false;
};

constexpr std::uint64_t kFaultCycle = 2000;

StopFigures run_case(const StopCase& c, SupervisorLimits* out_limits, double* ramp_per_sample) {
  config::RunConfig rc = config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/" + c.file);
  rc.loop.clock = config::ClockKind::kSimulated;
  SupervisorLimits limits = run::supervisor_limits(rc);
  if (c.before) c.before(rc, limits);
  const std::unique_ptr<hal::HardwareBackend> sim = hal::make_backend(rc);
  test::FaultInjectingBackend hw(*sim);
  const std::unique_ptr<RigController> controller = run::make_rig_controller(rc);
  run::fit_controlled_stop(limits, *controller);
  Supervisor supervisor(limits);
  RigLoop loop(hw, *controller, supervisor, nullptr, {}, rc.sample_time());
  EXPECT_EQ(hw.configure_all(), hal::HalStatus::kOk);
  EXPECT_EQ(hw.activate_all(), hal::HalStatus::kOk);
  EXPECT_EQ(hw.drive().enable(), hal::HalStatus::kOk);
  *out_limits = limits;
  // What the SRPAR's velocity drive takes off the motor's speed in a sample of its quick stop;
  // the rotary joint's torque drive has no ramp (its quick stop removes the torque).
  *ramp_per_sample =
      rc.srpar ? rc.srpar->platform.drive.quick_stop_deceleration * rc.sample_time() : 0.0;
  StopFigures f;
  bool faulted = false;
  std::uint64_t fault_cycle = 0;
  for (std::uint64_t k = 0; k < 12000; ++k) {
    if (k == kFaultCycle && c.at_2s) {
      hw.active_from = k;
      c.at_2s(hw, loop);
    }
    const CycleTiming t{k, static_cast<std::int64_t>(k) * 1'000'000,
                        static_cast<std::int64_t>(k) * 1'000'000, 0, 0};
    const CycleVerdict v = loop.cycle(t);
    const hal::GroundTruth& g = *sim->ground_truth();
    const double force = std::abs(g.spring_force), velocity = std::abs(g.motor_velocity);
    if (!faulted && !supervisor.running()) {
      faulted = true;
      fault_cycle = k;
      f.force_at = force;
      f.velocity_at = velocity;
      f.angle_at = g.angle;
    }
    if (faulted) {
      f.force_peak = std::max(f.force_peak, force);
      f.velocity_peak = std::max(f.velocity_peak, velocity);
      f.force_end = force;
      f.velocity_end = velocity;
      f.angle_end = g.angle;
    }
    if (v == CycleVerdict::kStop) {
      f.stopped = true;
      f.time = static_cast<double>(k - fault_cycle) * rc.sample_time();
      break;
    }
  }
  f.faults = supervisor.first_faults();
  f.first = supervisor.first_stop_kind();
  f.kind = supervisor.stop_kind();
  return f;
}

class StopPerFault : public ::testing::TestWithParam<StopCase> {};

TEST_P(StopPerFault, GetsItsStopAndEndsAtRest) {
  const StopCase& c = GetParam();
  SupervisorLimits l;
  double ramp = 0.0;
  const StopFigures f = run_case(c, &l, &ramp);
  ASSERT_TRUE(f.stopped) << c.name;
  EXPECT_TRUE(f.faults & c.flag) << c.name << ": " << fault_name(f.faults);
  const StopKind want = stop_for(c.flag, l.compliant.available, l.compliant.braking);
  EXPECT_EQ(f.first, want) << c.name;
  const double timeout = l.stop_timeout_cycles * l.watchdogs.sample_time + 1e-9;
  if (want == StopKind::kCompliant) {
    // At rest at zero force within its timeout: the spring let go (rest force, with the
    // potentiometer's noise on the measured force the test uses: 2 N). The motor moves during
    // it: the force law follows the ankle.
    EXPECT_EQ(f.kind, StopKind::kCompliant) << c.name;
    EXPECT_LT(f.force_end, l.compliant.rest_force + 2.0) << c.name;
    EXPECT_LT(f.time, l.compliant.timeout) << c.name;
  } else if (want == StopKind::kBraking) {
    // At rest within its timeout, never faster than at the fault (it brakes, within the
    // measured velocity's noise of the first cycles: 0.05 rad/s), and the link's rest is a
    // motor at rest (the true motor velocity below the link's rest velocity, with the same
    // noise allowance).
    EXPECT_EQ(f.kind, StopKind::kBraking) << c.name;
    EXPECT_LT(f.time, l.compliant.timeout) << c.name;
    EXPECT_LE(f.velocity_peak, f.velocity_at + 0.05) << c.name;
    EXPECT_LT(f.velocity_end, l.compliant.rest_velocity + 0.05) << c.name;
    // At rest inside the device's travel (the load check leaves the braking distance from the
    // prescribed speed between the prescribed edge and the URDF's).
    EXPECT_GT(f.angle_end, l.angle_lower) << c.name;
    EXPECT_LT(f.angle_end, l.angle_upper) << c.name;
    std::printf("[ measured ] %s: braked from %.4f rad to rest at %.4f rad\n", c.name, f.angle_at,
                f.angle_end);
  } else if (want == StopKind::kQuick) {
    EXPECT_LE(f.time, timeout) << c.name;
    if (ramp > 0.0) {
      // The velocity drive's ramp: never faster than at the fault, at rest at its end (the
      // measured velocity below the standstill velocity; the true one within a sample's ramp).
      EXPECT_LE(f.velocity_peak, f.velocity_at + ramp) << c.name;
      EXPECT_LT(f.velocity_end, l.standstill_velocity + ramp) << c.name;
    }
  } else {
    EXPECT_EQ(f.time, 0.0) << c.name;  // disabled in the fault's cycle
  }
  std::printf("[ measured ] | %s | %s | %s | %.3f | %.1f | %.1f | %.1f | %.2f | %.2f | %.2f |\n",
              c.name, std::string(fault_name(f.faults)).c_str(),
              std::string(to_string(f.kind)).c_str(), f.time, f.force_at, f.force_peak, f.force_end,
              f.velocity_at, f.velocity_peak, f.velocity_end);
}

const char* kSrpar = "srpar/run_default.yaml";
const char* kRotary = "fourbythree/run_default.yaml";

void freeze_encoder(test::FaultInjectingBackend& b, RigLoop&) { b.encoder_fault = Fault::kFreeze; }
void freeze_drive(test::FaultInjectingBackend& b, RigLoop&) { b.drive_fault = Fault::kFreeze; }
void encoder_read_error(test::FaultInjectingBackend& b, RigLoop&) {
  b.encoder_fault = Fault::kReadError;
}
void stop_request(test::FaultInjectingBackend&, RigLoop& l) { l.request_stop(); }
void press_at_2s(config::RunConfig& rc, SupervisorLimits&) {
  rc.sim.emergency_stop.wired = true;
  rc.sim.emergency_stop.press_at = 2.0;
}

const StopCase kCases[] = {
    // The SRPAR (force [N], motor velocity [rad/s]).
    {"SRPAR stop request", kSrpar, kStopRequested, nullptr, stop_request},
    {"SRPAR spring force over 60 N", kSrpar, kFaultSpringForce,
     [](config::RunConfig&, SupervisorLimits& l) { l.spring_force = 60.0; }, nullptr},
    {"SRPAR angle over 0.05 rad", kSrpar, kFaultAnkleAngle,
     [](config::RunConfig&, SupervisorLimits& l) { l.angle_upper = 0.05; }, nullptr},
    {"SRPAR motor speed over 20 rad/s", kSrpar, kFaultMotorSpeed,
     [](config::RunConfig&, SupervisorLimits& l) { l.motor_speed = 20.0; }, nullptr},
    {"SRPAR motor encoder frozen", kSrpar, kFaultStaleEncoder, nullptr, freeze_encoder},
    {"SRPAR potentiometer frozen", kSrpar, kFaultStalePotentiometer, nullptr,
     [](test::FaultInjectingBackend& b, RigLoop&) { b.pot_fault = Fault::kFreeze; }},
    {"SRPAR potentiometer at its rail", kSrpar, kFaultSensorRange, nullptr,
     [](test::FaultInjectingBackend& b, RigLoop&) { b.pot_fault = Fault::kRail; }},
    {"SRPAR drive status frozen", kSrpar, kFaultStaleDrive, nullptr, freeze_drive},
    {"SRPAR potentiometer NaN", kSrpar, kFaultNonFiniteMeasurement | kFaultNonFiniteCommand,
     nullptr, [](test::FaultInjectingBackend& b, RigLoop&) { b.pot_fault = Fault::kNaN; }},
    {"SRPAR encoder read error", kSrpar, kFaultHal, nullptr, encoder_read_error},
    {"SRPAR emergency stop", kSrpar, kFaultEmergencyStop, press_at_2s, nullptr},
    // The rotary joint (spring torque [N m], motor velocity [rad/s] at the joint's theta).
    {"rotary stop request", kRotary, kStopRequested, nullptr, stop_request},
    {"rotary spring torque over 8 N m", kRotary, kFaultSpringForce,
     [](config::RunConfig&, SupervisorLimits& l) { l.spring_force = 8.0; }, nullptr},
    {"rotary angle over 1.0 rad", kRotary, kFaultAnkleAngle,
     [](config::RunConfig&, SupervisorLimits& l) { l.angle_upper = 1.0; }, nullptr},
    {"rotary motor speed over 0.8 rad/s", kRotary, kFaultMotorSpeed,
     [](config::RunConfig&, SupervisorLimits& l) { l.motor_speed = 0.8; }, nullptr},
    // The task's prescription, lowered (the prescribed edge before the URDF's).
    {"rotary prescribed range over 1.0 rad", kRotary, kFaultRangeOfMotion,
     [](config::RunConfig&, SupervisorLimits& l) { l.prescription.angle_upper = 1.0; }, nullptr},
    {"rotary prescribed speed over 0.8 rad/s", kRotary, kFaultAnkleSpeed,
     [](config::RunConfig&, SupervisorLimits& l) { l.prescription.ankle_speed = 0.8; }, nullptr},
    {"rotary prescribed spring torque over 8 N m", kRotary, kFaultInteractionTorque,
     [](config::RunConfig&, SupervisorLimits& l) { l.prescription.spring_force = 8.0; }, nullptr},
    {"rotary motor encoder frozen", kRotary, kFaultStaleEncoder, nullptr, freeze_encoder},
    {"rotary link encoder frozen", kRotary, kFaultStaleLinkEncoder, nullptr,
     [](test::FaultInjectingBackend& b, RigLoop&) { b.link_fault = Fault::kFreeze; }},
    {"rotary drive status frozen", kRotary, kFaultStaleDrive, nullptr, freeze_drive},
    {"rotary link encoder NaN", kRotary, kFaultNonFiniteMeasurement | kFaultNonFiniteCommand,
     nullptr, [](test::FaultInjectingBackend& b, RigLoop&) { b.link_fault = Fault::kNaN; }},
    {"rotary encoder read error", kRotary, kFaultHal, nullptr, encoder_read_error},
    {"rotary emergency stop", kRotary, kFaultEmergencyStop, press_at_2s, nullptr},
};

INSTANTIATE_TEST_SUITE_P(BothRigs, StopPerFault, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<StopCase>& p) {
                           std::string n = p.param.name;
                           for (char& ch : n) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return n;
                         });

}  // namespace
}  // namespace seactl::loop
