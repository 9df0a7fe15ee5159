#pragma once

#include <Eigen/Core>

#include "seactl/model/linear_discretization.h"
#include "seactl/model/patient.h"
#include "seactl/model/srpar_platform.h"

namespace seactl {

/// Which reading of the garbled Eq. 20 to build.
///
/// Both take the motor as an ideal velocity source (Sec. 2.2; the EPOS loop, ~33,000 1/s with
/// Table 1's gains, is two orders faster than the force loop) with input w_m. The kinematics are
///   dF_s = K_s (w_m / (rho N_p) - J w_l),   J_l dw_l = J F_s - tau_h - C_l w_l - K_h phi_l,
/// and eliminating phi_l = (phi_m / (rho N_p) - F_s / K_s) / J as the paper does,
///   ddF_s = -C_l/J_l dF_s - (K_h + K_s J^2)/J_l F_s + K_h K_s/(rho N_p J_l) phi_m
///           + K_s C_l/(rho N_p J_l) w_m + K_s/(rho N_p) dw_m + K_s J/J_l tau_h.
/// With dF_s as a state this needs the derivative of the input. Eq. 20 removes it by substituting
/// the motor dynamics of Eq. 18 for dw_m, which contradicts the velocity source and is where its
/// -K_s/M_meq term comes from (with B_t = C_p = 0 the B_meq and C_m terms of B_a(1) then cancel
/// once its lost rho is restored, B_meq = (rho N_p)^2 C_m).
enum class SrparDesignReading {
  /// Exactly the velocity-source physics, in the state
  ///   x_a = [s_l, F_s, phi_m, phi_l],  s_l = dF_s - K_s/(rho N_p) w_m = -K_s J w_l,
  /// the part of the spring-force rate that the load's motion makes (Eq. 21), which needs no
  /// input derivative:
  ///   ds_l   = -C_l/J_l s_l - (K_h + K_s J^2)/J_l F_s + K_h K_s/(rho N_p J_l) phi_m + K_s J/J_l
  ///   tau_h
  ///   dF_s   = s_l + K_s/(rho N_p) w_m,  dphi_m = w_m,  dphi_l = -s_l/(K_s J).
  /// Its F_s/w_m is K_s/(rho N_p s) (J_l s^2 + C_l s + K_h)/(J_l s^2 + C_l s + K_h + K_s J^2).
  /// The gain K_1 multiplies s_l; the runtime feeds it -K_s J w_l. The default design model.
  kVelocitySource,
  /// The numbers the paper actually computed, state [dF_s, F_s, phi_m, phi_l]: the rows above
  /// without dw_m and without -K_s/M_meq, B_a(1) = K_s C_l/(rho N_p J_l), and F_a(1,3) =
  /// K_s/(rho N_p J_l) with no K_h factor. Only this reproduces the printed Eq. 27 (2.72 in
  /// F_3(1,3)); physically it is off by the factor K_h and misses the input derivative. Kept to
  /// check our reading of the paper, not for control.
  kPaperEq27,
};

/// Continuous design model of one mode: Eq. 23, dx_a = F_a x_a + B_a w_m + G_a tau_h.
struct SrparContinuousModel {
  Eigen::Matrix4d fa;
  Eigen::Vector4d ba;
  Eigen::Vector4d ga;
};

SrparContinuousModel srpar_design_model(const SrparPlatform& platform, const AnkleImpedance& ankle,
                                        SrparDesignReading reading);

/// How Eq. 24's augmented model is discretized.
enum class SrparDiscretization {
  /// Plant and integral state x_int (dx_int = r - F_s) discretized together by exact ZOH; this
  /// is what reproduces Eq. 27's B_k(5) = -2e-6 (the printed [F_a,k 0; C_a T_s 1] would give 0).
  kExactZohJoint,
  /// The Omega series of Sec. 3.1.1 (10 terms) for the plant, then Eq. 24 as printed:
  /// F = [F_a,k 0; C_a T_s 1], B = [B_a,k; 0].
  kOmegaSeriesPrinted,
};

/// The 5-state discrete model of Eq. 24 for one mode: x = [x_a; x_int], u = w_m.
struct SrparDiscreteModel {
  Eigen::Matrix<double, 5, 5> f;
  Eigen::Matrix<double, 5, 1> b;
};

SrparDiscreteModel srpar_discrete_model(const SrparContinuousModel& m, double ts,
                                        SrparDiscretization how);

}  // namespace seactl
