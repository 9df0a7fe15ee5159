#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <string_view>

#include "seactl/estimation/state_variable_filter.h"

namespace seactl {

/// Settings of the online ankle-impedance estimate (beyond the paper: its Sec. 5.2 names it as
/// future work). The run file's controller.mode.estimator fills it; see the README's section on
/// mode detection for the defaults' derivation.
struct AnkleImpedanceEstimatorParams {
  double sample_time = 0.0;       ///< T_s [s]
  double jacobian = 0.0;          ///< J [m/rad]: tau = J F_s (Eq. 7)
  double platform_inertia = 0.0;  ///< J_plat [kg m^2], Table 1: the plate's own, known
  double platform_damping = 0.0;  ///< C_plat [N m s/rad], Table 1
  /// K_s [N/m]: the spring whose deflection gives both J F_s and phi_l (see the class note on
  /// the errors in the variables). 0 with angle_error 0: no compensation.
  double spring_stiffness = 0.0;
  /// [rad] RMS per sample of phi_l's error from the potentiometer (white, before the filter),
  /// the noise whose known covariance the fit subtracts. 0: plain least squares.
  double angle_error = 0.0;
  double filter_cutoff = 0.0;  ///< [Hz] of the state-variable filter on phi_l and J F_s
  double memory = 0.0;         ///< [s] forgetting time constant, lambda = exp(-T_s / memory)
  /// [rad] weighted standard deviation of phi_l over the memory above which the ankle moves
  /// enough for its stiffness to be identified (well above the angle's sensor floor).
  double excitation_angle = 0.0;
  /// [rad] weighted standard deviation of the filtered phi_l of an ankle at rest: the floor the
  /// potentiometer's quantization and noise leave. A locked ankle is bounded by it.
  double angle_noise = 0.0;
  /// [N m] weighted standard deviation of the foot torque that counts as a load on the ankle.
  double load_torque = 0.0;
  /// [N m/rad] the stiffness bound sigma_tau / max(sigma_phi, angle_noise) above which a loaded
  /// ankle that does not move is taken as locked (the fixed mode).
  double locked_stiffness = 0.0;
  /// The fit must explain this share of the torque's variance for the estimate to be confident.
  double min_fit = 0.0;
  double initial_stiffness = 0.0;  ///< K_h-hat before any excitation [N m/rad]
  double initial_damping = 0.0;    ///< C_h-hat before any excitation [N m s/rad]
  double initial_inertia = 0.0;    ///< J_h-hat before any excitation [kg m^2]
};

/// What the estimator can say this sample (the explicit excitation rule).
enum class AnkleExcitation : std::uint8_t {
  kNone = 0,    ///< neither motion nor load: the estimate is held, not confident
  kMoving = 1,  ///< sigma_phi >= excitation_angle: stiffness and damping identified
  kLocked = 2,  ///< loaded, no motion beyond the sensor floor: stiffness above locked_stiffness
};

constexpr std::string_view to_string(AnkleExcitation e) {
  switch (e) {
    case AnkleExcitation::kNone:
      return "none";
    case AnkleExcitation::kMoving:
      return "moving";
    case AnkleExcitation::kLocked:
      return "locked";
  }
  return "invalid";
}

struct AnkleImpedanceEstimate {
  double stiffness = 0.0;  ///< K_h-hat [N m/rad] (held unless moving)
  double damping = 0.0;    ///< C_h-hat [N m s/rad] (held unless moving)
  double inertia = 0.0;    ///< J_h-hat [kg m^2] (held unless moving; see the class note)
  double torque_offset =
      0.0;                    ///< b-hat: the torque the fit leaves to the patient's own tau_h [N m]
  double angle_spread = 0.0;  ///< sigma_phi over the memory [rad]
  double torque_spread = 0.0;  ///< sigma_tau over the memory [N m]
  /// sigma_tau / max(sigma_phi, angle_noise): a lower bound of the stiffness from the spreads
  /// alone, what the locked rule compares [N m/rad].
  double stiffness_bound = 0.0;
  double fit = 0.0;  ///< 1 - residual variance / torque variance of the latest fit, in [0, 1]
  /// dK_h-hat / d(tau_h'): how far the latest fit's stiffness moves per N m/s at which the
  /// patient's own torque ramps over the memory [N m/rad per N m/s = s/rad] (held unless moving;
  /// see the class note on the drift).
  double drift_sensitivity = 0.0;
  /// K_h-hat's standard error from the residual over the memory's independent samples
  /// [N m/rad] (held unless moving): large where the angle's motion is nearly explained by its
  /// own rate, as at a turning point of a slow trajectory.
  double stiffness_standard_error = 0.0;
  AnkleExcitation excitation = AnkleExcitation::kNone;
  bool confident = false;  ///< moving with fit >= min_fit, or locked
};

/// Online estimate of the patient's ankle impedance from the spring force and the ankle angle
/// (there is no ankle sensor: phi_l comes from the motor encoder and the potentiometer, Eq. 6).
///
/// The load side of Eqs. 7-8 with the plate's own J_plat, C_plat moved left,
///   y = J F_s - J_plat phi'' - C_plat phi' = K_h phi + C_h phi' + J_h phi'' + tau_h,
/// is what the foot exerts on the plate. phi and J F_s go through one state-variable filter
/// (10 Hz), so phi' and phi'' are filtered derivatives and the equation holds for the filtered
/// signals. The fit is exponentially weighted least squares with forgetting (an RLS over the
/// memory, kept as weighted means and centred (co)variances, so it is exact, fixed-size and O(1))
/// on y = K phi + C phi' + J phi'' + b: the offset b takes the patient's own torque, which
/// changes slowly against the memory. At therapy speeds (0.25 Hz, 0.1 rad) J_h phi'' is 0.1 % of
/// K_h phi and J_h is not observable (phi'' = -w^2 phi); it is kept at its previous value by the
/// regularization then, and fitted in the fast transients after a mode switch, where it is not
/// negligible (resistive after passive: phi'' ~ 50 rad/s^2, J_h phi'' ~ 4 N m).
///
/// The excitation rule, explicit: K and C are solved only while sigma_phi >= excitation_angle
/// (moving). A loaded ankle whose angle does not leave the sensor floor (sigma_tau >=
/// load_torque with sigma_tau / max(sigma_phi, angle_noise) >= locked_stiffness) is reported
/// locked: its stiffness is beyond what the angle sensor can resolve, and no number is claimed
/// for it. Otherwise nothing is learnt: the last estimate is held and is not confident. The
/// 3x3 solve is regularized towards the previous estimate with the sensor floor's own variance
/// (angle_noise^2 on K, (angle_noise / memory)^2 on C, (angle_noise / memory^2)^2 on J: at most
/// 1 % of a moving ankle's), so a weakly excited direction keeps its value.
///
/// Errors in the variables: phi_l = (X_w - delta) / J and J F_s = J K_s delta take the same
/// potentiometer deflection delta, so its error e enters the regressor as -e / J and the torque
/// as +J K_s e (plus the platform's J_plat, C_plat on the filtered derivatives), correlated,
/// and least squares is biased (K-hat pulled along -K_s J^2 = -288 N m/rad on the SRPAR). With
/// e white of known RMS J angle_error, the filtered noise's covariance P of (phi, phi', phi'') is
/// fixed by the filter (summed from its impulse response at construction), and the fit solves
/// the bias-compensated normal equations (C_vv - s P) theta = C_vy + s P c, c = (K_s J^2,
/// C_plat, J_plat). s = 1 unless a direction's measured variance is less than twice the noise's
/// (an ankle near rest): s is then cut so that no more than half of any measured variance is
/// taken for noise, which keeps the matrix positive definite with margin. The confidence (fit,
/// residual_variance) is computed on the measured moments, uncompensated, as before; an ankle
/// that does not move is gated by the excitation rule before any of this.
///
/// The drift: the offset b takes the patient's torque as constant over the memory. A torque that
/// ramps at tau_h' while the ankle moves at phi' along a straight line (the 0.25 Hz therapy
/// motion is one over 0.07 s) reads as stiffness, K-hat = K + tau_h' / phi' (measured on the
/// second patient at the 1 s checks: -18.0 % against -17.5 % from drift_sensitivity below,
/// +28.3 % against +29.0 %). No fit of F_s and phi
/// alone can tell the two apart while the motion is a straight line: a drift regressor b1 t is
/// then collinear with phi (tried with 0.5-3 s memories restarted at each detected switch: the
/// detrended phi left 1e-5 to 7e-5 rad, the sensor's floor, and K-hat went to 0 or beyond 100 %).
/// The estimate therefore states its exposure: drift_sensitivity = dK-hat / d(tau_h'), the first
/// element of q = (C_vv - s P + G)^-1 (c_vt + G q_prev), c_vt the covariance of v with the sample
/// time over the memory and G q_prev what the regularization carries of the last fit's own;
/// times a bound on the patient's torque rate it bounds the drift's share of K-hat (the caller
/// holds the bound: it depends on the mode, see SrparController).
///
/// Across a mode switch the memory holds both ankles for a while; the fit then follows the new
/// one within about its memory (measured: 0.11 s resistive to passive). Restarting the memory
/// at a jump of the prediction error was tried and is worse: the transient right after a switch
/// is a single exponential, along which phi, phi' and phi'' are collinear, so only the sum
/// K - C/tau + J/tau^2 is identifiable there (K-hat went to 0 and C-hat negative).
class AnkleImpedanceEstimator {
 public:
  /// Why a parameter set is refused (nullptr: valid). Checked apart from update().
  static const char* check(const AnkleImpedanceEstimatorParams& p);

