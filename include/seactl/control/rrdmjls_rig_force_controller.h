#pragma once

#include <array>
#include <optional>

#include "seactl/control/drive_lag_compensator.h"
#include "seactl/control/rrdmjls_gain_table.h"
#include "seactl/model/operation_mode.h"

namespace seactl {

/// What the rig design's force law reads each sample.
struct SrparRigMeasurement {
  double spring_force = 0.0;   ///< F_s from the potentiometer [N]
  double motor_angle = 0.0;    ///< phi_m from the encoder [rad]
  double motor_current = 0.0;  ///< as the drive reports it [A]
};

struct RrDmjlsRigForceControllerParams {
  RrDmjlsRigRows rows;                ///< from a `structure: rig` gain table
  double sample_time = 0.0;           ///< T_s [s]
  double output_limit = 0.0;          ///< M_u [rad/s]
  double current_limit = 0.0;         ///< the drive's current limit [A]: the limit that binds
  double anti_windup_fraction = 0.0;  ///< integrate only below this fraction of current_limit
};

/// The rig design of RR-DMJLS force control (SrparRigRegulatorModel):
///   1. the mode's steady-state Kalman filter updates x_e = [s_l, F_s, phi_l, d] from the
///      potentiometer and the encoder;
///   2. u = u_r + K_theta [s_l, F_s - F_d, x_int, z_1..z_D], u_r = dF_d/dt / a, where K_theta
///      includes the velocity-source row -s_l/a (the motor velocity against the load motion);
///   3. the integral x_int (Eq. 24, on the estimated force) is held while the command is at
///      M_u or the drive's current is at its limit and the error would drive it further
///      (anti-windup on the limit that binds);
///   4. the filter predicts with the command the plant sees now, u_{k-D} (through the drive's
///      lag where the table has one: its states simulated from the command history);
///   5. where the table has a drive compensation, the command is sent through its
///      DriveLagCompensator (the drive measured made to answer as the lag the rows are for);
///      the rows, the filter and the history keep the command before it, the one the lag of
///      the design sees. A compensated command beyond M_u is clamped and counts as limited.
/// A mode change re-initialises x_int so that the command does not jump (bumpless transfer).
/// Plain object: step() allocates nothing.
class RrDmjlsRigForceController {
 public:
  explicit RrDmjlsRigForceController(const RrDmjlsRigForceControllerParams& params);

  void reset();
  /// One sample: F_d, the rate to feed forward (dF_d/dt at the instant the command reaches the
  /// plant, less the load's part of it there: LoadReferenceModel), measurement, mode, and the
  /// load's reference motion now, s_l,r (the regulator's s_l row acts on s_l - s_l,r; 0: on
  /// s_l, the one-degree-of-freedom law). Returns the motor velocity command [rad/s].
  double step(double force_reference, double force_reference_rate, const SrparRigMeasurement& y,
              OperationMode mode, double load_rate_reference = 0.0);

  bool output_limited() const { return limited_; }
  /// The drive compensation's share of the last command (sent less the command before the
  /// compensator, the one the design's drive lag answers to); 0 without one.
  double compensation() const { return compensation_; }
  bool integral_held() const { return held_; }
  double integral_state() const { return x_int_; }
  OperationMode active_mode() const { return mode_; }
  /// The filter's estimate after this sample's update: [s_l, F_s, phi_l, d].
  const Eigen::Vector4d& estimate() const { return x_post_; }

 private:
  double feedback(const RrDmjlsRigRows::Mode& m, double e_f, double s_l) const;

  RrDmjlsRigForceControllerParams p_;
  Eigen::Vector4d x_prior_ = Eigen::Vector4d::Zero();
  Eigen::Vector4d x_post_ = Eigen::Vector4d::Zero();
  double x_int_ = 0.0;
  /// z_[j] = u_{k-1-j} - u_r,{k-1-j}; u_[j] = u_{k-1-j}, the commands sent.
  std::array<double, RrDmjlsRigRows::kMaxDelay + 1> z_{}, u_{};
  /// The drive lag's states (rows.drive_states): driven by the feedback z_D (the regulator's
  /// v) and by the whole command u_{k-D} (the filter's).
  Eigen::Vector2d v_z_ = Eigen::Vector2d::Zero(), v_u_ = Eigen::Vector2d::Zero();
  std::optional<DriveLagCompensator> compensator_;
  OperationMode mode_ = OperationMode::kFixed;
  double compensation_ = 0.0;
  bool started_ = false;
  bool limited_ = false;
  bool held_ = false;
};

}  // namespace seactl
