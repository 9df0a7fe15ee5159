#pragma once

#include "seactl/model/trapezoid_trajectory.h"

namespace seactl {

/// A point-to-point move from q0 to q1 on the minimum-jerk profile (Flash and Hogan 1985),
///   q(t) = q0 + (q1 - q0) s(u),  s(u) = 10 u^3 - 15 u^4 + 6 u^5,  u = t / T,
/// at rest with zero acceleration at both ends. Its peak speed is 1.875 |d| / T and its peak
/// acceleration 10 / sqrt(3) |d| / T^2 (at u = 1/2 -+ sqrt(3)/6), so the shortest T within a
/// speed bound v and an acceleration bound a is max(1.875 |d| / v, sqrt(5.7735 |d| / a)).
/// The rotary joint's approach from where its link is at the start to its trajectory's first
/// waypoint. Pure arithmetic: real-time safe.
class MinimumJerkMove {
 public:
  MinimumJerkMove() = default;
  /// From q0 at `start` to q1 in the shortest time within the bounds (> 0); 0 s if q0 == q1.
  MinimumJerkMove(double start, double q0, double q1, double max_velocity, double max_acceleration);

  TrajectorySample sample(double time) const noexcept;
  double duration() const noexcept { return duration_; }
  double end_time() const noexcept { return start_ + duration_; }

  /// The shortest duration for a distance within the bounds [s].
  static double shortest_duration(double distance, double max_velocity,
                                  double max_acceleration) noexcept;

 private:
  double start_ = 0.0, q0_ = 0.0, d_ = 0.0, duration_ = 0.0;
};

}  // namespace seactl
