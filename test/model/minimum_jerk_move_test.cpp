// The rotary joint's approach move (MinimumJerkMove): rest to rest, its peaks where the
// minimum-jerk profile has them, within both bounds in the shortest time, position the integral
// of its velocity.
#include "seactl/model/minimum_jerk_move.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace seactl {
namespace {

TEST(MinimumJerkMove, RestToRestWithinBothBoundsInTheShortestTime) {
  // (distance, v, a): speed-bound, acceleration-bound and a move down.
  struct Case {
    double q0, q1, v, a;
  };
  for (const Case c :
       {Case{0.0, 2.0, 1.0, 10.0}, Case{0.3, 0.35, 1.0, 0.2}, Case{0.83, 0.0, 1.0, 2.0}}) {
    const double t0 = 1.5;
    const MinimumJerkMove m(t0, c.q0, c.q1, c.v, c.a);
    const double d = std::abs(c.q1 - c.q0);
    const double T = std::max(1.875 * d / c.v, std::sqrt(10.0 / std::sqrt(3.0) * d / c.a));
    EXPECT_NEAR(m.duration(), T, 1e-9);
    EXPECT_NEAR(m.end_time(), t0 + T, 1e-9);
    double vmax = 0.0, amax = 0.0, q = c.q0;
    const double h = T / 20000.0;
    for (int k = 0; k < 20000; ++k) {
      const TrajectorySample mid = m.sample(t0 + (k + 0.5) * h);
      q += h * mid.velocity;
      vmax = std::max(vmax, std::abs(mid.velocity));
      amax = std::max(amax, std::abs(mid.acceleration));
      EXPECT_GE(mid.velocity * (c.q1 - c.q0), 0.0);  // never backwards
    }
    EXPECT_NEAR(q, c.q1, 1e-9);
    // One bound is met (to the sampling's resolution), neither is exceeded.
    EXPECT_LE(vmax, c.v * (1.0 + 1e-9));
    EXPECT_LE(amax, c.a * (1.0 + 1e-9));
    EXPECT_TRUE(std::abs(vmax - c.v) < 1e-6 * c.v || std::abs(amax - c.a) < 1e-4 * c.a);
    // At rest, at zero acceleration, at both ends, and held after.
    for (const double t : {t0, t0 + T, t0 + T + 5.0}) {
      EXPECT_NEAR(m.sample(t).velocity, 0.0, 1e-9);  // t0 + T - t0 is T to rounding
      EXPECT_NEAR(m.sample(t).acceleration, 0.0, 1e-9);
    }
    EXPECT_EQ(m.sample(t0).position, c.q0);
    EXPECT_NEAR(m.sample(t0 + T + 5.0).position, c.q1, 1e-15);
  }
}

TEST(MinimumJerkMove, NoDistanceNoMove) {
  const MinimumJerkMove m(0.0, 0.4, 0.4, 1.0, 2.0);
  EXPECT_EQ(m.duration(), 0.0);
  EXPECT_EQ(m.sample(0.0).position, 0.4);
  EXPECT_EQ(MinimumJerkMove().end_time(), 0.0);
}

}  // namespace
}  // namespace seactl