  explicit AnkleImpedanceEstimator(const AnkleImpedanceEstimatorParams& p);
  void reset();
  /// One sample: spring force F_s [N] and ankle angle phi_l [rad].
  const AnkleImpedanceEstimate& update(double spring_force, double ankle_angle) noexcept;
  const AnkleImpedanceEstimate& estimate() const { return e_; }
  /// This sample's deviations from the memory's weighted means (before they take it in): of
  /// v = (phi, phi', phi'') and of y. y - theta' v about the mean is dy - theta' dv.
  const Eigen::Vector3d& angle_deviation() const { return dv_; }
  double torque_deviation() const { return dy_; }
  /// This sample's filtered v = (phi, phi', phi'') and y = J F_s - J_plat phi'' - C_plat phi'
  /// (the foot's torque on the plate): what a model (K, C, J) is held against.
  const Eigen::Vector3d& regressor() const { return v_; }
  double foot_torque() const { return y_; }
  /// The weighted variance over the memory of y - (K phi + C phi' + J phi'') about its own mean:
  /// how well a given ankle (K, C, J) explains the latest data, whatever the patient's own
  /// (slow) torque adds [N m^2]. Arithmetic only.
  double residual_variance(double stiffness, double damping, double inertia) const noexcept {
    const Eigen::Vector3d t(stiffness, damping, inertia);
    return std::max(s_yy_ - 2.0 * t.dot(s_vy_) + t.dot(s_vv_ * t), 0.0);
  }
  const AnkleImpedanceEstimatorParams& params() const { return p_; }

