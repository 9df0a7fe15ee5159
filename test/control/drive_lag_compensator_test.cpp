#include "seactl/control/drive_lag_compensator.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace seactl {
namespace {

constexpr double kTs = 1e-3;
// The two drives `seactl identify` measured on the simulated rig (issue 21's commissioning
// cases, /tmp runs of tools/identify/commissioning_goals.sh): the shipped EPOS tuning and its
// velocity loop's gains x 0.3.
constexpr DriveLagModel kShipped{0.987039, 115.524, 0.696612};
constexpr DriveLagModel kSlow{0.960199, 68.8083, 1.77479};

/// A lag simulated on its own, independent of the compensator's discretization: RK4 at
/// T_s / 200 with the command held over each sample, y = K x1 read at the sample instants.
class Rk4Lag {
 public:
  explicit Rk4Lag(const DriveLagModel& m)
      : k_(m.gain), w_(2.0 * std::numbers::pi * m.natural_frequency), z_(m.damping) {}
  double sample(double u) {
    const double y = k_ * x1_;
    constexpr int kSub = 200;
    const double h = kTs / kSub;
    const auto f = [&](double a, double b, double& da, double& db) {
      da = b;
      db = -w_ * w_ * a - 2.0 * z_ * w_ * b + w_ * w_ * u;
    };
    for (int i = 0; i < kSub; ++i) {
      double a1, b1, a2, b2, a3, b3, a4, b4;
      f(x1_, x2_, a1, b1);
      f(x1_ + 0.5 * h * a1, x2_ + 0.5 * h * b1, a2, b2);
      f(x1_ + 0.5 * h * a2, x2_ + 0.5 * h * b2, a3, b3);
      f(x1_ + h * a3, x2_ + h * b3, a4, b4);
      x1_ += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
      x2_ += h / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
    }
    return y;
  }

 private:
  double k_, w_, z_, x1_ = 0.0, x2_ = 0.0;
};

TEST(DriveLagCompensator, ItsCoefficientsAreScipysZohRatio) {
  // scipy 1.17.1: cont2discrete(([K w^2], [1, 2 zeta w, w^2]), 1e-3, 'zoh') for both drives,
  // then polymul(num_shipped, den_slow) / polymul(den_shipped, num_slow), normalized.
  const std::array<double, 4> b{3.2469167636697693, -1.3312084132555599, -1.8905690573755254,
                                0.4978848399596007};
  const std::array<double, 4> a{1.0, -0.4433852783617428, -0.26713722216072805, 0.2193243305219123};
  const DriveLagCompensator c(kSlow, kShipped, kTs);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(c.numerator()[i], b[i], 1e-9) << "b_" << i;
    EXPECT_NEAR(c.denominator()[i], a[i], 1e-9) << "a_" << i;
  }
  // scipy's roots of the slow drive's numerator: its sampling zero.
  EXPECT_NEAR(c.sampling_zero(), -0.60295065, 1e-7);
  // And what that costs: |C| at 1 / 100 / 400 Hz (scipy freqz: 1.029, 4.403, 3.067).
  EXPECT_NEAR(std::abs(c.frequency_response(1.0)), 1.029, 1e-3);
  EXPECT_NEAR(std::abs(c.frequency_response(100.0)), 4.403, 1e-3);
  EXPECT_NEAR(std::abs(c.frequency_response(400.0)), 3.067, 1e-3);
}

TEST(DriveLagCompensator, TheMeasuredDriveThroughItAnswersAsTheTargetDoes) {
  DriveLagCompensator c(kSlow, kShipped, kTs);
  Rk4Lag slow(kSlow), shipped(kShipped);
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 20.0);
  double worst = 0.0, largest = 0.0;
  double u = 0.0;
  for (int k = 0; k < 3000; ++k) {
    if (k % 7 == 0) u = n(rng);  // steps and a 9 Hz sine: every frequency the drive passes
    const double cmd = u + 30.0 * std::sin(2.0 * std::numbers::pi * 9.0 * k * kTs);
    const double y_target = shipped.sample(cmd);
    const double y_through = slow.sample(c.step(cmd));
    worst = std::max(worst, std::abs(y_through - y_target));
    largest = std::max(largest, std::abs(y_target));
  }
  // Exact at the samples up to RK4's error (measured 2.2e-10 N of 85: 3e-12 of the signal).
  EXPECT_LT(worst, 1e-6 * largest) << "worst " << worst << " of " << largest;
  // Without it the slow drive is far off the target: the test can fail.
  Rk4Lag slow2(kSlow), shipped2(kShipped);
  double off = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double cmd = k < 100 ? 10.0 : -10.0;
    off = std::max(off, std::abs(slow2.sample(cmd) - shipped2.sample(cmd)));
  }
  EXPECT_GT(off, 3.0);
}

TEST(DriveLagCompensator, TheSameDriveIsPassedThrough) {
  DriveLagCompensator c(kShipped, kShipped, kTs);
  for (int k = 0; k < 50; ++k) {
    const double u = std::sin(0.3 * k) * 40.0;
    EXPECT_NEAR(c.step(u), u, 1e-10);
  }
}

TEST(DriveLagCompensator, AtRestItHoldsTheGainRatio) {
  DriveLagCompensator c(kSlow, kShipped, kTs);
  c.reset(10.0);
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(c.step(10.0), 10.0 * kShipped.gain / kSlow.gain, 1e-10);
  }
}

TEST(DriveLagCompensator, ItRefusesADriveItCannotInvertAndNamesTheField) {
  const auto message = [](const DriveLagModel& m, const DriveLagModel& t) {
    try {
      DriveLagCompensator c(m, t, kTs);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // A 5 Hz drive at 1 kHz: its sampling zero is near -1.
  const std::string slow = message({1.0, 5.0, 0.7}, kShipped);
  EXPECT_NE(slow.find("sampling zero"), std::string::npos) << slow;
  EXPECT_NE(message({1.0, 68.8, 0.0}, kShipped).find("measured drive's damping"),
            std::string::npos);
  EXPECT_NE(message(kSlow, {-1.0, 115.5, 0.7}).find("target drive's gain"), std::string::npos);
  EXPECT_NE(message(kSlow, {1.0, std::nan(""), 0.7}).find("target drive's natural_frequency"),
            std::string::npos);
}

}  // namespace
}  // namespace seactl
