#include "seactl/control/sea_cascade_law.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace seactl {

SeaCascadeLaw::SeaCascadeLaw(const SeaCascadeParams& params, const CascadeGains& gains)
    : p_(params), g_(gains) {
  if (!(p_.sample_time > 0.0) || !(p_.max_torque > 0.0) || !(p_.bumpless_time_constant > 0.0)) {
    throw std::invalid_argument(
        "SeaCascadeLaw: sample time, max torque and bumpless time constant must be > 0");
  }
  if (!(g_.kp_v > 0.0) || !(g_.ki_v >= 0.0) || !(g_.kp_p >= 0.0) || !(g_.tf_p >= 0.0)) {
    throw std::invalid_argument("SeaCascadeLaw: gains from tune_cascade() expected");
  }
  bumpless_decay_ = std::exp(-p_.sample_time / p_.bumpless_time_constant);
}

void SeaCascadeLaw::reset() noexcept {
  integral_ = derivative_ = offset_ = last_eq_ = 0.0;
  started_ = false;
  out_ = SeaCascadeOutput{};
}

void SeaCascadeLaw::set_gains(const CascadeGains& g) noexcept {
  if (started_) {
    // Bumpless: the next output with the new gains equals the one the old gains would give for
    // the same errors. The PD's derivative state D is an output already (kept); its P term's
    // change goes into the decaying offset; the PI's P term's change into its integrator.
    offset_ += (g_.kp_p - g.kp_p) * last_eq_;
    integral_ += (g_.kp_v - g.kp_v) * out_.velocity_error;
  }
  g_ = g;
}

const SeaCascadeOutput& SeaCascadeLaw::step(const SeaCascadeInput& in) noexcept {
  const double ts = p_.sample_time;
  // Outer loop: PD on link position, plus the planner's velocity.
  const double eq = in.position_reference - in.link_position;
  if (!started_) last_eq_ = eq;  // no derivative kick on the first sample
  derivative_ = (g_.tf_p * derivative_ + g_.kd_p * (eq - last_eq_)) / (g_.tf_p + ts);
  last_eq_ = eq;
  const double setpoint = g_.kp_p * eq + derivative_ + offset_ + in.velocity_feedforward;
  offset_ *= bumpless_decay_;
  // Inner loop: PI on motor velocity, saturated, with conditional integration.
  const double ev = setpoint - in.motor_velocity;
  const double unsat = g_.kp_v * ev + integral_;
  const double tau = std::clamp(unsat, -p_.max_torque, p_.max_torque);
  const bool saturated = tau != unsat;
  const bool winding_up = saturated && ((unsat > 0.0) == (ev > 0.0));
  if (!winding_up) {
    integral_ = std::clamp(integral_ + g_.ki_v * ts * ev, -p_.max_torque, p_.max_torque);
  }
  started_ = true;
  out_.torque = tau;
  out_.torque_unsaturated = unsat;
  out_.velocity_setpoint = setpoint;
  out_.position_error = eq;
  out_.velocity_error = ev;
  out_.saturated = saturated;
  return out_;
}

}  // namespace seactl
