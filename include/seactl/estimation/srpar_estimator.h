#pragma once

#include "seactl/config/srpar_platform.h"

namespace seactl {

/// What the SRPAR's sensors say about the state of Eq. 20, before filtering.
struct SrparEstimate {
  double spring_force = 0.0;  ///< F_s = K_s (X_w - X_l) [N]
  double motor_angle = 0.0;   ///< phi_m [rad]
  double nut_position = 0.0;  ///< X_w = phi_m / (rho N_p) [m]
  double ankle_angle = 0.0;   ///< phi_l = X_l / J with X_l = X_w - F_s / K_s [rad]
};

/// Turns the motor encoder angle and the potentiometer's spring deflection into the paper's
/// variables. Sec. 2: the nut position comes from the motor rotation, the spring force from the
/// deflection, and the ankle angle from both through the linearised Jacobian of Eq. 6 (there is
/// no ankle sensor). Velocities and their filters come with the mode detector.
class SrparEstimator {
 public:
  explicit SrparEstimator(const config::SrparPlatform& p)
      : ks_(p.spring_stiffness), inv_a_(1.0 / p.motor_to_nut()), inv_jac_(1.0 / p.jacobian) {}

  SrparEstimate estimate(double motor_angle, double spring_deflection) const {
    SrparEstimate e;
    e.motor_angle = motor_angle;
    e.nut_position = motor_angle * inv_a_;
    e.spring_force = ks_ * spring_deflection;
    e.ankle_angle = (e.nut_position - spring_deflection) * inv_jac_;
    return e;
  }

 private:
  double ks_, inv_a_, inv_jac_;
};

}  // namespace seactl
