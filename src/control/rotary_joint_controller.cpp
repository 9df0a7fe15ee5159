#include "seactl/control/rotary_joint_controller.h"

#include <stdexcept>
#include <string>

namespace seactl {

RotaryJointController::RotaryJointController(const RotaryJoint& joint,
                                             const RotaryJointControllerParams& params)
    : joint_(joint), params_(params), estimator_(joint, params.velocity_cutoff) {
  if (params_.type != ControllerType::kCascade) return;
  const RotaryCascadeParams& c = params_.cascade;
  const TuningStatus s =
      tune_cascade(model(c.gain_link_inertia), c.velocity_crossover, initial_gains_);
  if (s != TuningStatus::kOk) {
    throw std::invalid_argument(
        "RotaryJointController: tuning rules refused J_l = " + std::to_string(c.gain_link_inertia) +
        " kg m^2: " + std::string(to_string(s)));
  }
  if (c.num_payload_changes > RotaryCascadeParams::kMaxPayloadChanges) {
    throw std::invalid_argument("RotaryJointController: at most 8 payload changes");
  }
  law_.emplace(c.law, initial_gains_);
  trajectory_ = TrapezoidTrajectory(c.trajectory);
  jl_ = c.link_inertia;
  gain_jl_ = c.gain_link_inertia;
}

RotaryJointLinearModel RotaryJointController::model(double link_inertia) const {
  return {joint_.motor_inertia, link_inertia, joint_.motor_viscous, joint_.spring_stiffness,
          joint_.spring_damping};
}

void RotaryJointController::reset() {
  estimator_.reset();
  out_ = RigControlOutput{};
  if (law_) {
    // A fresh start: the run's initial payload and gains, nothing wound up.
    law_->set_gains(initial_gains_);
    law_->reset();
    next_change_ = 0;
    jl_ = params_.cascade.link_inertia;
    gain_jl_ = params_.cascade.gain_link_inertia;
  }
}

const RigControlOutput& RotaryJointController::step(const RigReadings& in) {
  const RotaryJointEstimate& e = estimator_.update(in.motor_angle, in.link_angle);
  out_.spring_force = e.spring_torque;
  out_.angle = e.link_angle;
  out_.velocity = e.link_velocity;
  if (!law_) {
    out_.command = params_.open_loop_command.value_at(in.time);
    return out_;
  }
  // Online scheduling: a payload change due now re-evaluates the rules for the new J_l.
  const RotaryCascadeParams& c = params_.cascade;
  while (next_change_ < c.num_payload_changes && in.time >= c.payload_schedule[next_change_].time) {
    jl_ = c.payload_schedule[next_change_].link_inertia;
    ++next_change_;
    if (c.gains == GainSchedule::kFrozen) continue;
    CascadeGains g;
    last_status_ = tune_cascade(model(jl_), c.velocity_crossover, g);
    if (last_status_ == TuningStatus::kOk) {
      law_->set_gains(g);
      gain_jl_ = jl_;
      ++updates_;
    } else {
      ++refused_;  // keep the gains in use: never extrapolate the rules
    }
  }
  const TrajectorySample r = trajectory_.sample(in.time);
  const SeaCascadeOutput& u = law_->step({r.position, r.velocity, e.link_angle, e.motor_velocity});
  out_.command = u.torque;
  out_.command_limited = u.saturated;
  out_.desired_angle = r.position;
  out_.desired_velocity = r.velocity;
  out_.velocity_error = u.velocity_error;
  out_.force_reference = jl_ * r.acceleration;
  return out_;
}

}  // namespace seactl
