#include "seactl/control/srpar_controller.h"

namespace seactl {

SrparController::SrparController(const SrparPlatform& platform, const SrparControllerParams& p)
    : params_(p),
      estimator_(platform, p.velocity_cutoff),
      detector_(p.detector, p.initial_mode),
      ts_(platform.sample_time) {
  if (p.type != ControllerType::kOpenLoop && p.reference == ReferenceType::kImpedance) {
    impedance_.emplace(p.impedance);
  }
  if (p.type == ControllerType::kRrDmjls) {
    if (p.gain_table.structure == RrDmjlsGainTable::Structure::kRig) {
      // Integrate only below 90 % of the current limit: the drive's current loop overshoots
      // its set-point by a few per cent at the limit, and a held integral loses nothing.
      rrdmjls_rig_.emplace(RrDmjlsRigForceControllerParams{p.gain_table.rig, platform.sample_time,
                                                           p.output_limit, p.current_limit, 0.9});
    } else {
      rrdmjls_.emplace(
          RrDmjlsForceControllerParams{p.gain_table, platform.sample_time, p.output_limit});
    }
  }
  if (p.type == ControllerType::kHinf) hinf_.emplace(p.hinf_filter, p.output_limit);
  out_.mode = p.initial_mode;
}

void SrparController::reset() {
  estimator_.reset();
  detector_.reset(params_.initial_mode);
  if (rrdmjls_) rrdmjls_->reset();
  if (rrdmjls_rig_) rrdmjls_rig_->reset();
  previous_reference_ = 0.0;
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
  if (rrdmjls_rig_) {
    // dF_d/dt for the velocity-source feedforward: the profile's own derivative, or the
    // impedance law's output differenced (its first sample has no past: no feedforward).
    double rate = 0.0;
    if (impedance_) {
      rate = in.time > 0.0 ? (out_.force_reference - previous_reference_) / ts_ : 0.0;
    } else {
      rate = params_.force_reference.derivative_at(in.time);
    }
    previous_reference_ = out_.force_reference;
    const SrparRigMeasurement y{e.spring_force, e.motor_angle, in.motor_current};
    out_.command = rrdmjls_rig_->step(out_.force_reference, rate, y, out_.mode);
    out_.command_limited = rrdmjls_rig_->output_limited();
  } else if (rrdmjls_) {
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
