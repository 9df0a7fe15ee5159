#pragma once

#include <cstddef>
#include <span>

#include "seactl/identification/drive_response_fit.h"

namespace seactl::identification {

/// The rotary joint's motor side from the drive's torque and the two encoders over a motion
/// (issue 21: the motor friction, for the tuning rules). The motor's equation of Eq. 1 of
/// Ghidini et al. with Sec. 4's Coulomb friction,
///   J_m theta'' + f_m theta' + C_m sgn(theta') = tau - tau_s,   tau_s = J_l q'',
/// (the spring's torque on the link is the link's inertia times its acceleration: no gap, no
/// spring constant needed once J_l is known, fit_link_load's), is linear in (J_m, f_m, C_m).
/// Every signal goes through the link fit's filter F (StateVariableFilter, 5 Hz), so theta''
/// and q'' are F's own derivatives: F[tau] - J_l F[q''] = J_m F[theta''] + f_m F[theta'] +
/// C_m F[sgn theta']. The drive's torque of sample k was applied over the interval before it:
/// the mean of samples k and k + 1 is taken as the torque at k.
///
/// Where the motor stands still its friction is static, anywhere in [-C_m, C_m], which no
/// coefficient describes: rows are used only once the drive's velocity has been above
/// `moving_velocity` for the filter's settling time. Intervals as the link fit's: the spread
/// over `segments` parts of the record (delete-one jackknife, Student's t at 95 %).
struct MotorFrictionFitOptions {
  double sample_time = 0.0;       ///< T_s [s]
  double link_inertia = 0.0;      ///< J_l [kg m^2] (fit_link_load's)
  double filter_cutoff = 5.0;     ///< w_f / 2 pi [Hz]
  double moving_velocity = 0.05;  ///< |theta'| [rad/s] at or below which the motor may stick
  int segments = 8;               ///< parts of the record for the intervals (>= 3)
};

struct MotorFrictionFit {
  Estimate inertia;  ///< J_m [kg m^2]
  Estimate viscous;  ///< f_m [N m s/rad]
  Estimate coulomb;  ///< C_m [N m]
  /// RMS residual over RMS of F[tau] - J_l F[q''] over the rows used: the share of the motor's
  /// torque the model leaves unexplained.
  double residual_share = 0.0;
  std::size_t rows = 0;  ///< samples the regression used (moving)
};

/// `torque` tau [N m] as the drive reported it, `motor_velocity` theta' as it reported it
/// [rad/s], `motor_angle` theta and `link_angle` q [rad]: one sample per T_s, all as long as
/// each other. Throws std::invalid_argument for bad options, records of different lengths, or a
/// record whose moving rows cannot tell the three apart (under 1 s of motion, or singular).
MotorFrictionFit fit_motor_friction(std::span<const double> torque,
                                    std::span<const double> motor_velocity,
                                    std::span<const double> motor_angle,
                                    std::span<const double> link_angle,
                                    const MotorFrictionFitOptions& options);

}  // namespace seactl::identification
