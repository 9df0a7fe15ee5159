#pragma once

namespace seactl {

/// The motor velocity command that makes the drive's PI velocity loop follow a reference w_r
/// without the position overshoot it has under a ramp. The loop's current i = K_p e + K_i int e
/// (e = u - w, the current loop taken as ideal) must supply the torque the motion needs,
///   K_t i = tau = J dw/dt + C w + tau_L,
/// J and C the inertia and damping at the motor, tau_L the load's torque (the spring's force
/// through the screw and the belt, F_s / (rho N_p)). Following w_r exactly takes the error
///   E(s) = tau(s) / (K_t (K_p + K_i / s)) = 1 / (K_t K_p) * [s / (s + K_i / K_p)] tau(s),
/// so the command is u = w_r + e: the torque the reference needs, high-passed at the PI's zero
/// K_i / K_p, over K_t K_p. Fed only w_r, the integral lags a ramp of the set-point and then
/// overshoots it in position: on the SRPAR the spring force overshot a 100 N step by 5.6 % with
/// the rest of the feedforward right (measured, fixed mode, issue 21). Everything here is the
/// reference's (its derivative, not a measurement's): no noise is added. The gains are the
/// platform's `rig_loops` (the drive as modelled; an identification of the rig's own drive
/// replaces them). Backward-Euler high-pass and difference; plain arithmetic.
struct VelocityLoopInverseParams {
  double sample_time = 0.0;      ///< T_s [s]
  double inertia = 0.0;          ///< J at the motor [kg m^2]
  double damping = 0.0;          ///< C at the motor [N m s/rad]
  double torque_constant = 0.0;  ///< K_t [N m/A]
  double velocity_kp = 0.0;      ///< K_p [A/(rad/s)]
  double velocity_ki = 0.0;      ///< K_i [A/rad]
};

class VelocityLoopInverse {
 public:
  explicit VelocityLoopInverse(const VelocityLoopInverseParams& params);
  void reset();
  /// One sample of the feedforward motor velocity w_r [rad/s] and the load torque the motor
  /// will meet with it [N m]; returns the correction to add to w_r [rad/s] (on the first sample
  /// no acceleration is known yet: 0 is taken).
  double step(double reference_velocity, double load_torque);

 private:
  double ts_, inertia_, damping_, gain_, alpha_;
  double previous_velocity_ = 0.0, previous_torque_ = 0.0, high_passed_ = 0.0;
  bool started_ = false;
};

}  // namespace seactl
