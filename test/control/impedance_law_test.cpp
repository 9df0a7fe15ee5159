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

}  // namespace
}  // namespace seactl
