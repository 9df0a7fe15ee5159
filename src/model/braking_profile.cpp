#include "seactl/model/braking_profile.h"

#include <cmath>
#include <numbers>

namespace seactl {

BrakingProfile::BrakingProfile(double time, double position, double velocity,
                               double max_deceleration)
    : t0_(time),
      q0_(position),
      v0_(velocity),
      duration_(max_deceleration > 0.0
                    ? 0.5 * std::numbers::pi * std::abs(velocity) / max_deceleration
                    : 0.0) {}

TrajectorySample BrakingProfile::sample(double time) const noexcept {
  const double tau = time - t0_;
  if (tau >= duration_) return {rest_position(), 0.0, 0.0};
  if (tau <= 0.0) return {q0_, v0_, 0.0};
  const double w = std::numbers::pi / duration_;
  return {q0_ + 0.5 * v0_ * (tau + std::sin(w * tau) / w), 0.5 * v0_ * (1.0 + std::cos(w * tau)),
          -0.5 * v0_ * w * std::sin(w * tau)};
}

}  // namespace seactl
