#pragma once

#include "seactl/estimation/sampled_rate.h"

namespace seactl {

/// Settings of the link-inertia estimate (beyond Ghidini et al.: their J_l comes from a payload
/// file; this one comes from the link's own dynamics).
struct LinkInertiaEstimatorParams {
  double sample_time = 0.0;       ///< T_s [s]
  double spring_stiffness = 0.0;  ///< k [N m/rad]
  double spring_damping = 0.0;    ///< h [N m s/rad]
  double backlash = 0.0;          ///< total gap width [rad]: the spring transmits beyond +-b/2
  double filter_cutoff = 5.0;     ///< [Hz] of the second-order state-variable filter
  double memory = 0.5;            ///< [s] forgetting time constant, lambda = 1 - T_s / memory
  double initial_inertia = 0.0;   ///< J_l before any excitation [kg m^2]
  /// Confident while the model leaves less than this share of the spring torque unexplained
  /// (RMS residual / RMS filtered tau_s over `check_window`) and the link is being accelerated.
  double confident_residual = 0.05;
  double check_window = 0.1;      ///< [s]
  double min_acceleration = 0.5;  ///< [rad/s^2] RMS filtered q'' over check_window: excited
};

struct LinkInertiaEstimate {
  double inertia = 0.0;     ///< J_l-hat [kg m^2]
  double residual = 1.0;    ///< RMS residual / RMS filtered spring torque over the check window
  double excitation = 0.0;  ///< RMS filtered link acceleration over the check window [rad/s^2]
  bool confident = false;
};

/// Recursive least squares with exponential forgetting on the link's equation of Eq. 1,
///   J_l q'' = tau_s,   tau_s = k dz(theta - q) + h (theta' - q')  (0 inside the backlash gap),
/// both sides through the same filter F(s) = w_f^2 / (s^2 + 2 zeta w_f s + w_f^2) (zeta = 0.7),
/// so that q'' comes from the link encoder without a raw second difference: the regression
/// F[tau_s] = J_l F[q''] holds exactly for the linear filter. The covariance is bounded so that
/// a joint at rest (no excitation) does not wind it up. The confidence is a check of the model
/// on the latest data, not the covariance (which cannot see a payload change at rest): while the
/// link accelerates, the share of the spring torque that J_l-hat leaves unexplained. At rest
/// nothing is learnt and the estimate is not confident. Arithmetic only: real-time safe.
class LinkInertiaEstimator {
 public:
  explicit LinkInertiaEstimator(const LinkInertiaEstimatorParams& p);
  void reset();
  /// One cycle of the two encoders: motor theta and link q [rad]. `is_new`: both brought a
  /// new sample this cycle (false: the HAL repeated one; the spring's rate then holds).
  const LinkInertiaEstimate& update(double motor_angle, double link_angle,
                                    bool is_new = true) noexcept;
  const LinkInertiaEstimate& estimate() const { return e_; }

 private:
  struct Svf {  ///< second-order state-variable filter: y, y', y''
    double y = 0.0, dy = 0.0, ddy = 0.0;
  };
  void filter(Svf& f, double u) const noexcept;

  LinkInertiaEstimatorParams p_;
  double lambda_ = 0.0, wf_ = 0.0;
  Svf q_, tau_;
  SampledRate deflection_rate_;  ///< (theta - q)' for the damping h, unfiltered
  bool started_ = false;
  double window_ = 0.0;  ///< exponential weight of the check window per sample
  double theta_hat_ = 0.0, cov_ = 0.0, res2_ = 0.0, y2_ = 0.0, phi2_ = 0.0;
  LinkInertiaEstimate e_;
};

}  // namespace seactl
