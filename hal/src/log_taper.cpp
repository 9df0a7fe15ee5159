#include "seactl/hal/log_taper.h"

#include <cmath>
#include <stdexcept>

namespace seactl::hal {

LogTaperCalibration::LogTaperCalibration(double supply_voltage, double travel, double taper_base)
    : supply_voltage_(supply_voltage), travel_(travel), base_(taper_base) {
  if (!(supply_voltage > 0.0) || !(travel > 0.0) || !(taper_base > 1.0)) {
    throw std::invalid_argument(
        "LogTaperCalibration: need supply_voltage > 0, travel > 0, taper_base > 1");
  }
  log_base_ = std::log(base_);
}

double LogTaperCalibration::deflection_to_voltage(double deflection) const {
  const double u = 0.5 + deflection / travel_;
  return supply_voltage_ * std::expm1(u * log_base_) / (base_ - 1.0);
}

double LogTaperCalibration::voltage_to_deflection(double voltage) const {
  const double u = std::log1p(voltage * (base_ - 1.0) / supply_voltage_) / log_base_;
  return (u - 0.5) * travel_;
}

double LogTaperCalibration::sensitivity(double deflection) const {
  const double u = 0.5 + deflection / travel_;
  return supply_voltage_ * log_base_ * std::exp(u * log_base_) / ((base_ - 1.0) * travel_);
}

}  // namespace seactl::hal
