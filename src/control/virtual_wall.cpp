#include "seactl/control/virtual_wall.h"

namespace seactl {

double VirtualWall::penetration(double angle, double& side) const noexcept {
  side = 0.0;
  if (!active()) return 0.0;
  const double d_upper = angle - (p_.upper - p_.margin);
  const double d_lower = (p_.lower + p_.margin) - angle;
  if (d_upper > 0.0) {
    side = 1.0;
    return d_upper;
  }
  if (d_lower > 0.0) {
    side = -1.0;
    return d_lower;
  }
  return 0.0;
}

double VirtualWall::torque(double angle) const noexcept {
  double side = 0.0;
  const double d = penetration(angle, side);
  if (side == 0.0) return 0.0;
  const double m = p_.margin, k = p_.stiffness;
  // Within the margin: the integral of k(s) = K_w s / m from 0 to d; past the edge, the edge's
  // torque plus the edge's stiffness times the excess (value and slope continuous at d = m).
  const double magnitude = d <= m ? 0.5 * k * d * d / m : k * (0.5 * m + (d - m));
  return -side * magnitude;
}

double VirtualWall::stiffness_at(double angle) const noexcept {
  double side = 0.0;
  const double d = penetration(angle, side);
  if (side == 0.0) return 0.0;
  return d <= p_.margin ? p_.stiffness * d / p_.margin : p_.stiffness;
}

}  // namespace seactl
