#pragma once

#include "seactl/model/patient.h"
#include "seactl/model/srpar_platform.h"
#include "seactl/model/transfer_function.h"

namespace seactl {

/// Lumped parameters of the SRPAR-human system in one operation mode, in the linear coordinates
/// of Eqs. 1-10 (nut X_w, load X_l).
struct SrparLumpedModel {
  double m_meq, b_meq;  ///< Eq. 2
  double m_l, b_l,
      k_l;    ///< Eq. 8 with J constant (dJ/dt = 0): M_l = J_l/J^2, B_l = C_l/J^2, K_l = K_h/J^2
  double ks;  ///< K_s
  double a;   ///< rho N_p: motor angle per metre of nut travel
  double kt, kp, ki;  ///< K_t and the EPOS velocity PI
  double jac;         ///< J [m/rad]
};

SrparLumpedModel srpar_lumped_model(const SrparPlatform& platform, const AnkleImpedance& ankle);

/// F_s / w_m^d of the SRPAR with the EPOS velocity PI in the loop, derived from Eqs. 1, 3, 7, 9
/// and 10 (not transcribed from Eq. 13, which is dimensionally inconsistent as printed).
///
/// With Z_meq = M_meq s + B_meq, Z_l = M_l s + B_l + K_l/s and K_PI = K_p + K_i/s, the velocity
/// loop turns the motor into the impedance Z_m' = Z_meq + (rho N_p)^2 K_t K_PI, and
///
///   F_s/w_m^d = K_s rho N_p K_t K_PI Z_l / (s Z_m' Z_l + K_s (Z_l + Z_m')).
///
/// Eq. 13 of the paper has K_PI multiplying Z_meq where the physics puts (rho N_p)^2 K_t K_PI
/// beside it. Multiplied through by s^2 this is a ratio of polynomials of degree 3 over 5 with a
/// pole at s = 0 whenever K_h > 0 (a held motor velocity winds the spring up without bound).
TransferFunction srpar_force_per_velocity_command(const SrparLumpedModel& m);

/// F_s / tau_h for the same loop, Eq. 14 corrected the same way:
///   F_s/tau_h = K_s J^-1 Z_m' / (s Z_m' Z_l + K_s (Z_l + Z_m')).
TransferFunction srpar_force_per_patient_torque(const SrparLumpedModel& m);

}  // namespace seactl
