#pragma once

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
/// discretization: y += (1 - e^{-2 pi f_v T_s}) (diff - y)), as the SRPAR's estimator does.
class RotaryJointEstimator {
 public:
  RotaryJointEstimator(const RotaryJoint& joint, double velocity_cutoff);

  void reset();
  const RotaryJointEstimate& update(double motor_angle, double link_angle);
  const RotaryJointEstimate& last() const { return e_; }

 private:
  double k_, ts_, alpha_;
  RotaryJointEstimate e_;
  bool started_ = false;
};

}  // namespace seactl
