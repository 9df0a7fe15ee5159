#pragma once

#include <Eigen/Core>
#include <array>

#include "seactl/model/operation_mode.h"
#include "seactl/model/patient.h"

namespace seactl {

/// The load's motion that a force profile F_d(t) causes, for the rig force law's two-degree-of-
/// freedom feedforward. With the velocity source, dF_s/dt = a w_m + s_l (SrparRigRegulatorModel,
/// Eq. 21: s_l = -K_s J w_l): a motor velocity of dF_d/dt / a makes the force's rate only while
/// the ankle stands still. Where it moves (resistive, passive: a soft ankle follows the force),
/// the regulator's row -s_l / a makes up the load's motion as the estimator sees it, D samples
/// after it began, and the step lags, then overshoots through the integral (issue 21: passive
/// rise 36-54 ms, 3.3 % above the step). This model predicts that motion: the ankle of the
/// mode's nominal impedance (the patient file's J_h, C_h, K_h, plus the platform's J_plat,
/// C_plat) driven by the torque J F_d,
///   (J_plat + J_h) dw_l/dt = J F_d - (C_plat + C_h) w_l - K_h phi_l,    s_l,r = -K_s J w_l,
/// run D samples ahead of the loop on the profile's future values. The force law then feeds
/// (dF_d/dt - s_l,r) / a forward at t + D T_s and regulates the measured load motion against
/// s_l,r (its feedback on the deviation only): where the patient is the nominal one the
/// regulator sees no error; where not, the difference is a disturbance its integral removes, as
/// before. Exact ZOH per mode (F_d held over a sample); plain arithmetic, no allocation.
struct LoadReferenceModelParams {
  double sample_time = 0.0;                                ///< T_s [s]
  double jacobian = 0.0;                                   ///< J [m/rad]
  double spring_stiffness = 0.0;                           ///< K_s [N/m]
  double platform_inertia = 0.0;                           ///< J_plat [kg m^2]
  double platform_damping = 0.0;                           ///< C_plat [N m s/rad]
  std::array<AnkleImpedance, kNumOperationModes> ankle{};  ///< the nominal patient per mode
  int preview = 0;  ///< samples the model runs ahead (the design's delay D and its lag's)
};

class LoadReferenceModel {
 public:
  /// The rig gain table's longest command delay (RrDmjlsRigRows::kMaxDelay) and as much again
  /// of its drive lag's delay (RrDmjlsRigRows::lag_delay_samples()).
  static constexpr int kMaxPreview = 24;
  explicit LoadReferenceModel(const LoadReferenceModelParams& params);

  /// At rest (phi_l = w_l = 0): the load's motion is counted from where the run starts.
  void reset();
  /// One sample k: the profile's force at t_{k+D-1} (which, held over that sample, moves the
  /// model to k + D), the mode in use. Afterwards load_rate_ahead() is s_l,r at k + D, when the
  /// command of sample k reaches the plant, and load_rate_now() is s_l,r at k.
  void step(double force_ahead, OperationMode mode);
  double load_rate_ahead() const { return history_[0]; }
  double load_rate_now() const { return history_[static_cast<std::size_t>(preview_)]; }

 private:
  std::array<Eigen::Matrix2d, kNumOperationModes> a_{};
  std::array<Eigen::Vector2d, kNumOperationModes> b_{};
  double rate_per_velocity_ = 0.0;  ///< -K_s J: s_l per w_l
  int preview_ = 0;
  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();  ///< [phi_l, w_l] at k + D
  /// history_[j] = s_l,r at k + D - j.
  std::array<double, kMaxPreview + 1> history_{};
};

}  // namespace seactl
