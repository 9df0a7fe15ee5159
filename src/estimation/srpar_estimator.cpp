#include "seactl/estimation/srpar_estimator.h"

#include <stdexcept>

namespace seactl {

SrparEstimator::SrparEstimator(const SrparPlatform& p, double velocity_cutoff)
    : ks_(p.spring_stiffness),
      inv_a_(1.0 / p.motor_to_nut()),
      inv_jac_(1.0 / p.jacobian),
      jac_(p.jacobian),
      force_rate_(p.sample_time, velocity_cutoff > 0.0 ? velocity_cutoff : 1.0),
      ankle_rate_(p.sample_time, velocity_cutoff > 0.0 ? velocity_cutoff : 1.0) {
  if (!(velocity_cutoff > 0.0)) throw std::invalid_argument("SrparEstimator: cut-off > 0");
}

void SrparEstimator::reset() {
  e_ = SrparEstimate{};
  force_rate_.reset();
  ankle_rate_.reset();
}

SrparEstimate SrparEstimator::estimate(double motor_angle, double spring_deflection) const {
  SrparEstimate e;
  e.motor_angle = motor_angle;
  e.nut_position = motor_angle * inv_a_;
  e.spring_force = ks_ * spring_deflection;
  e.ankle_angle = (e.nut_position - spring_deflection) * inv_jac_;
  return e;
}

const SrparEstimate& SrparEstimator::update(double motor_angle, double spring_deflection,
                                            bool motor_new, bool spring_new) {
  const SrparEstimate now = estimate(motor_angle, spring_deflection);
  e_.spring_force_rate = force_rate_.update(now.spring_force, spring_new);
  e_.ankle_velocity = ankle_rate_.update(now.ankle_angle, motor_new && spring_new);
  e_.spring_force = now.spring_force;
  e_.motor_angle = now.motor_angle;
  e_.nut_position = now.nut_position;
  e_.ankle_angle = now.ankle_angle;
  e_.load_spring_rate = -ks_ * jac_ * e_.ankle_velocity;
  return e_;
}

}  // namespace seactl
