#include "seactl/control/impedance_law.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace seactl {
namespace {

TEST(ImpedanceLaw, Eq22) {
  SignalProfile traj;
  traj.type = SignalProfile::Type::kSine;
  traj.amplitude = 0.2;
  traj.frequency = 0.25;
  const ImpedanceLaw law({{15.0, 5.0}, traj, 0.03, 48.0});
  const double t = 0.3, phi = 0.05, w = -0.1;
  const double phid = 0.2 * std::sin(2 * std::numbers::pi * 0.25 * t);
  const double wd = 0.2 * 2 * std::numbers::pi * 0.25 * std::cos(2 * std::numbers::pi * 0.25 * t);
  const ImpedanceLaw::Output o = law.step(t, phi, w);
  EXPECT_NEAR(o.force, (15.0 * (phid - phi) + 5.0 * (wd - w)) / 0.03, 1e-9);
  EXPECT_NEAR(o.desired_velocity, wd, 1e-12);
  EXPECT_FALSE(o.limited);
}

TEST(ImpedanceLaw, TorqueLimitIsReported) {
  SignalProfile traj;
  traj.type = SignalProfile::Type::kConstant;
  traj.offset = 0.3;
  const ImpedanceLaw law({{200.0, 0.0}, traj, 0.03, 48.0});  // 200 * 0.3 = 60 N m > 48
  const ImpedanceLaw::Output o = law.step(0.0, 0.0, 0.0);
  EXPECT_TRUE(o.limited);
  EXPECT_NEAR(o.force * 0.03, 48.0, 1e-12);
}

// Issue 24 (one-sided checks): the torque limit on the other sign (a plantarflexion target
// beyond it), at the limit's magnitude with the force's own sign.
TEST(ImpedanceLaw, TorqueLimitHoldsOnBothSigns) {
  for (const double sign : {1.0, -1.0}) {
    SignalProfile traj;
    traj.type = SignalProfile::Type::kConstant;
    traj.offset = sign * 0.3;
    const ImpedanceLaw law({{200.0, 0.0}, traj, 0.03, 48.0});  // 200 * 0.3 = 60 N m > 48
    const ImpedanceLaw::Output o = law.step(0.0, 0.0, 0.0);
    EXPECT_TRUE(o.limited) << sign;
    EXPECT_NEAR(o.force * 0.03, sign * 48.0, 1e-12);
    // Inside the limit on that side: 100 * 0.3 = 30 N m, the law's own force.
    const ImpedanceLaw inside({{100.0, 0.0}, traj, 0.03, 48.0});
    const ImpedanceLaw::Output i = inside.step(0.0, 0.0, 0.0);
    EXPECT_FALSE(i.limited) << sign;
    EXPECT_NEAR(i.force * 0.03, sign * 30.0, 1e-12);
  }
}

// Issue 24: step_from, the law's blend from a start angle to its trajectory (b from 0 to 1),
// as Eq. 22 on the blended reference: b = 0 is the start, b = 1 with no rate is step() itself;
// and its torque limit on both signs (it had no test: a limit flag turned round passed).
TEST(ImpedanceLaw, StepFromBlendsFromTheStartAndLimitsOnBothSigns) {
  SignalProfile traj;
  traj.type = SignalProfile::Type::kConstant;
  traj.offset = 0.1;
  const ImpedanceLaw law({{15.0, 5.0}, traj, 0.03, 48.0});
  const double t = 0.3, phi = 0.05, w = -0.1, start = -0.2, rate = 2.0;
  for (const double b : {0.0, 0.25, 1.0}) {
    const ImpedanceLaw::Output o = law.step_from(t, phi, w, start, b, rate);
    const double qd = (1.0 - b) * start + b * 0.1, wd = rate * (0.1 - start);
    EXPECT_NEAR(o.desired_angle, qd, 1e-15) << b;
    EXPECT_NEAR(o.desired_velocity, wd, 1e-15) << b;
    EXPECT_NEAR(o.force, (15.0 * (qd - phi) + 5.0 * (wd - w)) / 0.03, 1e-9) << b;
    EXPECT_FALSE(o.limited) << b;
  }
  const ImpedanceLaw::Output end = law.step_from(t, phi, w, start, 1.0, 0.0);
  const ImpedanceLaw::Output plain = law.step(t, phi, w);
  EXPECT_EQ(end.force, plain.force);
  EXPECT_EQ(end.desired_angle, plain.desired_angle);
  // 200 N m/rad from a start 0.3 rad either side (b = 0): 60 N m > 48, limited with its sign.
  const ImpedanceLaw stiff({{200.0, 0.0}, traj, 0.03, 48.0});
  for (const double sign : {1.0, -1.0}) {
    const ImpedanceLaw::Output o = stiff.step_from(t, 0.0, 0.0, sign * 0.3, 0.0, 0.0);
    EXPECT_TRUE(o.limited) << sign;
    EXPECT_NEAR(o.force * 0.03, sign * 48.0, 1e-12) << sign;
    EXPECT_EQ(o.damping_force, 0.0) << sign;
  }
}

}  // namespace
}  // namespace seactl
