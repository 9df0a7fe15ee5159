#include "seactl/hal/sim/rotary_sim_backend.h"

#include <algorithm>

namespace seactl::hal::sim {

RotarySimBackend::RotarySimBackend(const config::RotaryRig& rig, const config::SimOptions& options)
    : options_(options),
      plant_(rig.joint, options.link_inertia.value_or(rig.link_inertia), options.substeps,
             options.coulomb_friction, options.backlash),
      drive_("joint_torque_drive", DriveMode::kTorque, rig.joint.max_torque),
      motor_encoder_("motor_encoder", rig.joint.motor_encoder.counts_per_rev),
      link_encoder_("link_encoder", rig.joint.link_encoder.counts_per_rev),
      components_{&drive_, &motor_encoder_, &link_encoder_, nullptr},
      payload_changes_(rig.payload_changes),
      amperes_per_torque_(1.0 / (rig.joint.gear_ratio * rig.joint.motor_torque_constant)) {
  if (options.emergency_stop.wired) {
    estop_.emplace("emergency_stop", options.emergency_stop);
    components_[3] = &*estop_;
  }
  // A torque on the link from the start (a weight hung on it: a preload) finds the joint at
  // rest with the spring carrying it, as a rig is whose link was held while the weight was hung;
  // from a spring at rest the link would fall through the gap and strike the spring.
  tau_ext_ = options_.disturbance_torque.value_at(0.0);
  if (tau_ext_ != 0.0) plant_.rest_under(tau_ext_);
  measure();
}

void RotarySimBackend::measure() {
  const Measured now{plant_.motor_angle(), plant_.link_angle(), plant_.motor_velocity(), torque_};
  const bool delayed = options_.measurement_delay == 1 && have_previous_;
  const Measured& m = delayed ? previous_ : now;
  const std::uint64_t stamp = delayed ? sample_ - 1 : sample_;
  motor_encoder_.measure(m.theta, options_.quantize, stamp);
  link_encoder_.measure(m.q, options_.quantize, stamp);
  // The motor's current behind the joint torque: tau / (N K_t), what the watchdogs' RMS and I2t
  // are measured in (the drive's own current, as the EPOS in CST reports it).
  drive_.set_measurements(m.velocity, m.torque, m.torque * amperes_per_torque_, stamp);
  previous_ = now;
  have_previous_ = true;
  if (estop_) estop_->measure(time(), sample_);
  truth_.sample = sample_;
  truth_.spring_force = plant_.spring_torque();
  truth_.angle = plant_.link_angle();
  truth_.velocity = plant_.link_velocity();
  truth_.motor_velocity = plant_.motor_velocity();
  truth_.disturbance_torque = tau_ext_;
}

HalStatus RotarySimBackend::sync() {
  if (drive_.power_state() == DriveState::kEnabled) {
    // The command written `command_delay` samples ago (CANopen: applied at the next SYNC).
    std::copy_backward(commands_.begin(), commands_.end() - 1, commands_.end());
    commands_[0] = drive_.applied_command();
    torque_ = commands_[static_cast<std::size_t>(options_.command_delay)];
  } else {
    commands_.fill(0.0);
    torque_ = 0.0;
  }
  tau_ext_ = options_.disturbance_torque.value_at(time());
  // A payload change the run announced is mounted at its time (the controller reschedules in
  // the same cycle, on the same time: the sample index times T_s).
  while (next_change_ < payload_changes_.size() && time() >= payload_changes_[next_change_].time) {
    plant_.set_link_inertia(payload_changes_[next_change_].link_inertia);
    ++next_change_;
  }
  plant_.step(torque_, tau_ext_);
  ++sample_;
  measure();
  return HalStatus::kOk;
}

}  // namespace seactl::hal::sim
