#include "seactl/estimation/rotary_joint_estimator.h"

#include <stdexcept>

namespace seactl {

RotaryJointEstimator::RotaryJointEstimator(const RotaryJoint& j, double velocity_cutoff)
    : k_(j.spring_stiffness),
      motor_rate_(j.sample_time, velocity_cutoff > 0.0 ? velocity_cutoff : 1.0),
      link_rate_(j.sample_time, velocity_cutoff > 0.0 ? velocity_cutoff : 1.0) {
  if (!(velocity_cutoff > 0.0)) throw std::invalid_argument("RotaryJointEstimator: cut-off > 0");
}

void RotaryJointEstimator::reset() {
  e_ = RotaryJointEstimate{};
  motor_rate_.reset();
  link_rate_.reset();
}

const RotaryJointEstimate& RotaryJointEstimator::update(double theta, double q, bool motor_new,
                                                        bool link_new) {
  e_.motor_velocity = motor_rate_.update(theta, motor_new);
  e_.link_velocity = link_rate_.update(q, link_new);
  e_.motor_angle = theta;
  e_.link_angle = q;
  e_.spring_torque = k_ * (theta - q);
  return e_;
}

}  // namespace seactl
