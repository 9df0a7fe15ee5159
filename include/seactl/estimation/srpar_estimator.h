#pragma once

#include "seactl/estimation/sampled_rate.h"
#include "seactl/model/srpar_platform.h"

namespace seactl {

/// What the SRPAR's sensors say about the state of Eq. 20.
struct SrparEstimate {
  double spring_force = 0.0;       ///< F_s = K_s (X_w - X_l) [N]
  double motor_angle = 0.0;        ///< phi_m [rad]
  double nut_position = 0.0;       ///< X_w = phi_m / (rho N_p) [m]
  double ankle_angle = 0.0;        ///< phi_l = X_l / J with X_l = X_w - F_s / K_s [rad]
  double spring_force_rate = 0.0;  ///< dF_s, filtered [N/s]
  double ankle_velocity = 0.0;     ///< w_l, filtered [rad/s]
  double load_spring_rate = 0.0;   ///< s_l = -K_s J w_l [N/s]
};

/// Turns the motor encoder angle and the potentiometer's spring deflection into the paper's
/// variables. Sec. 2: the nut position comes from the motor rotation, the spring force from the
/// deflection, and the ankle angle from both through the linearised Jacobian of Eq. 6 (there is
/// no ankle sensor). Rates are backward differences through a first-order low-pass of cut-off
/// f_v (one pole, exact discretization: y += (1 - e^{-2 pi f_v T_s}) (diff - y)), each over
/// the samples its sensors really have (SampledRate): dF_s over the potentiometer's, w_l over
/// the cycles in which both the encoder and the potentiometer brought a new sample.
class SrparEstimator {
 public:
  SrparEstimator(const SrparPlatform& p, double velocity_cutoff);

  void reset();
  /// Positions and force only, no filter state (for one-off conversions).
  SrparEstimate estimate(double motor_angle, double spring_deflection) const;
  /// One cycle: updates the filtered rates. `motor_new` / `spring_new`: the encoder / the
  /// potentiometer brought a new sample this cycle (false: the HAL repeated its last one).
  const SrparEstimate& update(double motor_angle, double spring_deflection, bool motor_new = true,
                              bool spring_new = true);
  const SrparEstimate& last() const { return e_; }

 private:
  double ks_, inv_a_, inv_jac_, jac_;
  SampledRate force_rate_, ankle_rate_;
  SrparEstimate e_;
};

}  // namespace seactl
