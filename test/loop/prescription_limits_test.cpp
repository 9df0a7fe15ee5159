// The prescription's limits in the supervisor (issue 22, item 2): the range of motion, the
// interaction torque J F_s and the ankle's speed, each on both sides and with both signs on an
// asymmetric prescription inside asymmetric device limits, each ending in the compliant stop
// (the quick stop where the controller cannot release the force), and a harder device fault
// during that release turning it into the quick stop. Without a prescription nothing trips.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "../support/supervisor_fixture.h"
#include "seactl/loop/supervisor.h"

namespace seactl::loop {
namespace {

/// Device limits (asymmetric) and a prescription inside them (asymmetric the other way).
SupervisorLimits limits() {
  SupervisorLimits l;
  l.angle_lower = -0.6;
  l.angle_upper = 0.3;
  l.motor_speed = 100.0;
  l.spring_force = 500.0;
  l.command = 80.0;
  l.watchdogs.stop = false;
  l.watchdogs.sample_time = 0.001;
  l.compliant.available = true;
  l.prescription.angle_lower = -0.25;
  l.prescription.angle_upper = 0.2;
  l.prescription.spring_force = 300.0;  // e.g. 9 N m over J = 0.03 m/rad
  l.prescription.ankle_speed = 2.0;
  return l;
}

SupervisorObservation seen(std::uint64_t k, double angle, double velocity, double force) {
  SupervisorObservation o = test::fresh_observation(k);
  o.angle = angle;
  o.velocity = velocity;
  o.spring_force = force;
  return o;
}

TEST(PrescriptionLimits, EveryOneHoldsOnBothSidesAndBothSigns) {
  struct Case {
    const char* name;
    double angle, velocity, force;
    std::uint32_t expected;  // 0: no fault
  };
  const Case cases[] = {
      {"inside everything", 0.0, 0.0, 0.0, 0},
      {"just inside the lower edge", -0.249, 0.0, 0.0, 0},
      {"just below the lower edge", -0.251, 0.0, 0.0, kFaultRangeOfMotion},
      {"just inside the upper edge", 0.199, 0.0, 0.0, 0},
      {"just above the upper edge", 0.201, 0.0, 0.0, kFaultRangeOfMotion},
      // The mirror of the other side: a check that used one edge for both fails here.
      {"at the mirror of the lower edge", 0.22, 0.0, 0.0, kFaultRangeOfMotion},
      {"inside at the mirror of the upper edge", -0.22, 0.0, 0.0, 0},
      // Beyond the device too: both faults, the device's among them.
      {"beyond the URDF's upper limit", 0.31, 0.0, 0.0, kFaultRangeOfMotion | kFaultAnkleAngle},
      {"torque above, tension", 0.0, 0.0, 301.0, kFaultInteractionTorque},
      {"torque above, compression", 0.0, 0.0, -301.0, kFaultInteractionTorque},
      {"torque inside, compression", 0.0, 0.0, -299.0, 0},
      {"torque inside, tension", 0.0, 0.0, 299.0, 0},
      {"speed above, positive", 0.0, 2.01, 0.0, kFaultAnkleSpeed},
      {"speed above, negative", 0.0, -2.01, 0.0, kFaultAnkleSpeed},
      {"speed inside, negative", 0.0, -1.99, 0.0, 0},
      {"speed inside, positive", 0.0, 1.99, 0.0, 0},
  };
  for (const Case& c : cases) {
    Supervisor s(limits());
    s.observe(0, seen(0, c.angle, c.velocity, c.force));
    const SupervisorAction a = s.act(1.0, 0.0);
    if (c.expected == 0) {
      EXPECT_TRUE(s.running()) << c.name << ": " << fault_name(s.faults());
      EXPECT_EQ(a.command, 1.0) << c.name;
    } else {
      EXPECT_EQ(s.first_faults(), c.expected) << c.name << ": " << fault_name(s.first_faults());
    }
  }
}

TEST(PrescriptionLimits, EachGetsTheCompliantStopWhereTheLawCanRelease) {
  for (const std::uint32_t flag :
       {kFaultRangeOfMotion, kFaultInteractionTorque, kFaultAnkleSpeed}) {
    EXPECT_EQ(stop_for(flag, true), StopKind::kCompliant) << fault_name(flag);
    EXPECT_EQ(stop_for(flag, false), StopKind::kQuick) << fault_name(flag);
    // With a sensor fault the same cycle, the sensor's quick stop wins.
    EXPECT_EQ(stop_for(flag | kFaultStalePotentiometer, true), StopKind::kQuick);
  }
  struct Case {
    const char* name;
    double angle, velocity, force;
  };
  const Case cases[] = {{"range of motion", -0.3, 0.0, 0.0},
                        {"interaction torque", 0.0, 0.0, 320.0},
                        {"ankle speed", 0.0, -2.5, 0.0}};
  for (const Case& c : cases) {
    for (bool available : {true, false}) {
      SupervisorLimits l = limits();
      l.compliant.available = available;
      Supervisor s(l);
      s.observe(0, seen(0, c.angle, c.velocity, c.force));
      const SupervisorAction a = s.act(1.0, 5.0);
      if (available) {
        EXPECT_EQ(s.state(), telemetry::SupervisorState::kReleasing) << c.name;
        EXPECT_EQ(s.stop_kind(), StopKind::kCompliant) << c.name;
        EXPECT_EQ(a.command, 1.0) << c.name << ": the law releases the force";
        EXPECT_FALSE(a.quick_stop) << c.name;
      } else {
        EXPECT_EQ(s.state(), telemetry::SupervisorState::kStopping) << c.name;
        EXPECT_EQ(s.stop_kind(), StopKind::kQuick) << c.name;
        EXPECT_EQ(a.command, 0.0) << c.name;
        EXPECT_TRUE(a.quick_stop) << c.name;
      }
    }
  }
}

TEST(PrescriptionLimits, TheDevicesLimitDuringTheReleaseIsTheQuickStop) {
  // Past the prescribed edge the spring is released; if the ankle then runs on past the URDF's
  // travel, the device's quick stop takes over from that cycle.
  Supervisor s(limits());
  s.observe(0, seen(0, 0.25, 0.5, 0.0));
  EXPECT_EQ(s.act(1.0, 5.0).command, 1.0);
  EXPECT_EQ(s.first_stop_kind(), StopKind::kCompliant);
  s.observe(1, seen(1, 0.28, 0.5, 0.0));
  EXPECT_EQ(s.act(1.0, 5.0).command, 1.0);
  EXPECT_EQ(s.state(), telemetry::SupervisorState::kReleasing);
  s.observe(2, seen(2, 0.305, 0.5, 0.0));
  const SupervisorAction a = s.act(1.0, 5.0);
  EXPECT_EQ(a.command, 0.0);
  EXPECT_TRUE(a.quick_stop);
  EXPECT_EQ(s.stop_kind(), StopKind::kQuick);
  EXPECT_EQ(s.first_faults(), kFaultRangeOfMotion);
  EXPECT_NE(s.faults() & kFaultAnkleAngle, 0u);
}

TEST(PrescriptionLimits, ResetWaitsForTheAnkleBackInsideTheRange) {
  SupervisorLimits l = limits();
  l.compliant.available = false;
  Supervisor s(l);
  std::uint64_t k = 0;
  s.observe(k, seen(k, 0.21, 0.0, 0.0));
  EXPECT_TRUE(s.act(0.0, 0.0).quick_stop);  // the quick stop, on its own cycle
  ++k;
  s.observe(k, seen(k, 0.21, 0.0, 0.0));
  EXPECT_TRUE(s.act(0.0, 0.0).disable);  // at rest: disabled the cycle after
  ASSERT_TRUE(s.stopped());
  ++k;
  s.observe(k, seen(k, 0.21, 0.0, 0.0));
  s.act(0.0, 0.0);
  EXPECT_FALSE(s.reset());  // still past the edge
  ++k;
  s.observe(k, seen(k, 0.19, 0.0, 0.0));
  s.act(0.0, 0.0);
  EXPECT_TRUE(s.reset());
}

TEST(PrescriptionLimits, WithoutAPrescriptionNothingTrips) {
  // The defaults (a rotary joint, a test's limits): infinite, only the device's limits hold.
  SupervisorLimits l = limits();
  l.prescription = PrescriptionLimits{};
  Supervisor s(l);
  s.observe(0, seen(0, 0.29, 50.0, 499.0));
  s.act(1.0, 0.0);
  EXPECT_TRUE(s.running()) << fault_name(s.faults());
}

TEST(PrescriptionLimits, ANonFiniteAnkleSpeedIsANonFiniteMeasurement) {
  Supervisor s(limits());
  s.observe(0, seen(0, 0.0, std::numeric_limits<double>::quiet_NaN(), 0.0));
  s.act(1.0, 0.0);
  EXPECT_EQ(s.first_faults(), kFaultNonFiniteMeasurement);
  EXPECT_EQ(s.stop_kind(), StopKind::kQuick);
}

}  // namespace
}  // namespace seactl::loop
