#pragma once

#include "seactl/config/patient.h"
#include "seactl/model/signal_profile.h"

namespace seactl {

/// The outer impedance law, Eq. 22:
///   F_d = J^-1 (K_v (phi_l^d - phi_l) + B_v (w_l^d - w_l)),
/// with the desired ankle trajectory phi_l^d(t) (constant, sinusoid, chirp) and its derivative.
/// The platform torque it asks for, J F_d, is limited to the URDF effort limit; a limited sample
/// is reported, not hidden.
class ImpedanceLaw {
 public:
  ImpedanceLaw(const config::ImpedanceGains& gains, const SignalProfile& trajectory,
               double jacobian, double effort_limit);

  struct Output {
    double force = 0.0;          ///< F_d [N]
    double desired_angle = 0.0;  ///< phi_l^d [rad]
    double desired_velocity = 0.0;
    bool limited = false;
  };
  Output step(double t, double ankle_angle, double ankle_velocity) const;

  const config::ImpedanceGains& gains() const { return gains_; }

 private:
  config::ImpedanceGains gains_;
  SignalProfile trajectory_;
  double inv_jac_, max_force_;
};

}  // namespace seactl
