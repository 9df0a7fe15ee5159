#include "seactl/control/rotary_joint_controller.h"

namespace seactl {

RotaryJointController::RotaryJointController(const RotaryJoint& joint,
                                             const RotaryJointControllerParams& params)
    : params_(params), estimator_(joint, params.velocity_cutoff) {}

void RotaryJointController::reset() {
  estimator_.reset();
  out_ = RigControlOutput{};
}

const RigControlOutput& RotaryJointController::step(const RigReadings& in) {
  const RotaryJointEstimate& e = estimator_.update(in.motor_angle, in.link_angle);
  out_.spring_force = e.spring_torque;
  out_.angle = e.link_angle;
  out_.velocity = e.link_velocity;
  out_.command = params_.open_loop_command.value_at(in.time);
  return out_;
}

}  // namespace seactl
