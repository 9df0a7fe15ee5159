#include "seactl/estimation/rotary_joint_estimator.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace seactl {

RotaryJointEstimator::RotaryJointEstimator(const RotaryJoint& j, double velocity_cutoff)
    : k_(j.spring_stiffness),
      ts_(j.sample_time),
      alpha_(1.0 - std::exp(-2.0 * std::numbers::pi * velocity_cutoff * j.sample_time)) {
  if (!(velocity_cutoff > 0.0)) throw std::invalid_argument("RotaryJointEstimator: cut-off > 0");
}

void RotaryJointEstimator::reset() {
  e_ = RotaryJointEstimate{};
  started_ = false;
}

const RotaryJointEstimate& RotaryJointEstimator::update(double theta, double q) {
  if (started_) {
    e_.motor_velocity += alpha_ * ((theta - e_.motor_angle) / ts_ - e_.motor_velocity);
    e_.link_velocity += alpha_ * ((q - e_.link_angle) / ts_ - e_.link_velocity);
  }
  started_ = true;
  e_.motor_angle = theta;
  e_.link_angle = q;
  e_.spring_torque = k_ * (theta - q);
  return e_;
}

}  // namespace seactl
