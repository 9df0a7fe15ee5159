#include "seactl/control/rrdmjls_force_controller.h"

#include <cmath>
#include <stdexcept>

namespace seactl {

RrDmjlsForceController::RrDmjlsForceController(const RrDmjlsForceControllerParams& p)
    : table_(p.gain_table), ts_(p.sample_time), limit_(p.output_limit) {
  for (const auto& row : table_.gains) {
    if (!(row[4] != 0.0)) throw std::invalid_argument("RR-DMJLS: K_int must be non-zero");
  }
}

void RrDmjlsForceController::reset() {
  x_int_ = 0.0;
  started_ = false;
  limited_ = false;
}

double RrDmjlsForceController::unlimited_output(const std::array<double, 5>& k,
                                                const SrparForceMeasurement& y) const {
  const double x1 = table_.reading == SrparDesignReading::kVelocitySource ? y.load_spring_rate
                                                                          : y.spring_force_rate;
  return k[0] * x1 + k[1] * y.spring_force + k[2] * y.motor_angle + k[3] * y.ankle_angle +
         k[4] * x_int_;
}

double RrDmjlsForceController::step(double r, const SrparForceMeasurement& y, OperationMode mode) {
  if (started_ && mode != mode_) {
    // Bumpless transfer: choose x_int so that the new row gives what the old row gives now.
    const double u_old = unlimited_output(table_.row(mode_), y);
    const auto& k = table_.row(mode);
    x_int_ = 0.0;
    const double rest = unlimited_output(k, y);
    x_int_ = (u_old - rest) / k[4];
  }
  mode_ = mode;
  started_ = true;
  const auto& k = table_.row(mode);
  const double u = unlimited_output(k, y);
  limited_ = std::abs(u) > limit_;
  const double out = limited_ ? std::copysign(limit_, u) : u;
  // Eq. 24: x_int(k+1) = x_int(k) + T_s (r - F_s), held while it would deepen the limit.
  const double dx = ts_ * (r - y.spring_force);
  if (!(limited_ && k[4] * dx * u > 0.0)) x_int_ += dx;
  return out;
}

}  // namespace seactl
