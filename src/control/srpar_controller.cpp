#include "seactl/control/srpar_controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace seactl {

SrparController::SrparController(const SrparPlatform& platform, const SrparControllerParams& p)
    : params_(p),
      estimator_(platform, p.velocity_cutoff),
      detector_(p.detector, p.initial_mode),
      ts_(platform.sample_time),
      wall_(p.wall),
      inv_jacobian_(1.0 / platform.jacobian) {
  if (p.type != ControllerType::kOpenLoop && p.reference == ReferenceType::kImpedance) {
    impedance_.emplace(p.impedance);
  }
  if (p.type == ControllerType::kRrDmjls) {
    if (p.gain_table.structure == RrDmjlsGainTable::Structure::kRig) {
      // Integrate only below 90 % of the current limit: the drive's current loop overshoots
      // its set-point by a few per cent at the limit, and a held integral loses nothing.
      rrdmjls_rig_.emplace(RrDmjlsRigForceControllerParams{p.gain_table.rig, platform.sample_time,
                                                           p.output_limit, p.current_limit, 0.9});
      // A profile known ahead is fed forward as far ahead as the drive is late: the D samples
      // of its delay and, for a design on the drive's lag, the lag's own delay (2 zeta / w_n,
      // rounded to a sample). The regulator's tracking coordinates take the feedforward to
      // reach the spring on time (SrparRigRegulatorModel's lag is driven by z_D, the command
      // less its feedforward); fed only D samples ahead, a step's rate came the lag's 1.9 ms
      // late on the shipped drive and the PI row made it up: 4.6-5.3 % overshoot in the fixed
      // mode against 0.5-0.7 % for the shipped (pure-delay, D = 3) design (issue 21).
      if (p.reference == ReferenceType::kForce && !p.force_reference_online) {
        const RrDmjlsRigRows& rows = p.gain_table.rig;
        const int preview = rows.delay + static_cast<int>(std::lround(rows.lag_delay_samples()));
        if (preview > LoadReferenceModel::kMaxPreview) {
          throw std::invalid_argument(
              "SrparController: the gain table's delay (" + std::to_string(rows.delay) +
              " samples) and its drive lag's (" + std::to_string(rows.lag_delay_samples()) +
              ") exceed the " + std::to_string(LoadReferenceModel::kMaxPreview) +
              " samples a force profile can be fed forward");
        }
        feedforward_preview_ = preview * platform.sample_time;
        LoadReferenceModelParams lp;
        lp.sample_time = platform.sample_time;
        lp.jacobian = platform.jacobian;
        lp.spring_stiffness = platform.spring_stiffness;
        lp.platform_inertia = platform.platform_inertia;
        lp.platform_damping = platform.platform_damping;
        for (OperationMode m : kAllOperationModes) {
          const std::size_t i = mode_index(m);
          lp.ankle[i] = {p.patient_inertia[i], p.patient_damping[i], p.patient_stiffness[i]};
        }
        static_assert(LoadReferenceModel::kMaxPreview >= 2 * RrDmjlsRigRows::kMaxDelay,
                      "the load model runs ahead by any delay a rig gain table may have, and "
                      "as many samples more of its drive lag's");
        lp.preview = preview;
        load_reference_.emplace(lp);
        // The motor's side as the drive's velocity loop sees it (Eq. 2: M_meq and B_meq at the
        // nut, over (rho N_p)^2 at the motor); the spring's force reaches it through the screw.
        motor_to_nut_ = platform.motor_to_nut();
        const double a2 = motor_to_nut_ * motor_to_nut_;
        velocity_loop_inverse_.emplace(VelocityLoopInverseParams{
            platform.sample_time, platform.m_meq() / a2, platform.b_meq() / a2,
            platform.torque_constant, platform.rig_drive.velocity_kp,
            platform.rig_drive.velocity_ki});
      }
    } else {
      rrdmjls_.emplace(
          RrDmjlsForceControllerParams{p.gain_table, platform.sample_time, p.output_limit});
    }
  }
  if (p.type == ControllerType::kHinf) hinf_.emplace(p.hinf_filter, p.output_limit);
  out_.mode = p.initial_mode;
  if (p.estimate_patient || p.detector_kind == ModeDetectorKind::kImpedance) {
    impedance_estimator_.emplace(p.impedance_estimator);
    torque_observer_.emplace(p.torque_observer);
  }
  if (p.detector_kind == ModeDetectorKind::kImpedance) {
    impedance_detector_.emplace(p.impedance_detector, p.initial_mode);
  }
}

