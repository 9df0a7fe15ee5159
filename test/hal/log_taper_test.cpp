#include "seactl/hal/log_taper.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace seactl::hal {
namespace {

TEST(LogTaper, EndsAndMiddleOfTheTaper) {
  const LogTaperCalibration c(5.0, 0.010, 10.0);
  EXPECT_NEAR(c.deflection_to_voltage(-0.005), 0.0, 1e-15);  // u = 0
  EXPECT_NEAR(c.deflection_to_voltage(0.005), 5.0, 1e-12);   // u = 1
  // u = 1/2: V = 5 (sqrt(10) - 1) / 9, the log taper's characteristic low mid-point.
  EXPECT_NEAR(c.deflection_to_voltage(0.0), 5.0 * (std::sqrt(10.0) - 1.0) / 9.0, 1e-12);
}

TEST(LogTaper, InverseIsExactOverTheTravel) {
  const LogTaperCalibration c(5.0, 0.010, 10.0);
  for (double x = -0.005; x <= 0.005; x += 0.0001) {
    EXPECT_NEAR(c.voltage_to_deflection(c.deflection_to_voltage(x)), x, 1e-15) << x;
  }
}

TEST(LogTaper, SensitivityIsTheDerivative) {
  const LogTaperCalibration c(5.0, 0.010, 10.0);
  for (double x : {-0.004, 0.0, 0.003}) {
    const double h = 1e-7;
    const double fd = (c.deflection_to_voltage(x + h) - c.deflection_to_voltage(x - h)) / (2 * h);
    EXPECT_NEAR(c.sensitivity(x), fd, 1e-6 * fd);
  }
}

TEST(LogTaper, RejectsANonLogTaper) {
  EXPECT_THROW(LogTaperCalibration(5.0, 0.01, 1.0), std::invalid_argument);
  EXPECT_THROW(LogTaperCalibration(0.0, 0.01, 10.0), std::invalid_argument);
}

}  // namespace
}  // namespace seactl::hal
