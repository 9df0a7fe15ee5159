#pragma once

#include "seactl/estimation/sampled_rate.h"
#include "seactl/model/rotary_joint.h"

namespace seactl {

/// What the rotary joint's two encoders say about Eq. 1's state.
struct RotaryJointEstimate {
  double motor_angle = 0.0;     ///< theta, after the harmonic drive [rad]
  double link_angle = 0.0;      ///< q [rad]
  double spring_torque = 0.0;   ///< tau_s = k (theta - q) [N m] (backlash not modelled)
  double motor_velocity = 0.0;  ///< d theta, filtered [rad/s]
  double link_velocity = 0.0;   ///< dq, filtered [rad/s]
};

/// Backward differences through a first-order low-pass of cut-off f_v (one pole, exact
/// discretization: y += (1 - e^{-2 pi f_v T_s}) (diff - y)), as the SRPAR's estimator does,
/// each over the samples its encoder really has (SampledRate).
class RotaryJointEstimator {
 public:
  RotaryJointEstimator(const RotaryJoint& joint, double velocity_cutoff);

  void reset();
  /// One cycle. `motor_new` / `link_new`: the encoder brought a new sample this cycle (false:
  /// the HAL repeated its last one, whose rate then holds).
  const RotaryJointEstimate& update(double motor_angle, double link_angle, bool motor_new = true,
                                    bool link_new = true);
  const RotaryJointEstimate& last() const { return e_; }

 private:
  double k_;
  SampledRate motor_rate_, link_rate_;
  RotaryJointEstimate e_;
};

}  // namespace seactl