void SrparController::reset() {
  estimator_.reset();
  detector_.reset(params_.initial_mode);
  if (impedance_estimator_) impedance_estimator_->reset();
  if (torque_observer_) torque_observer_->reset();
  if (impedance_detector_) impedance_detector_->reset(params_.initial_mode);
  if (rrdmjls_) rrdmjls_->reset();
  if (rrdmjls_rig_) rrdmjls_rig_->reset();
  if (load_reference_) load_reference_->reset();
  if (velocity_loop_inverse_) velocity_loop_inverse_->reset();
  previous_reference_ = 0.0;
  damping_force_ = previous_damping_force_ = 0.0;
  release_scale_ = 1.0;
  release_rate_ = 0.0;
  first_step_ = true;
  blending_ = have_pose_ = false;
  if (hinf_) hinf_->reset();
  out_ = RigControlOutput{};
  out_.mode = params_.initial_mode;
}

void SrparController::resume(double time, double ramp) {
  reset();
  blending_ = ramp > 0.0;
  blend_start_ = time;
  blend_ramp_ = ramp;
}

const RigControlOutput& SrparController::step(const RigReadings& in) {
  const SrparEstimate& e = estimator_.update(in.motor_angle, in.spring_deflection,
                                             in.motor_angle_new, in.spring_deflection_new);
  out_.spring_force = e.spring_force;
  out_.angle = e.ankle_angle;
  out_.velocity = e.ankle_velocity;
  if (params_.type == ControllerType::kOpenLoop) {
    // All of an open-loop command is known in advance: commanded motion, never a limit cycle
    // (an identification multisine to 100 Hz is not a buzz).
    out_.command = params_.open_loop_command.value_at(in.time);
    out_.command_feedforward = out_.command;
    return out_;
  }
  // Markov mode: the detector's decision, or held.
  const OperationMode previous = out_.mode;
  out_.mode = select_mode(e, in.time);
  out_.mode_changed = out_.mode != previous;
  // Outer law.
  double b = 1.0, b_rate = 0.0;  // resume(): the blend from the measured pose
  if (blending_) {
    if (!have_pose_) {
      pose_angle_ = e.ankle_angle;
      pose_force_ = e.spring_force;
      have_pose_ = true;
    }
    const double s = (in.time - blend_start_) / blend_ramp_;
    if (s >= 1.0) {
      blending_ = false;
    } else {
      const double c = std::max(0.0, s);
      b = 0.5 * (1.0 - std::cos(std::numbers::pi * c));
      b_rate =
          s > 0.0 ? 0.5 * std::numbers::pi / blend_ramp_ * std::sin(std::numbers::pi * c) : 0.0;
    }
  }
  if (impedance_) {
    const ImpedanceLaw::Output o =
        b < 1.0 ? impedance_->step_from(in.time, e.ankle_angle, e.ankle_velocity, pose_angle_, b,
                                        b_rate)
                : impedance_->step(in.time, e.ankle_angle, e.ankle_velocity);
    out_.force_reference = o.force;
    damping_force_ = o.damping_force;
    out_.desired_angle = o.desired_angle;
    out_.desired_velocity = o.desired_velocity;
    out_.reference_limited = o.limited;
  } else {
    out_.force_reference = params_.force_reference.value_at(in.time);
    if (b < 1.0) out_.force_reference = (1.0 - b) * pose_force_ + b * out_.force_reference;
  }
  // The compliant stop: the outer law's F_d (and its damping term) scaled by s, 1 -> 0. The
  // wall is not: it is added after, so a release near an edge of the range of motion (its own
  // fault's stop) still pushes the ankle back inside instead of letting a patient who keeps
  // pushing carry it on to the device's limit; the release is at rest only once the ankle is out
  // of the wall's margin (the supervisor waits for |F_s| below its rest force), or its timeout
  // brings the quick stop, with the ankle held where the wall has it.
  const bool releasing = release_scale_ < 1.0 || release_rate_ != 0.0;
  const double unscaled_reference = out_.force_reference;
  if (releasing) {
    out_.force_reference *= release_scale_;
    damping_force_ *= release_scale_;
  }
  // The prescription's virtual wall (virtual_wall.h): tau_w / J joins F_d, within the outer law's
  // effort limit (the prescribed interaction torque). For a force profile its rate,
  // -k_w(phi_l) w_l / J, joins the profile's (the impedance path differences F_d itself).
  out_.wall_torque = wall_.torque(e.ankle_angle);
  double wall_rate = 0.0;
  if (out_.wall_torque != 0.0) {
    double f = out_.force_reference + out_.wall_torque * inv_jacobian_;
    const double limit = params_.impedance.effort_limit * inv_jacobian_;
    if (limit > 0.0 && std::abs(f) > limit) {
      f = std::copysign(limit, f);
      out_.reference_limited = true;
    }
    out_.force_reference = f;
    wall_rate = -wall_.stiffness_at(e.ankle_angle) * e.ankle_velocity * inv_jacobian_;
  }
  // Force law.
  if (rrdmjls_rig_) {
    // dF_d/dt for the velocity-source feedforward: the profile's own derivative, or the
    // impedance law's output differenced (its first sample has no past: no feedforward) less
    // its damping term's difference. That term, B_v (w_l^d - w_l) / J (Eq. 22), differenced is
    // B_v / J times the measured ankle acceleration: the velocity estimate's noise differenced
    // at 1 kHz. Fed forward through 1 / a it made the command swing +-115 rad/s sample to
    // sample at B_v = 5 (experiment impedance on the rig design, 14 A current spikes); without
    // it the damping part of F_d is tracked by the regulator's feedback alone, as a step is.
    // B_v = 0 (the default runs): the same rate as before, bit for bit.
    double rate = 0.0, load_rate_now = 0.0, load_rate_ahead = 0.0, drive_correction = 0.0;
    out_.command_feedforward = 0.0;
    if (impedance_) {
      rate = !first_step_ ? (out_.force_reference - previous_reference_ -
                             (damping_force_ - previous_damping_force_)) /
                                ts_
                          : 0.0;
      previous_damping_force_ = damping_force_;
    } else if (params_.force_reference_online) {
      // As the impedance path: F_d as composed this step (blend, release, wall), differenced.
      rate = !first_step_ ? (out_.force_reference - previous_reference_) / ts_ : 0.0;
    } else {
      // The regulator's tracking coordinates (SrparRigRegulatorModel: z_j = u_{k-j} - u_r,{k-j},
      // the plant sees u_{k-D}) cancel dF_d/dt at k only if u_r,{k-D} is its feedforward: the
      // profile, known ahead, is fed forward D samples early, dF_d/dt(t + D T_s) / a. Fed at t,
      // the step's rate reached the spring D samples late and the PI row made it up, overshooting.
      const double profile_rate =
          params_.force_reference.derivative_at(in.time + feedforward_preview_);
      rate = profile_rate;
      if (b < 1.0) {
        rate = b_rate * (params_.force_reference.value_at(in.time) - pose_force_) + b * rate;
      }
      // d(s F_d)/dt = s dF_d/dt + F_d ds/dt (the impedance path differences s F_d itself); the
      // wall's rate is not scaled (nor is the wall).
      if (releasing) rate = release_scale_ * rate + release_rate_ * unscaled_reference;
      rate += wall_rate;
      // F_d as this step composes it (blend, release), one sample before the command lands.
      double f_ahead = params_.force_reference.value_at(in.time + feedforward_preview_ - ts_);
      if (b < 1.0) f_ahead = (1.0 - b) * pose_force_ + b * f_ahead;
      if (releasing) f_ahead *= release_scale_;
      // The load's force is the one the platform applies: the wall's share with it, held at its
      // value now over the preview (the wall follows the measured angle, not the profile).
      // Without it the model's ankle stayed in the wall while the real one was pushed out of it,
      // and the regulator held the measured load motion to the model's: 100 N steps on a soft
      // passive ankle (10 N m/rad) that swings past the wall overshot 1.1 / 1.9 / 1.3 %, where
      // the force law then follows the wall; with it, 0.5 / 0.7 / 0.6 % (issue 21). The load
      // torque the drive's velocity loop meets (velocity_loop_inverse.h) is the same force.
      f_ahead += out_.wall_torque * inv_jacobian_;
      if (load_reference_) {
        // The load's share of the rate where the command lands (LoadReferenceModel), counted
        // from the force measured at the start.
        if (first_step_) load_reference_origin_ = e.spring_force;
        load_reference_->step(f_ahead - load_reference_origin_, out_.mode);
        load_rate_now = load_reference_->load_rate_now();
        load_rate_ahead = load_reference_->load_rate_ahead();
        rate -= load_rate_ahead;
      }
      // The part known in advance: the profile's rate (scaled by the blend and the release) less
      // the load's. The wall's rate follows the measured velocity and the blend's own rate is
      // slow: neither is differenced below, nor left out of the limit-cycle watchdog.
      const double a = params_.gain_table.rig.velocity_source_gain;
      const double known =
          (b < 1.0 ? b : 1.0) * (releasing ? release_scale_ : 1.0) * profile_rate - load_rate_ahead;
      if (velocity_loop_inverse_) {
        // Through the drive's velocity loop without its ramp overshoot (velocity_loop_inverse.h).
        drive_correction = a * velocity_loop_inverse_->step(known / a, f_ahead / motor_to_nut_);
        rate += drive_correction;
      }
      out_.command_feedforward = (known + drive_correction) / a;
    }
    previous_reference_ = out_.force_reference;
    first_step_ = false;
    const SrparRigMeasurement y{e.spring_force, e.motor_angle, in.motor_current};
    out_.command = rrdmjls_rig_->step(out_.force_reference, rate, y, out_.mode, load_rate_now);
    out_.command_limited = rrdmjls_rig_->output_limited();
    // A compensated drive moves as the design's drive under the command before the compensator:
    // a limit cycle of the loop is in that command; the compensator's share (up to 4.7 times
    // the command at 130 Hz for the velocity loop x 0.3) is the drive's own, not a buzz.
    out_.command_feedforward += rrdmjls_rig_->compensation();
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

double SrparController::stiffness_uncertainty(const AnkleImpedanceEstimate& a,
                                              OperationMode mode) const noexcept {
  // The drift's share of K_h-hat (see AnkleImpedanceEstimator's note on the drift). The bound on
  // the push's rate is the larger of the detected mode's and that of the mode whose stiffness is
  // nearest K_h-hat in ratio (above or below the two stiffnesses' geometric mean): a detector
  // that still says passive must not vouch for a resistive-looking estimate with the limp
  // ankle's zero push.
  const std::size_t r = mode_index(OperationMode::kResistive);
  const std::size_t p = mode_index(OperationMode::kPassive);
  const double kr = params_.impedance_detector.stiffness[r];
  const double kp = params_.impedance_detector.stiffness[p];
  const bool above = a.stiffness > 0.0 && a.stiffness * a.stiffness >= kr * kp;
  const bool nearer_resistive = above == (kr >= kp);
  const double rate = std::max(params_.patient_torque_rate[mode_index(mode)],
                               params_.patient_torque_rate[nearer_resistive ? r : p]);
  // Plus one standard error (the sensor's share, large at a slow turning point).
  return std::abs(a.drift_sensitivity) * rate + a.stiffness_standard_error;
}

OperationMode SrparController::select_mode(const SrparEstimate& e, double time) {
  if (impedance_estimator_) {
    const AnkleImpedanceEstimate& a = impedance_estimator_->update(e.spring_force, e.ankle_angle);
    out_.ankle_stiffness = a.stiffness;
    out_.ankle_damping = a.damping;
    out_.ankle_stiffness_bound = a.stiffness_bound;
    out_.impedance_fit = a.fit;
    out_.ankle_excitation = static_cast<std::uint8_t>(a.excitation);
    out_.impedance_confident = a.confident;
  }
  OperationMode mode = params_.initial_mode;
  if (params_.mode_source == ModeSource::kDetector) {
    mode = impedance_detector_ ? impedance_detector_->step(*impedance_estimator_)
                               : detector_.step(e.ankle_velocity, e.ankle_angle);
  } else if (params_.mode_source == ModeSource::kSchedule) {
    const long m = std::lround(params_.mode_schedule.value_at(time));
    if (m >= 1 && m <= static_cast<long>(kNumOperationModes)) {
      mode = mode_from_index(static_cast<std::size_t>(m - 1));
    }
  }
  if (impedance_estimator_) {
    // The estimate is confident only while the mode's fastest push could not have moved it,
    // nor the sensor's noise, by more than the tolerance.
    const AnkleImpedanceEstimate& a = impedance_estimator_->estimate();
    out_.ankle_stiffness_uncertainty = stiffness_uncertainty(a, mode);
    if (a.excitation == AnkleExcitation::kMoving &&
        !(out_.ankle_stiffness_uncertainty <= params_.stiffness_tolerance * a.stiffness)) {
      out_.impedance_confident = false;
    }
  }
  if (torque_observer_) {
    // A locked ankle's stiffness torque cannot be told from the patient's own: the observer
    // then reports the whole load on the plate (zero ankle model).
    const AnkleImpedanceEstimate& a = impedance_estimator_->estimate();
    const bool locked = mode == OperationMode::kFixed || a.excitation == AnkleExcitation::kLocked;
    // Otherwise the detected mode's ankle from the patient file: the observer's nominal model.
    // The fitted K_h-hat was tried: it moves 5-10 % with the phase of the patient's push (a
    // changing offset reads partly as stiffness), which leaks into tau_h-hat (default run: RMS
    // error 0.25 N m with it, 0.11 N m with the mode's model).
    const std::size_t i = mode_index(mode);
    const ObserverAnkleModel m =
        locked ? ObserverAnkleModel{}
               : ObserverAnkleModel{params_.patient_inertia[i], params_.patient_damping[i],
                                    params_.impedance_detector.stiffness[i]};
    out_.patient_torque = torque_observer_->update(e.spring_force, e.ankle_angle, m);
  }
  return mode;
}

}  // namespace seactl
