#include "seactl/control/velocity_loop_inverse.h"

#include <stdexcept>

namespace seactl {

VelocityLoopInverse::VelocityLoopInverse(const VelocityLoopInverseParams& p)
    : ts_(p.sample_time),
      inertia_(p.inertia),
      damping_(p.damping),
      gain_(1.0 / (p.torque_constant * p.velocity_kp)),
      alpha_(1.0 / (1.0 + p.velocity_ki / p.velocity_kp * p.sample_time)) {
  if (!(p.sample_time > 0.0) || !(p.inertia > 0.0) || !(p.torque_constant > 0.0) ||
      !(p.velocity_kp > 0.0) || !(p.velocity_ki >= 0.0) || !(p.damping >= 0.0)) {
    throw std::invalid_argument(
        "VelocityLoopInverse: needs T_s, J, K_t, K_p > 0 and C, K_i >= 0 (the platform's "
        "rig_loops)");
  }
}

void VelocityLoopInverse::reset() {
  previous_velocity_ = previous_torque_ = high_passed_ = 0.0;
  started_ = false;
}

double VelocityLoopInverse::step(double w, double load_torque) {
  const double acceleration = started_ ? (w - previous_velocity_) / ts_ : 0.0;
  const double torque = inertia_ * acceleration + damping_ * w + load_torque;
  // From the first sample's torque on: the loop's integral already supplies what the load
  // needed when the reference started (the drive held it).
  high_passed_ = started_ ? alpha_ * (high_passed_ + torque - previous_torque_) : 0.0;
  previous_velocity_ = w;
  previous_torque_ = torque;
  started_ = true;
  return gain_ * high_passed_;
}

}  // namespace seactl
