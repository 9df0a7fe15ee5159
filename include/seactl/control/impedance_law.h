#pragma once

#include "seactl/model/signal_profile.h"

namespace seactl {

/// Desired impedance of Eq. 22 (a patient's therapy setting).
struct ImpedanceGains {
  double stiffness = 0.0;  ///< K_v [N m/rad]
  double damping = 0.0;    ///< B_v [N m s/rad]
};

/// Everything the impedance law needs.
struct ImpedanceLawParams {
  ImpedanceGains gains;
  SignalProfile trajectory;   ///< desired ankle angle phi_l^d(t) [rad]
  double jacobian = 0.0;      ///< J [m/rad] of the platform (Eq. 6 linearised)
  double effort_limit = 0.0;  ///< |J F_d| allowed [N m] (the prescribed interaction torque)
};

/// The outer impedance law, Eq. 22:
///   F_d = J^-1 (K_v (phi_l^d - phi_l) + B_v (w_l^d - w_l)),
/// with the desired ankle trajectory phi_l^d(t) (constant, sinusoid, chirp) and its derivative.
/// The platform torque it asks for, J F_d, is limited to effort_limit (a run file's: the
/// prescription's max_interaction_torque, under the URDF effort); a limited sample
/// is reported, not hidden.
class ImpedanceLaw {
 public:
  explicit ImpedanceLaw(const ImpedanceLawParams& params);

  struct Output {
    double force = 0.0;          ///< F_d [N]
    double desired_angle = 0.0;  ///< phi_l^d [rad]
    double desired_velocity = 0.0;
    /// The damping term B_v (w_l^d - w_l) / J of F_d [N] (0 when limited): what carries the
    /// measured ankle velocity's noise into F_d.
    double damping_force = 0.0;
    bool limited = false;
  };
  Output step(double t, double ankle_angle, double ankle_velocity) const;
  /// The same law around a trajectory blended from `start_angle`: phi_l^d = (1 - b) start +
  /// b phi_l^d(t), w_l^d = b_rate (phi_l^d(t) - start) + b w_l^d(t) (a restart's bumpless
  /// start; b from 0 to 1, b_rate its time derivative).
  Output step_from(double t, double ankle_angle, double ankle_velocity, double start_angle,
                   double b, double b_rate) const;

  const ImpedanceGains& gains() const { return gains_; }

 private:
  ImpedanceGains gains_;
  SignalProfile trajectory_;
  double inv_jac_, max_force_;
};

}  // namespace seactl
