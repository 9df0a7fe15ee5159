#include <gtest/gtest.h>

#include <cmath>

#include "seactl/control/rrdmjls_force_controller.h"

namespace seactl {
namespace {

RrDmjlsGainTable table2() {
  RrDmjlsGainTable t;
  t.gains = {{{-0.0073, -2.787, 0.0, 0.0, 11.027},
              {-0.0073, -11.149, 0.0, 1.213, 74.983},
              {-0.0065, -16.724, 0.0, 1.516, 79.394}}};
  return t;
}

TEST(RrDmjlsForceController, Eq46AndTheIntegralOfEq24) {
  RrDmjlsForceController c({table2(), 1e-3, 523.6});
  const SrparForceMeasurement y{10.0, 0.0, 200.0, 1.0, 0.05};
  // First sample: x_int = 0, so u = K_a x_a.
  const double u0 = c.step(50.0, y, OperationMode::kResistive);
  EXPECT_NEAR(u0, -0.0073 * 200.0 - 11.149 * 10.0 + 1.213 * 0.05, 1e-12);
  // x_int integrated T_s (r - F_s) = 0.04.
  EXPECT_NEAR(c.integral_state(), 1e-3 * 40.0, 1e-15);
  const double u1 = c.step(50.0, y, OperationMode::kResistive);
  EXPECT_NEAR(u1 - u0, 74.983 * 0.04, 1e-12);
}

TEST(RrDmjlsForceController, ModeSwitchIsBumpless) {
  RrDmjlsForceController c({table2(), 1e-3, 523.6});
  const SrparForceMeasurement y{30.0, 0.0, -500.0, 2.0, 0.08};
  for (int k = 0; k < 500; ++k) c.step(60.0, y, OperationMode::kResistive);
  // What the resistive row outputs next, had it stayed:
  RrDmjlsForceController probe = c;
  const double stay = probe.step(60.0, y, OperationMode::kResistive);
  const double jump = c.step(60.0, y, OperationMode::kPassive);
  EXPECT_NEAR(jump, stay, 1e-9);
  EXPECT_EQ(c.active_mode(), OperationMode::kPassive);
}

TEST(RrDmjlsForceController, OutputLimitHoldsTheIntegral) {
  RrDmjlsForceController c({table2(), 1e-3, 5.0});
  const SrparForceMeasurement y{0.0, 0.0, 0.0, 0.0, 0.0};
  double u = 0.0;
  for (int k = 0; k < 5000; ++k) u = c.step(100.0, y, OperationMode::kFixed);
  EXPECT_EQ(u, 5.0);
  EXPECT_TRUE(c.output_limited());
  // The integral stopped where the output reached the limit: 11.027 x_int ~ 5.
  EXPECT_LT(c.integral_state() * 11.027, 5.0 + 11.027 * 1e-3 * 100.0);
  // The error reverses: the output leaves the limit within two samples. Without the hold,
  // x_int would be 5000 * 1e-3 * 100 = 500 and u would stay at the limit for ~5 s.
  double back = 5.0;
  for (int k = 0; k < 2; ++k) back = c.step(-100.0, y, OperationMode::kFixed);
  EXPECT_LT(back, 5.0);
  EXPECT_FALSE(c.output_limited());
}

// Issue 24 (one-sided checks): the output limit and its integral hold on the negative side as
// on the positive one (a force reference far below the measured force).
TEST(RrDmjlsForceController, OutputLimitHoldsTheIntegralOnTheNegativeSideToo) {
  RrDmjlsForceController c({table2(), 1e-3, 5.0});
  const SrparForceMeasurement y{0.0, 0.0, 0.0, 0.0, 0.0};
  double u = 0.0;
  for (int k = 0; k < 5000; ++k) u = c.step(-100.0, y, OperationMode::kFixed);
  EXPECT_EQ(u, -5.0);
  EXPECT_TRUE(c.output_limited());
  EXPECT_GT(c.integral_state() * 11.027, -5.0 - 11.027 * 1e-3 * 100.0);
  double back = -5.0;
  for (int k = 0; k < 2; ++k) back = c.step(100.0, y, OperationMode::kFixed);
  EXPECT_GT(back, -5.0);
  EXPECT_FALSE(c.output_limited());
}

}  // namespace
}  // namespace seactl
