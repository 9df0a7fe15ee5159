#pragma once

#include <cstdint>
#include <string_view>

#include "seactl/model/rotary_joint_transfer_function.h"

namespace seactl {

/// Eq. 6 of Ghidini et al.: the joint in reduced (normalized) units. Time is scaled by the
/// natural frequency w_n = sqrt(k / J_m), angles by k, so that J_m and k become 1.
struct ReducedJoint {
  double link_inertia = 0.0;       ///< J_l-hat = J_l / J_m
  double motor_friction = 0.0;     ///< f_m-hat = f_m / k * w_n
  double spring_damping = 0.0;     ///< h-hat = h / k * w_n
  double natural_frequency = 0.0;  ///< w_n = sqrt(k / J_m) [rad/s]
};

/// Eq. 6 for the linear parameters of Eq. 1.
ReducedJoint reduce_joint(const RotaryJointLinearModel& m) noexcept;

/// Why the rules refused their inputs.
enum class TuningStatus : std::uint8_t {
  kOk,
  kBadVelocityCrossover,   ///< w_dv not one of Tables 1-8's {3, ..., 10}
  kNonFinite,              ///< a parameter is NaN, infinite or not positive where it must be
  kLinkInertiaOutOfBox,    ///< J_l-hat outside [0.5, 2]
  kMotorFrictionOutOfBox,  ///< f_m-hat outside [0, 0.5]
  kSpringDampingOutOfBox,  ///< h-hat outside [0, 0.5]
};

std::string_view to_string(TuningStatus s);

/// The box the rules were fitted over (Sec. 3.3). Outside it they are refused, never
/// extrapolated: the quadratic fits of Eqs. 17-18 are not robust designs beyond their data.
struct TuningRuleBox {
  static constexpr double kLinkInertiaMin = 0.5, kLinkInertiaMax = 2.0;
  static constexpr double kMotorFrictionMin = 0.0, kMotorFrictionMax = 0.5;
  static constexpr double kSpringDampingMin = 0.0, kSpringDampingMax = 0.5;
  static constexpr int kVelocityCrossoverMin = 3, kVelocityCrossoverMax = 10;
  /// Table 9 is for w_dp = 1 with T_f-hat = 1/5 (Eq. 18).
  static constexpr double kPositionCrossover = 1.0, kReducedFilterTime = 0.2;
};

/// The cascade's gains in reduced units (Eqs. 10 and 14, hatted).
struct ReducedCascadeGains {
  double kp_v = 0.0, ki_v = 0.0;              ///< PI on motor velocity (Eq. 17)
  double kp_p = 0.0, kd_p = 0.0, tf_p = 0.0;  ///< PD on link position (Eq. 18)
};

/// The cascade's gains in SI units, from the reduced ones by Eqs. 10 and 14.
struct CascadeGains {
  double kp_v = 0.0;  ///< K_p,v [N m s/rad]: motor torque per motor-velocity error
  double ki_v = 0.0;  ///< K_i,v [N m/rad]
  double kp_p = 0.0;  ///< K_p,p [1/s]: motor-velocity set-point per link-position error
  double kd_p = 0.0;  ///< K_d,p [-]
  double tf_p = 0.0;  ///< T_f,p [s], the derivative filter's time constant
  ReducedCascadeGains reduced;
  ReducedJoint joint;
  int velocity_crossover = 0;  ///< w_dv-hat; the inner loop's target crossover is w_dv-hat w_n
};

/// Checks the rules' inputs: w_dv in {3..10}, every parameter finite (J_m, k > 0), and the
/// reduced joint inside TuningRuleBox. Arithmetic only (no allocation): real-time safe.
TuningStatus validate_tuning_input(const RotaryJointLinearModel& m,
                                   int velocity_crossover) noexcept;

/// The tuning rules of Sec. 3.3: the motor-velocity PI of Eq. 17 with Table (w_dv - 2) and the
/// link-position PD of Eq. 18 with Table 9, scaled back to SI by Eqs. 10 and 14. Writes `out`
/// only when the inputs pass validate_tuning_input(); returns its status. Arithmetic only: this
/// is the scheduling update that runs in the real-time thread when J_l changes.
TuningStatus tune_cascade(const RotaryJointLinearModel& m, int velocity_crossover,
                          CascadeGains& out) noexcept;

/// Eq. 17 / 18 for one printed table: [1, J, J^2] T [1, f, f^2, h, h^2]^T, T as printed (3 x 5).
/// Exposed for the tests of the table orientation.
double evaluate_tuning_rule(const double (&table)[3][5], const ReducedJoint& j) noexcept;

/// The printed tables, rows multiplying [1, J_l-hat, J_l-hat^2] (README, errata). Index
/// w_dv - 3 for Tables 1-8; Table 4 (w_dv = 6) is the reconstructed one.
struct TuningTables {
  double kp_v[8][3][5];
  double ki_v[8][3][5];
  double kp_p[3][5];
  double kd_p[3][5];
};
const TuningTables& tuning_tables() noexcept;

}  // namespace seactl
