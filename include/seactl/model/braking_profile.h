#pragma once

#include "seactl/model/trapezoid_trajectory.h"

namespace seactl {

/// The rotary joint's braking stop as a reference (Supervisor, StopKind::kBraking): from a
/// position q0 and velocity v0 to rest on a half-cosine velocity,
///   v(t) = v0 (1 + cos(pi t / T)) / 2,   q(t) = q0 + v0 (t + T sin(pi t / T) / pi) / 2,
/// held at q0 + v0 T / 2 from t = T on. Its deceleration, v0 pi sin(pi t / T) / (2 T), is at
/// most `max_deceleration` for T = pi |v0| / (2 a_max), and starts and ends at zero: no step in
/// the torque the cascade asks for. The stop takes 57 % longer than a constant deceleration
/// would, in exchange for no jerk spikes at either end. Pure arithmetic: real-time safe.
class BrakingProfile {
 public:
  BrakingProfile() = default;
  /// From (position, velocity) at `time`; max_deceleration > 0 [rad/s^2].
  BrakingProfile(double time, double position, double velocity, double max_deceleration);

  TrajectorySample sample(double time) const noexcept;
  /// T [s]: from the start to rest (0 if it started at rest).
  double duration() const noexcept { return duration_; }
  /// Where it comes to rest [rad].
  double rest_position() const noexcept { return q0_ + 0.5 * v0_ * duration_; }

 private:
  double t0_ = 0.0, q0_ = 0.0, v0_ = 0.0, duration_ = 0.0;
};

}  // namespace seactl
