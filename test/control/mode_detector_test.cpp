#include "seactl/control/mode_detector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace seactl {
namespace {

ModeDetectorThresholds table1_spec(double dwell) { return {0.1, 1.0, 2.0, 0.1, dwell}; }

Eigen::Matrix3d eq36() {
  Eigen::Matrix3d p;
  p << 0.95, 0.05, 0.0, 0.0, 0.9, 0.1, 0.0, 0.1, 0.9;
  return p;
}

ModeDetectorParams params(double dwell) { return {table1_spec(dwell), eq36(), 1e-3}; }

TEST(ModeDetector, Eq38IsAFirstOrderLowPassOfTheSpeed) {
  ModeDetector d(params(0.0), OperationMode::kResistive);
  // A constant |w_l| = 3 rad/s: w^f approaches 3 as 1 - (1 - rho)^k, rho = 2 pi 0.1 1e-3.
  const double rho = 2.0 * std::numbers::pi * 0.1 * 1e-3;
  for (int k = 0; k < 2000; ++k) d.step(-3.0, 0.0);
  EXPECT_NEAR(d.filtered_velocity(), 3.0 * (1.0 - std::pow(1.0 - rho, 1999)), 1e-12);
}

TEST(ModeDetector, Eq37WithTable1Numbering) {
  // Slow and away from neutral: resistive. Fast: passive. Slow near neutral: fixed, but only
  // from the fixed mode itself (Eq. 36 never re-enters it).
  ModeDetector d(params(0.0), OperationMode::kFixed);
  d.step(0.0, 0.2);
  EXPECT_EQ(d.mode(), OperationMode::kResistive);
  for (int k = 0; k < 30000; ++k) d.step(4.0, 0.2);  // w^f -> 4 > 2
  EXPECT_EQ(d.mode(), OperationMode::kPassive);
  for (int k = 0; k < 60000; ++k) d.step(0.0, 0.0);  // slow, neutral: Eq. 37 says fixed...
  EXPECT_EQ(d.mode(), OperationMode::kPassive);      // ...but P(passive -> fixed) = 0
  for (int k = 0; k < 10; ++k) d.step(0.0, 0.3);
  EXPECT_EQ(d.mode(), OperationMode::kResistive);  // P(passive -> resistive) = 0.1 > 0
}

TEST(ModeDetector, DwellTimeStopsChatter) {
  // The angle flickers across the threshold every 20 ms; with a 50 ms dwell the detector holds.
  ModeDetector d(params(0.05), OperationMode::kFixed);
  int changes = 0;
  for (int k = 0; k < 2000; ++k) {
    d.step(0.0, (k / 20) % 2 ? 0.11 : 0.09);
    changes += d.changed() ? 1 : 0;
  }
  EXPECT_EQ(changes, 0);
  // Held beyond the dwell, the new mode is taken once, 51 samples after it appears.
  ModeDetector e(params(0.05), OperationMode::kFixed);
  int k = 0;
  while (e.mode() == OperationMode::kFixed && k < 1000) {
    e.step(0.0, 0.2);
    ++k;
  }
  EXPECT_EQ(k, 51);
}

}  // namespace
}  // namespace seactl
