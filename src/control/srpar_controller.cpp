#include "seactl/control/srpar_controller.h"

namespace seactl {

SrparController::SrparController(const SrparPlatform& platform, const SrparControllerParams& p)
    : params_(p), estimator_(platform, p.velocity_cutoff), detector_(p.detector, p.initial_mode) {
  if (p.type != ControllerType::kOpenLoop && p.reference == ReferenceType::kImpedance) {
    impedance_.emplace(p.impedance);
  }
  if (p.type == ControllerType::kRrDmjls) {
    rrdmjls_.emplace(
        RrDmjlsForceControllerParams{p.gain_table, platform.sample_time, p.output_limit});
  }
  if (p.type == ControllerType::kHinf) hinf_.emplace(p.hinf_filter, p.output_limit);
  out_.mode = p.initial_mode;
}

void SrparController::reset() {
  estimator_.reset();
  detector_.reset(params_.initial_mode);
  if (rrdmjls_) rrdmjls_->reset();
  if (hinf_) hinf_->reset();
  out_ = RigControlOutput{};
  out_.mode = params_.initial_mode;
}

const RigControlOutput& SrparController::step(const RigReadings& in) {
  const SrparEstimate& e = estimator_.update(in.motor_angle, in.spring_deflection);
  out_.spring_force = e.spring_force;
  out_.angle = e.ankle_angle;
  out_.velocity = e.ankle_velocity;
  if (params_.type == ControllerType::kOpenLoop) {
    out_.command = params_.open_loop_command.value_at(in.time);
    return out_;
  }
  // Markov mode: the detector's decision, or held.
  const OperationMode previous = out_.mode;
  out_.mode = params_.mode_source == ModeSource::kDetector
                  ? detector_.step(e.ankle_velocity, e.ankle_angle)
                  : params_.initial_mode;
  out_.mode_changed = out_.mode != previous;
  // Outer law.
  if (impedance_) {
    const ImpedanceLaw::Output o = impedance_->step(in.time, e.ankle_angle, e.ankle_velocity);
    out_.force_reference = o.force;
    out_.desired_angle = o.desired_angle;
    out_.desired_velocity = o.desired_velocity;
    out_.reference_limited = o.limited;
  } else {
    out_.force_reference = params_.force_reference.value_at(in.time);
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
