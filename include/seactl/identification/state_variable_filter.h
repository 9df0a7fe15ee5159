#pragma once

#include <algorithm>
#include <array>

namespace seactl::identification {

/// The identifications' state-variable filter F(s) = w^2 / (s^2 + 2 zeta w s + w^2), zeta 0.7:
/// semi-implicit Euler of y'' = w^2 (u - y) - 2 zeta w y' (as LinkInertiaEstimator's filter),
/// with the output, its derivative and its second derivative at one instant, sample k: y_k,
/// (dy_k + dy_k+1) / 2 and ddy_k (dy is the backward difference of y, half a sample behind it;
/// ddy_k the forward difference of dy). Taken as the filter's state after the update instead,
/// the link fit's spring torque led the acceleration by a sample, which it read as k T_s =
/// 0.74 N m s/rad less damping (h 7.15 for 7.89).
struct StateVariableFilter {
  static constexpr double kZeta = 0.7;
  double y = 0.0, dy = 0.0, ddy = 0.0;
  double y_at = 0.0, dy_at = 0.0;  ///< y and y' at sample k (ddy is y'' there)
  void step(double u, double w, double ts) {
    ddy = w * w * (u - y) - 2.0 * kZeta * w * dy;
    y_at = y;
    dy_at = dy + 0.5 * ts * ddy;
    dy += ts * ddy;
    y += ts * dy;
  }
};

/// The two-sided 97.5 % quantile of Student's t with `dof` degrees of freedom (dof >= 1).
inline double student_t975(int dof) {
  static constexpr std::array<double, 10> kT = {12.706, 4.303, 3.182, 2.776, 2.571,
                                                2.447,  2.365, 2.306, 2.262, 2.228};
  if (dof <= 10) return kT[static_cast<std::size_t>(std::max(1, dof) - 1)];
  return 1.96 + 2.4 / dof;  // within 0.5 % of the table above 10
}

}  // namespace seactl::identification
