// The drive's velocity loop inverted (velocity_loop_inverse.h), checked on a loop it did not
// write: a PI velocity loop on the motor's inertia and damping, integrated at 10 us, turning a
// spring (a fixed-mode SEA as the motor sees it: tau_L = k theta), its set-point the 1 kHz
// feedforward held. The motor angle must follow a 50 ms minimum-jerk move; without the
// correction it lags the ramp and then overshoots.
#include "seactl/control/velocity_loop_inverse.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace seactl {
namespace {

// The rig drive's loop (config/srpar/platform.yaml rig_loops) on the SRPAR's motor side.
constexpr double kJ = 2.755e-5, kC = 2.0e-5, kKt = 0.0302, kKp = 0.344, kKi = 32.4;
constexpr double kSpring = 0.0127;  // K_s / (rho N_p)^2 [N m/rad]
constexpr double kTs = 1e-3;

// Minimum-jerk move of the motor angle, 0 -> `travel` over `duration`.
double angle_at(double t, double travel, double duration) {
  const double u = std::clamp(t / duration, 0.0, 1.0);
  return travel * u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

/// Largest |theta - theta_r| after the move ends, in % of the travel; with or without the
/// correction.
double overshoot_after(bool corrected) {
  const double travel = 20.0, duration = 0.05;  // rad (a 100 N step's ~ 20 rad of motor)
  VelocityLoopInverse inverse({kTs, kJ, kC, kKt, kKp, kKi});
  inverse.reset();
  double w = 0.0, theta = 0.0, integral = 0.0, worst = 0.0;
  const int sub = 100;
  const double h = kTs / sub;
  for (int k = 0; k < 400; ++k) {
    const double t = k * kTs;
    const double w_r = (angle_at(t + kTs, travel, duration) - angle_at(t, travel, duration)) / kTs;
    const double load = kSpring * angle_at(t, travel, duration);
    const double u = w_r + (corrected ? inverse.step(w_r, load) : 0.0);
    for (int s = 0; s < sub; ++s) {
      const double e = u - w;
      integral += e * h;
      const double i = kKp * e + kKi * integral;
      w += h * (kKt * i - kC * w - kSpring * theta) / kJ;
      theta += h * w;
    }
    if (t > duration) worst = std::max(worst, std::abs(theta - travel));
  }
  return 100.0 * worst / travel;
}

TEST(VelocityLoopInverse, TheMotorFollowsAMoveWithoutTheLoopsOvershoot) {
  const double plain = overshoot_after(false), corrected = overshoot_after(true);
  std::printf(
      "[ measured ] motor angle beyond a 50 ms move: %.2f %% fed w_r alone, %.3f %% with "
      "the loop's inverse\n",
      plain, corrected);
  EXPECT_GT(plain, 2.0);      // what the inverse is for (measured 2.77 %)
  EXPECT_LT(corrected, 0.5);  // the 1 kHz hold and the backward differences (0.17 %)
  EXPECT_LT(corrected, 0.1 * plain);
}

TEST(VelocityLoopInverse, RefusesAMissingLoop) {
  EXPECT_THROW(VelocityLoopInverse({kTs, kJ, kC, kKt, 0.0, kKi}), std::invalid_argument);
  EXPECT_THROW(VelocityLoopInverse({kTs, 0.0, kC, kKt, kKp, kKi}), std::invalid_argument);
}

}  // namespace
}  // namespace seactl
