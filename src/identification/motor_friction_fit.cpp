#include "seactl/identification/motor_friction_fit.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "seactl/identification/normal_equations.h"
#include "seactl/identification/state_variable_filter.h"

namespace seactl::identification {
namespace {

constexpr double kSettle = 0.3;  ///< [s]: F's start-up, and its memory of a standstill

using Stats = NormalEquations<3>;

/// The least squares of `s`; false if it cannot tell the three apart.
bool solve(const Stats& s, Eigen::Vector3d& p, double& residual) {
  if (s.n < 10.0) return false;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(s.xx);
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-12)) return false;
  p = ldlt.solve(s.xy);
  residual = s.residual(p);
  return true;
}

}  // namespace

MotorFrictionFit fit_motor_friction(std::span<const double> tau, std::span<const double> v,
                                    std::span<const double> theta, std::span<const double> q,
                                    const MotorFrictionFitOptions& o) {
  if (!(o.sample_time > 0.0) || !(o.link_inertia > 0.0) || !(o.filter_cutoff > 0.0) ||
      2.0 * std::numbers::pi * o.filter_cutoff * o.sample_time > 0.2 ||
      !(o.moving_velocity > 0.0) || o.segments < 3) {
    throw std::invalid_argument(
        "fit_motor_friction: T_s, J_l, the filter's cutoff and the moving velocity must be "
        "positive (the cutoff well below Nyquist), at least 3 segments");
  }
  const std::size_t n = tau.size();
  if (v.size() != n || theta.size() != n || q.size() != n || n < 2) {
    throw std::invalid_argument(
        "fit_motor_friction: the torque, velocity and angle records differ in length");
  }
  const double ts = o.sample_time, w = 2.0 * std::numbers::pi * o.filter_cutoff;
  const auto settle = static_cast<std::size_t>(std::ceil(kSettle / ts));
  const auto m = static_cast<std::size_t>(o.segments);
  const std::size_t per_segment = std::max<std::size_t>(1, n / m);
  std::vector<Stats> stats(m);
  StateVariableFilter ft{tau[0], 0.0, 0.0, tau[0], 0.0}, fm{theta[0], 0.0, 0.0, theta[0], 0.0},
      fl{q[0], 0.0, 0.0, q[0], 0.0}, fs;
  std::size_t moving_for = 0, rows = 0;
  for (std::size_t k = 0; k < n; ++k) {
    // The torque at sample k: the mean of the one applied before it and the one after.
    const double tau_k = k + 1 < n ? 0.5 * (tau[k] + tau[k + 1]) : tau[k];
    const bool moving = std::abs(v[k]) > o.moving_velocity;
    moving_for = moving ? moving_for + 1 : 0;
    ft.step(tau_k, w, ts);
    fm.step(theta[k], w, ts);
    fl.step(q[k], w, ts);
    fs.step(moving ? std::copysign(1.0, v[k]) : 0.0, w, ts);
    if (k < settle || moving_for < settle) continue;
    const double y = ft.y_at - o.link_inertia * fl.ddy;
    const Eigen::Vector3d x(fm.ddy, fm.dy_at, fs.y_at);
    Stats& s = stats[std::min(m - 1, k / per_segment)];
    s.add(x, y);
    ++rows;
  }
  if (static_cast<double>(rows) * ts < 1.0) {
    throw std::invalid_argument("fit_motor_friction: the motor moved for " +
                                std::to_string(static_cast<double>(rows) * ts) +
                                " s in all (at least 1 s above the moving velocity needed)");
  }
  const auto fit_without = [&](std::size_t excluded, Eigen::Vector3d& p, double& residual,
                               double& yy) {
    Stats total;
    for (std::size_t i = 0; i < m; ++i) {
      if (i != excluded) total += stats[i];
    }
    yy = total.yy;
    return solve(total, p, residual);
  };
  Eigen::Vector3d all;
  double residual = 0.0, yy = 0.0;
  if (!fit_without(m, all, residual, yy)) {
    throw std::invalid_argument(
        "fit_motor_friction: the motion cannot tell the inertia, the viscous and the Coulomb "
        "friction apart (one speed, no acceleration?)");
  }
  // Delete-one-segment jackknife over the segments that hold rows.
  std::vector<Eigen::Vector3d> leave;
  for (std::size_t i = 0; i < m; ++i) {
    Eigen::Vector3d p;
    double r = 0.0, y2 = 0.0;
    if (stats[i].n > 0.0 && fit_without(i, p, r, y2)) leave.push_back(p);
  }
  const auto g = static_cast<double>(leave.size());
  Eigen::Vector3d ci = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  if (leave.size() >= 3) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : leave) mean += p;
    mean /= g;
    Eigen::Vector3d ss = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : leave) ss += (p - mean).cwiseAbs2();
    ci = student_t975(static_cast<int>(leave.size()) - 1) * ((g - 1.0) / g * ss).cwiseSqrt();
  }
  MotorFrictionFit f;
  f.inertia = {all(0), ci(0)};
  f.viscous = {all(1), ci(1)};
  f.coulomb = {all(2), ci(2)};
  f.residual_share = yy > 0.0 ? std::sqrt(residual / yy) : 1.0;
  f.rows = rows;
  return f;
}

}  // namespace seactl::identification
