// The rotary joint's braking reference (BrakingProfile, docs/safety.md "Braking stop"): from a
// moving start to rest on a half-cosine velocity whose deceleration never exceeds the bound and
// starts and ends at zero, its position the velocity's integral, held at rest after.
#include "seactl/model/braking_profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace seactl {
namespace {

TEST(BrakingProfile, StopsOnTheBoundWithoutAStepAndHoldsWhereTheVelocityIntegrates) {
  for (const double v0 : {1.0, -0.4, 2.5}) {
    const double a = 2.0, t0 = 3.0, q0 = 0.7;
    const BrakingProfile b(t0, q0, v0, a);
    const double T = 0.5 * std::numbers::pi * std::abs(v0) / a;
    EXPECT_NEAR(b.duration(), T, 1e-12);
    // At the start: the velocity it had, no deceleration yet (no step in the cascade's torque).
    EXPECT_EQ(b.sample(t0).velocity, v0);
    EXPECT_EQ(b.sample(t0).acceleration, 0.0);
    // Over the stop: |a| at most the bound (reached at T / 2), velocity toward zero, never past
    // it, and the position the trapezoid rule's integral of the velocity (to 1e-6 rad at
    // 0.1 ms steps).
    const double h = 1e-4;
    double peak = 0.0, integral = q0, previous_v = v0;
    for (double t = t0 + h; t <= t0 + T + 0.5; t += h) {
      const TrajectorySample s = b.sample(t);
      peak = std::max(peak, std::abs(s.acceleration));
      EXPECT_GE(s.velocity * v0, 0.0);
      EXPECT_LE(std::abs(s.velocity), std::abs(previous_v) + 1e-15);
      integral += 0.5 * h * (s.velocity + previous_v);
      previous_v = s.velocity;
      EXPECT_NEAR(s.position, integral, 1e-6) << v0 << " at " << t - t0;
    }
    EXPECT_NEAR(peak, a, 1e-6);
    // At rest at q0 + v0 T / 2 from T on.
    const TrajectorySample rest = b.sample(t0 + T + 10.0);
    EXPECT_EQ(rest.velocity, 0.0);
    EXPECT_EQ(rest.acceleration, 0.0);
    EXPECT_NEAR(rest.position, q0 + 0.5 * v0 * T, 1e-12);
    EXPECT_NEAR(b.rest_position(), rest.position, 1e-15);
    // Just before the end the deceleration has faded to zero too (no step into the hold).
    EXPECT_LT(std::abs(b.sample(t0 + T - 1e-6).acceleration), 1e-4 * a);
  }
}

TEST(BrakingProfile, FromRestItHoldsWhereItIs) {
  const BrakingProfile b(1.0, -0.2, 0.0, 2.0);
  EXPECT_EQ(b.duration(), 0.0);
  const TrajectorySample s = b.sample(1.0);
  EXPECT_EQ(s.position, -0.2);
  EXPECT_EQ(s.velocity, 0.0);
  EXPECT_EQ(s.acceleration, 0.0);
}

}  // namespace
}  // namespace seactl
