#include "seactl/estimation/srpar_estimator.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace seactl {

SrparEstimator::SrparEstimator(const SrparPlatform& p, double velocity_cutoff)
    : ks_(p.spring_stiffness),
      inv_a_(1.0 / p.motor_to_nut()),
      inv_jac_(1.0 / p.jacobian),
      jac_(p.jacobian),
      ts_(p.sample_time),
      alpha_(1.0 - std::exp(-2.0 * std::numbers::pi * velocity_cutoff * p.sample_time)) {
  if (!(velocity_cutoff > 0.0)) throw std::invalid_argument("SrparEstimator: cut-off > 0");
}

void SrparEstimator::reset() {
  e_ = SrparEstimate{};
  started_ = false;
}

SrparEstimate SrparEstimator::estimate(double motor_angle, double spring_deflection) const {
  SrparEstimate e;
  e.motor_angle = motor_angle;
  e.nut_position = motor_angle * inv_a_;
  e.spring_force = ks_ * spring_deflection;
  e.ankle_angle = (e.nut_position - spring_deflection) * inv_jac_;
  return e;
}

const SrparEstimate& SrparEstimator::update(double motor_angle, double spring_deflection) {
  const SrparEstimate now = estimate(motor_angle, spring_deflection);
  if (started_) {
    const double df = (now.spring_force - e_.spring_force) / ts_;
    const double dw = (now.ankle_angle - e_.ankle_angle) / ts_;
    e_.spring_force_rate += alpha_ * (df - e_.spring_force_rate);
    e_.ankle_velocity += alpha_ * (dw - e_.ankle_velocity);
  }
  e_.spring_force = now.spring_force;
  e_.motor_angle = now.motor_angle;
  e_.nut_position = now.nut_position;
  e_.ankle_angle = now.ankle_angle;
  e_.load_spring_rate = -ks_ * jac_ * e_.ankle_velocity;
  started_ = true;
  return e_;
}

}  // namespace seactl
