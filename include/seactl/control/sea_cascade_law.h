#pragma once

#include "seactl/control/sea_tuning_rules.h"

namespace seactl {

/// The PD-PI cascade's fixed settings (its gains come from the tuning rules).
struct SeaCascadeParams {
  double sample_time = 0.0;  ///< T_s [s]
  double max_torque = 0.0;   ///< |tau| the drive can deliver [N m]: the PI's saturation
  /// Time constant [s] with which the outer loop's bumpless-transfer offset decays after a gain
  /// change (the PD has no integrator to absorb the change of K_p,p e_q).
  double bumpless_time_constant = 0.05;
};

/// One cycle's inputs, SI units.
struct SeaCascadeInput {
  double position_reference = 0.0;    ///< q_d [rad], from the planner
  double velocity_feedforward = 0.0;  ///< dq_d [rad/s], the planner's velocity (Fig. 2)
  double link_position = 0.0;         ///< q [rad], link encoder
  double motor_velocity = 0.0;        ///< d theta [rad/s], from the motor encoder
};

struct SeaCascadeOutput {
  double torque = 0.0;              ///< tau, saturated at max_torque [N m]
  double torque_unsaturated = 0.0;  ///< the PI's output before the saturation [N m]
  double velocity_setpoint = 0.0;   ///< d theta_sp = PD + feedforward [rad/s]
  double position_error = 0.0;      ///< q_d - q [rad]
  double velocity_error = 0.0;      ///< d theta_sp - d theta [rad/s]
  bool saturated = false;
};

/// The PD-PI cascade of Fig. 2 of Ghidini et al., sampled at T_s:
///   outer (Eq. 13)  d theta_sp = K_p,p e_q + D + d q_d,   D(s) = K_d,p s / (T_f,p s + 1) e_q,
///   inner (Eq. 9)   tau = sat(K_p,v e_v + I),             I(s) = K_i,v / s e_v,
/// with e_q = q_d - q and e_v = d theta_sp - d theta. The derivative filter is discretized by
/// backward Euler, D_k = (T_f D_{k-1} + K_d (e_k - e_{k-1})) / (T_f + T_s), which is stable for
/// every T_f >= 0 (T_f,p = 0.2 / w_n = 6.9 ms here, seven samples). The integrator is forward
/// Euler with conditional integration (anti-windup): it stops while the output is saturated and
/// the error drives it further in, and never holds more than max_torque on its own.
///
/// set_gains() is bumpless: the integrator takes up (K_p,v,old - K_p,v,new) e_v and a decaying
/// offset takes up (K_p,p,old - K_p,p,new) e_q, so the torque of the cycle after the change
/// differs from the one before only by what the errors' own motion makes. Arithmetic only:
/// step() and set_gains() allocate nothing.
class SeaCascadeLaw {
 public:
  SeaCascadeLaw(const SeaCascadeParams& params, const CascadeGains& gains);

  void reset() noexcept;
  const SeaCascadeOutput& step(const SeaCascadeInput& in) noexcept;
  void set_gains(const CascadeGains& g) noexcept;

  const CascadeGains& gains() const { return g_; }
  const SeaCascadeOutput& output() const { return out_; }
  double integrator() const { return integral_; }

 private:
  SeaCascadeParams p_;
  CascadeGains g_;
  double bumpless_decay_ = 0.0;
  double integral_ = 0.0, derivative_ = 0.0, offset_ = 0.0, last_eq_ = 0.0;
  bool started_ = false;
  SeaCascadeOutput out_;
};

}  // namespace seactl
