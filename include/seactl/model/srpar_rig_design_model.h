#pragma once

#include <Eigen/Core>
#include <optional>

#include "seactl/model/patient.h"
#include "seactl/model/srpar_platform.h"

namespace seactl {

/// The SRPAR force-loop design model as the rig has it: the velocity-source physics of Eq. 20
/// (see SrparDesignReading::kVelocitySource), the command delay of the CANopen path and of the
/// drive's velocity loop, and the measurement path of the spring potentiometer and the motor
/// encoder. Two models per mode, designed on the same physics:
///
/// The regulator model (for RR-DMJLS, Eqs. 39-46), n = 3 + D states
///   x = [s_l, e_F, x_int, z_1 ... z_D],  e_F = F_s - F_d,  z_j = u_{k-j} - u_r,{k-j},
/// where s_l = -K_s J w_l is the load's part of dF_s (Eq. 21), x_int integrates F_d - F_s
/// (Eq. 24) and z_j are the last D commands less their reference feedforward: the plant sees
/// u_{k-D}. The command is
///   u_k = u_r,k + u_s,k + K_theta x_k,   u_r = dF_d/dt / a,   u_s = -s_l / a,   a = K_s/(rho N_p),
/// with the velocity-source feedforward u_r + u_s: the motor velocity that makes dF_d/dt against
/// the measured load motion (dF_s = s_l + a w_m). The regulator is designed on F + B u_s (the
/// loop as it runs), and the gain table stores the whole row u_s + K_theta.
///
/// The estimator model (a steady-state Kalman filter), states x_e = [s_l, F_s, phi_l, d] with
///   J_l dw_l = J F_s - C_l w_l - d,   d = tau_h + K_h phi_l  (a random walk),
/// input w_m (the command D samples ago) and outputs y = [F_s (potentiometer), phi_m (encoder)],
///   phi_m = rho N_p (F_s / K_s + J phi_l)  (the spring's deflection, Sec. 2).
/// Lumping the patient's stiffness into d keeps K_h, which the mode only bounds (Table 1's lower
/// limit is 0), out of the estimator; d is also the estimate of the patient's torque plus
/// stiffness, which a mode detector can use.
///
/// With a drive lag (a design from an identification: the drive's fitted closed velocity loop)
/// the plant sees w_m = g v_1 instead of g u_{k-D}, where
///   dv_1 = v_2,  dv_2 = -w_n^2 v_1 - 2 zeta w_n v_2 + w_n^2 u_{k-D}   (u held over the sample),
/// D then the pure delay in front of the lag; the regulator's state gains v = [v_1, v_2] driven
/// by the delayed feedback z_D (x = [s_l, e_F, x_int, z_1 .. z_D, v_1, v_2]), and the estimator
/// takes the lag driven by the whole command: both are the runtime's own simulations of the
/// lag (deterministic: the command history), exact under ZOH with the load (discretized
/// together).
struct SrparDriveLag {
  double natural_frequency = 0.0;  ///< w_n / 2 pi [Hz]
  double damping = 0.0;            ///< zeta [-]
};

struct SrparRigModelSpec {
  // NOLINTNEXTLINE(google-explicit-constructor): {D} reads as "D samples of delay"
  SrparRigModelSpec(int delay = 0, std::optional<SrparDriveLag> lag = std::nullopt)
      : delay_samples(delay), drive(lag) {}
  int delay_samples = 0;               ///< D: transport (CANopen: 1) + the drive's equivalent delay
  std::optional<SrparDriveLag> drive;  ///< the drive's lag after the delay; none: a pure delay
  int drive_states() const { return drive ? 2 : 0; }
};

/// Discrete regulator model of one mode: x_{k+1} = F x_k + B u_k (u the feedback command).
struct SrparRigRegulatorModel {
  Eigen::MatrixXd f;         ///< n x n, without the feedforward
  Eigen::MatrixXd b;         ///< n x 1
  Eigen::RowVectorXd u_s;    ///< 1 x n: u_s = -s_l / a as a row on x
  Eigen::MatrixXd f_closed;  ///< F + B u_s: the model RR-DMJLS designs on
};

/// Discrete estimator model of one mode: x_{k+1} = A x_k + B u_{k-D} + A_v v_k,  y_k = C x_k,
/// with the drive lag's own states v_{k+1} = A_d v_k + B_d u_{k-D} (SrparDriveLag; without a
/// lag A_v, A_d and B_d are zero and u_{k-D} is w_m).
struct SrparRigEstimatorModel {
  Eigen::Matrix4d a;
  Eigen::Vector4d b;
  Eigen::Matrix<double, 2, 4> c;
  Eigen::Matrix<double, 4, 2> a_v = Eigen::Matrix<double, 4, 2>::Zero();
  Eigen::Matrix2d drive_a = Eigen::Matrix2d::Zero();
  Eigen::Vector2d drive_b = Eigen::Vector2d::Zero();
  /// How a velocity error of the drive (w_m off its model, rad/s over a sample) enters x: the
  /// process noise's direction (the pure velocity source's B).
  Eigen::Vector4d b_noise;
};

/// Multipliers on the physical parameters (1 = nominal), for the uncertainty rows.
struct SrparRigParameterScale {
  double spring_stiffness = 1.0;  ///< K_s
  double load_inertia = 1.0;      ///< J_l = J_plat + J_h
  double load_damping = 1.0;      ///< C_l = C_plat + C_h
  double drive_gain = 1.0;        ///< the drive's velocity-loop gain: w_m = g u_{k-D}
};

SrparRigRegulatorModel srpar_rig_regulator_model(const SrparPlatform& p,
                                                 const AnkleImpedance& ankle,
                                                 const SrparRigModelSpec& spec,
                                                 const SrparRigParameterScale& scale = {});

SrparRigEstimatorModel srpar_rig_estimator_model(
    const SrparPlatform& p, const AnkleImpedance& ankle,
    const std::optional<SrparDriveLag>& drive = std::nullopt);

/// Relative half-ranges of the parameters (e.g. 0.1 = +-10 %).
struct SrparRigParameterRanges {
  double spring_stiffness = 0.0;
  double load_inertia = 0.0;
  double load_damping = 0.0;
  double drive_gain = 0.0;
};

/// The norm-bounded uncertainty of Eq. 40 that covers the parameter ranges: for each parameter,
/// the half-difference of [F B] between its two ends, factored by SVD as H_i Delta_i E_i; the
/// blocks are stacked, H = [H_1 ... H_p], [E_F E_B] = [E_1; ...; E_p], so that ||Delta|| <= 1
/// covers every parameter within its range independently (to first order).
struct SrparRigUncertainty {
  Eigen::MatrixXd h, e_f, e_b;
};

SrparRigUncertainty srpar_rig_uncertainty(const SrparPlatform& p, const AnkleImpedance& ankle,
                                          const SrparRigModelSpec& spec,
                                          const SrparRigParameterRanges& ranges);

}  // namespace seactl
