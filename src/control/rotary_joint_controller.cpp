#include "seactl/control/rotary_joint_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace seactl {
namespace {

/// Below this distance [rad] from the trajectory's start the link is taken to be there: the
/// link encoder's counts (4.8e-5 rad) and the backlash's half-width (7.5e-3 rad) are below it
/// or of its order; the spring's deflection at rest is not in the link angle.
constexpr double kApproachTolerance = 1e-3;

/// The estimator's settings, completed from the joint (it runs, unused, when not enabled).
LinkInertiaEstimatorParams estimator_params(const RotaryJoint& j,
                                            const RotaryJointControllerParams& p) {
  LinkInertiaEstimatorParams e = p.cascade.inertia_estimate.estimator;
  e.sample_time = j.sample_time;
  e.spring_stiffness = j.spring_stiffness;
  e.spring_damping = j.spring_damping;
  e.backlash = j.backlash;
  if (!(e.initial_inertia > 0.0)) {
    e.initial_inertia = p.cascade.link_inertia > 0.0 ? p.cascade.link_inertia : 1.0;
  }
  return e;
}

/// A position profile as a trajectory sample: its value, its rate, and its acceleration by the
/// central difference of the rate over +-0.1 ms (the profile's rate is analytic; what the
/// acceleration feeds is the reported spring-torque reference J_l q_d'', not the command).
TrajectorySample profile_sample(const SignalProfile& p, double t) {
  constexpr double kH = 1e-4;
  return {p.value_at(t), p.derivative_at(t),
          (p.derivative_at(t + kH) - p.derivative_at(t - kH)) / (2.0 * kH)};
}

}  // namespace

RotaryJointController::RotaryJointController(const RotaryJoint& joint,
                                             const RotaryJointControllerParams& params)
    : joint_(joint),
      params_(params),
      estimator_(joint, params.velocity_cutoff),
      inertia_(estimator_params(joint, params)) {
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
  return linear_model(joint_, link_inertia);
}

void RotaryJointController::reset() {
  estimator_.reset();
  out_ = RigControlOutput{};
  if (law_) {
    // A fresh start: the run's initial payload and gains, nothing wound up.
    law_->set_gains(initial_gains_);
    law_->reset();
    next_change_ = 0;
    inertia_.reset();
    following_ = false;
    jl_ = params_.cascade.link_inertia;
    gain_jl_ = params_.cascade.gain_link_inertia;
  }
  braking_ = brake_started_ = false;
  started_ = false;
  approach_ = MinimumJerkMove{};
  last_reference_ = TrajectorySample{};
}

const RigControlOutput& RotaryJointController::step(const RigReadings& in) {
  const RotaryJointEstimate& e =
      estimator_.update(in.motor_angle, in.link_angle, in.motor_angle_new, in.link_angle_new);
  out_.spring_force = e.spring_torque;
  out_.angle = e.link_angle;
  out_.velocity = e.link_velocity;
  if (!law_) {
    out_.command = params_.open_loop_command.value_at(in.time);
    out_.command_feedforward = out_.command;  // known in advance (SrparController's note)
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
  const LinkInertiaEstimate& est =
      inertia_.update(in.motor_angle, in.link_angle, in.motor_angle_new && in.link_angle_new);
  if (c.inertia_estimate.enabled && c.gains == GainSchedule::kScheduled) follow_estimate(est);
  // The braking stop starts from the reference where it was (the cascade's errors carry on
  // unchanged: no bump) and stops it on the braking deceleration (at most the drive's torque
  // over the bare link's inertia, checked at load; by default the planner's own bound).
  if (braking_ && !brake_started_) {
    brake_ = BrakingProfile(
        in.time, last_reference_.position, last_reference_.velocity,
        c.braking_deceleration > 0.0 ? c.braking_deceleration : c.trajectory.max_acceleration);
    brake_started_ = true;
  }
  // The first step: the link may not be where the trajectory starts (a run after a stop that
  // left it elsewhere: measured, a run started 0.83 rad away pulled it back at the 40 N m torque
  // limit). The reference approaches the trajectory's pose at this time from the measured one,
  // at rest to rest within the trajectory's speed and acceleration, and the trajectory follows
  // from there that much later. (If the trajectory is moving at this time, the approach ends in
  // its velocity: a run starts its trajectory at rest.) Within a millimetre-radian of it
  // there is no approach and the trajectory runs on its own time.
  const bool profile = c.position_reference.type != SignalProfile::Type::kZero;
  if (!started_) {
    started_ = true;
    const double target =
        profile ? c.position_reference.value_at(in.time) : trajectory_.sample(in.time).position;
    if (std::abs(e.link_angle - target) > kApproachTolerance) {
      approach_ = MinimumJerkMove(in.time, e.link_angle, target, c.trajectory.max_velocity,
                                  c.trajectory.max_acceleration);
    }
  }
  const TrajectorySample r =
      brake_started_                   ? brake_.sample(in.time)
      : in.time < approach_.end_time() ? approach_.sample(in.time)
      : profile ? profile_sample(c.position_reference, in.time - approach_.duration())
                : trajectory_.sample(in.time - approach_.duration());
  last_reference_ = r;
  const SeaCascadeOutput& u = law_->step({r.position, r.velocity, e.link_angle, e.motor_velocity});
  out_.command = u.torque;
  out_.command_limited = u.saturated;
  out_.desired_angle = r.position;
  out_.desired_velocity = r.velocity;
  out_.velocity_error = u.velocity_error;
  out_.force_reference = jl_ * r.acceleration;
  out_.link_inertia = jl_;
  out_.gain_link_inertia = gain_jl_;
  out_.link_inertia_estimate = est.inertia;
  out_.link_inertia_confident = est.confident;
  return out_;
}

void RotaryJointController::follow_estimate(const LinkInertiaEstimate& e) noexcept {
  const InertiaScheduleParams& p = params_.cascade.inertia_estimate;
  if (!e.confident) return;  // at rest or unexplained torque: hold the gains in use
  const double target = e.inertia;
  if (validate_tuning_input(model(target), params_.cascade.velocity_crossover) !=
      TuningStatus::kOk) {
    return;  // an estimate outside the rules' box is never scheduled
  }
  if (!following_ && std::abs(target - gain_jl_) <= p.min_change * gain_jl_) return;
  following_ = true;
  const double step = p.rate * joint_.sample_time;
  const double next = gain_jl_ + std::clamp(target - gain_jl_, -step, step);
  CascadeGains g;
  last_status_ = tune_cascade(model(next), params_.cascade.velocity_crossover, g);
  if (last_status_ != TuningStatus::kOk) {
    ++refused_;
    return;
  }
  law_->set_gains(g);
  gain_jl_ = next;
  ++updates_;
  if (next == target) following_ = false;
}

}  // namespace seactl
