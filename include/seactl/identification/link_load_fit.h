#pragma once

#include <span>

#include "seactl/identification/drive_response_fit.h"

namespace seactl::identification {

/// The rotary joint's link side from its two encoders over a motion (issue 21: J_l with the
/// payload, the spring's damping h, the backlash, for the tuning rules). The link's equation of
/// Eq. 1 of Ghidini et al.,
///   J_l q'' = tau_s,   tau_s = k dz_b(theta - q) + h (theta - q)'   (0 inside the gap),
/// dz_b the dead zone of total width b, k the spring's stiffness (the joint file's: the torque
/// scale, which the encoders alone cannot give), is linear in (J_l, h) for a given b. Both sides
/// go through the same filter F(s) = w_f^2 / (s^2 + 2 zeta w_f s + w_f^2) (zeta 0.7), so that
/// q'' is F's own second derivative of q (no raw second difference of the encoder): the
/// regression F[q''] = (k F[dz_b] + h F[(theta - q)' outside the gap]) / J_l holds exactly for
/// the linear filter, its error on the acceleration (the side the gap does not change). b is the
/// width on a grid whose least-squares residual is smallest.
///
/// The confidence intervals come from the spread of the fit over `segments` equal parts of the
/// record (Student's t at 95 %), not from the residual's variance: the filtered residual is
/// correlated from sample to sample, so the least squares' own variance would be optimistic.
struct LinkLoadFitOptions {
  double sample_time = 0.0;       ///< T_s [s]
  double spring_stiffness = 0.0;  ///< k [N m/rad]
  double filter_cutoff = 5.0;     ///< w_f / 2 pi [Hz]
  double backlash_max = 0.05;     ///< the grid's widest gap [rad]
  int backlash_steps = 100;       ///< grid points from 0 to backlash_max
  int segments = 8;               ///< parts of the record for the intervals (>= 3)
};

struct LinkLoadFit {
  Estimate inertia;   ///< J_l [kg m^2]
  Estimate damping;   ///< h [N m s/rad]
  Estimate backlash;  ///< b [rad]: ci95 from the segments' spread and half the grid's step
  /// RMS residual over RMS F[q''] at the fitted b: the share of the link's acceleration the
  /// model leaves unexplained.
  double residual_share = 0.0;
  /// RMS F[q''] over the record [rad/s^2]: how much the motion excited the inertia.
  double excitation = 0.0;
};

/// `motor_angle` theta and `link_angle` q [rad], one sample per T_s, as long as each other.
/// Throws std::invalid_argument for bad options, records of different lengths, fewer than
/// 2 s of samples per segment, or a record that does not excite the link (RMS F[q''] below
/// 0.1 rad/s^2: the inertia cannot be told from noise).
LinkLoadFit fit_link_load(std::span<const double> motor_angle, std::span<const double> link_angle,
                          const LinkLoadFitOptions& options);

}  // namespace seactl::identification
