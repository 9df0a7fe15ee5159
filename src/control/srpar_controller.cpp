#include "seactl/control/srpar_controller.h"

namespace seactl {

SrparController::SrparController(const config::SrparRig& rig, const config::ControllerSpec& spec)
    : spec_(spec),
      open_loop_(spec.type == "open_loop"),
      use_detector_(spec.mode_source == "detector"),
      ts_(rig.platform.sample_time),
      estimator_(rig.platform, spec.velocity_cutoff),
      detector_(rig.patient.mode_detector, rig.patient.transition_matrix, rig.platform.sample_time,
                spec.initial_mode) {
  if (spec.type != "open_loop" && spec.reference == "impedance") {
    impedance_.emplace(rig.patient.impedance, spec.trajectory, rig.platform.jacobian,
                       rig.ankle.effort);
  }
  if (spec.type == "rrdmjls") rrdmjls_.emplace(spec.gain_table, ts_, spec.output_limit);
  if (spec.type == "hinf") hinf_.emplace(spec.filter.model, spec.output_limit);
  out_.mode = spec.initial_mode;
}

void SrparController::reset() {
  estimator_.reset();
  detector_.reset(spec_.initial_mode);
  if (rrdmjls_) rrdmjls_->reset();
  if (hinf_) hinf_->reset();
  out_ = SrparControlOutput{};
  out_.mode = spec_.initial_mode;
}

const SrparControlOutput& SrparController::step(const SrparSensorReadings& in) {
  const SrparEstimate& e = estimator_.update(in.motor_angle, in.spring_deflection);
  out_.estimate = e;
  if (open_loop_) {
    out_.command = spec_.command.value_at(in.time);
    return out_;
  }
  // Markov mode: the detector's decision, or held.
  const OperationMode previous = out_.mode;
  out_.mode = use_detector_ ? detector_.step(e.ankle_velocity, e.ankle_angle) : spec_.initial_mode;
  out_.mode_changed = out_.mode != previous;
  // Outer law.
  if (impedance_) {
    const ImpedanceLaw::Output o = impedance_->step(in.time, e.ankle_angle, e.ankle_velocity);
    out_.force_reference = o.force;
    out_.desired_angle = o.desired_angle;
    out_.desired_velocity = o.desired_velocity;
    out_.reference_limited = o.limited;
  } else {
    out_.force_reference = spec_.force_reference.value_at(in.time);
  }
  // Force law.
  if (rrdmjls_) {
    const SrparForceMeasurement y{e.spring_force, e.spring_force_rate, e.load_spring_rate,
                                  e.motor_angle, e.ankle_angle};
    out_.command = rrdmjls_->step(out_.force_reference, y, out_.mode);
    out_.command_limited = rrdmjls_->output_limited();
  } else {
    out_.command = hinf_->step(out_.force_reference - e.spring_force);
    out_.command_limited = hinf_->output_limited();
  }
  return out_;
}

}  // namespace seactl