 private:
  AnkleImpedanceEstimatorParams p_;
  double lambda_ = 0.0;
  double inverse_independent_samples_ = 1.0;  ///< 1 / the memory's independent samples
  StateVariableFilter phi_, tau_;
  bool started_ = false;
  // Weighted means of v = (phi, phi', phi'') and y, centred (co)variances.
  Eigen::Vector3d m_v_ = Eigen::Vector3d::Zero();
  double m_y_ = 0.0;
  Eigen::Matrix3d s_vv_ = Eigen::Matrix3d::Zero();
  Eigen::Vector3d s_vy_ = Eigen::Vector3d::Zero();
  double s_yy_ = 0.0;
  Eigen::Matrix3d noise_vv_ = Eigen::Matrix3d::Zero();  ///< P: the noise's C_vv share
  Eigen::Vector3d noise_vy_ = Eigen::Vector3d::Zero();  ///< -P c: the noise's C_vy share
  Eigen::Vector3d noise_cap_ =
      Eigen::Vector3d::Zero();  ///< 0.5 / diag(P): s's bound per unit variance
  Eigen::Vector3d dv_ = Eigen::Vector3d::Zero();
  double dy_ = 0.0;
  Eigen::Vector3d s_vt_ = Eigen::Vector3d::Zero();  ///< covariance of v with the sample time
  double time_from_mean_ = 0.0;  ///< this sample's time less the memory's mean time [s]
  Eigen::Vector3d drift_ = Eigen::Vector3d::Zero();  ///< d theta / d(tau_h'), all three
  Eigen::Vector3d v_ = Eigen::Vector3d::Zero();
  double y_ = 0.0;
  Eigen::Vector3d theta_ = Eigen::Vector3d::Zero();  ///< (K, C, J)
  Eigen::Vector3d reg_ = Eigen::Vector3d::Zero();    ///< regularization weights
  double weight_ = 0.0;  ///< sum of the weights so far (1 - lambda^n): unbiased start

  AnkleImpedanceEstimate e_;
};

}  // namespace seactl
