#include "seactl/model/minimum_jerk_move.h"

#include <algorithm>
#include <cmath>

namespace seactl {
namespace {
constexpr double kPeakRate = 1.875;                // max s'(u) = s'(1/2)
constexpr double kPeakAcceleration = 5.773502692;  // max |s''(u)| = 10 / sqrt(3)
}  // namespace

double MinimumJerkMove::shortest_duration(double distance, double max_velocity,
                                          double max_acceleration) noexcept {
  const double d = std::abs(distance);
  if (d == 0.0 || !(max_velocity > 0.0) || !(max_acceleration > 0.0)) return 0.0;
  return std::max(kPeakRate * d / max_velocity,
                  std::sqrt(kPeakAcceleration * d / max_acceleration));
}

MinimumJerkMove::MinimumJerkMove(double start, double q0, double q1, double max_velocity,
                                 double max_acceleration)
    : start_(start),
      q0_(q0),
      d_(q1 - q0),
      duration_(shortest_duration(q1 - q0, max_velocity, max_acceleration)) {}

TrajectorySample MinimumJerkMove::sample(double time) const noexcept {
  const double tau = time - start_;
  if (tau >= duration_) return {q0_ + d_, 0.0, 0.0};
  if (tau <= 0.0) return {q0_, 0.0, 0.0};
  const double u = tau / duration_, u2 = u * u;
  const double s = u2 * u * (10.0 + u * (-15.0 + 6.0 * u));
  const double ds = 30.0 * u2 * (1.0 - u) * (1.0 - u);        // s'(u)
  const double dds = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u);  // s''(u)
  return {q0_ + d_ * s, d_ * ds / duration_, d_ * dds / (duration_ * duration_)};
}

}  // namespace seactl
