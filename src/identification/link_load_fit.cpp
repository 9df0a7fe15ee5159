#include "seactl/identification/link_load_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "seactl/identification/normal_equations.h"
#include "seactl/identification/state_variable_filter.h"

namespace seactl::identification {
namespace {

using Svf = StateVariableFilter;

constexpr double kSettle = 0.3;  ///< [s] of filter start-up left out (six of F's 5 Hz periods / 4)

/// The sufficient statistics of one segment's least squares
///   F[q''] = [k F[dz_b], F[(theta - q)' outside the gap]] [1 / J_l, h / J_l]^T.
/// The error is taken on the link's acceleration, the side that does not depend on the gap:
/// taken on the torque side, a gap wider than any deflection made the torque zero and fitted it
/// exactly with J_l = 0.
using Stats = NormalEquations<2>;

struct Solution {
  double inertia = 0.0, damping = 0.0, residual = std::numeric_limits<double>::infinity();
  double yy = 0.0, n = 0.0;
};

Solution solve(const Stats& s) {
  Solution r;
  if (s.n < 3.0 || std::abs(s.xx.determinant()) <= 1e-12 * s.xx.squaredNorm()) return r;
  const Eigen::Vector2d p = s.xx.ldlt().solve(s.xy);
  if (!(p(0) > 0.0)) return r;  // no positive inertia explains it
  r.inertia = 1.0 / p(0);
  r.damping = p(1) / p(0);
  // The residual's sum of squares: y'y - 2 p'X'y + p'X'X p.
  r.residual = s.residual(p);
  r.yy = s.yy;
  r.n = s.n;
  return r;
}

}  // namespace

LinkLoadFit fit_link_load(std::span<const double> theta, std::span<const double> q,
                          const LinkLoadFitOptions& o) {
  if (!(o.sample_time > 0.0) || !(o.spring_stiffness > 0.0) || !(o.filter_cutoff > 0.0) ||
      2.0 * std::numbers::pi * o.filter_cutoff * o.sample_time > 0.2 || !(o.backlash_max >= 0.0) ||
      o.backlash_steps < 1 || o.segments < 3) {
    throw std::invalid_argument(
        "fit_link_load: T_s, k and the filter's cutoff must be positive (the cutoff well below "
        "Nyquist), the backlash grid non-negative with at least one step, at least 3 segments");
  }
  if (theta.size() != q.size()) {
    throw std::invalid_argument("fit_link_load: the motor and link records differ in length");
  }
  const double ts = o.sample_time;
  const auto settle = static_cast<std::size_t>(std::ceil(kSettle / ts));
  const std::size_t n = theta.size();
  const auto m = static_cast<std::size_t>(o.segments);
  if (n <= settle || static_cast<double>(n - settle) * ts < 0.5 * static_cast<double>(m)) {
    throw std::invalid_argument("fit_link_load: the record must hold at least " +
                                std::to_string(0.5 * static_cast<double>(m) + kSettle) +
                                " s (0.5 s a segment after the filters settle)");
  }
  const double w = 2.0 * std::numbers::pi * o.filter_cutoff;
  const std::size_t per_segment = (n - settle) / m;
  const auto segment_of = [&](std::size_t k) {
    return std::min(m - 1, (k - settle) / per_segment);
  };

  // F[q''] does not depend on the gap: once.
  std::vector<double> phi1(n, 0.0);
  {
    Svf f{q[0], 0.0, 0.0, q[0], 0.0};
    for (std::size_t k = 0; k < n; ++k) {
      f.step(q[k], w, ts);
      phi1[k] = f.ddy;
    }
  }
  double excitation = 0.0;
  for (std::size_t k = settle; k < n; ++k) excitation += phi1[k] * phi1[k];
  excitation = std::sqrt(excitation / static_cast<double>(n - settle));
  if (excitation < 0.1) {
    throw std::invalid_argument(
        "fit_link_load: the motion barely accelerates the link (RMS filtered q'' " +
        std::to_string(excitation) +
        " rad/s^2, at least 0.1 needed): J_l cannot be told from "
        "noise");
  }

  // Per gap width, per segment: the least squares' statistics.
  const int nb = o.backlash_steps + 1;
  std::vector<std::vector<Stats>> stats(static_cast<std::size_t>(nb), std::vector<Stats>(m));
  std::vector<double> widths(static_cast<std::size_t>(nb));
  for (int ib = 0; ib < nb; ++ib) {
    const double b = o.backlash_max * ib / o.backlash_steps, half = 0.5 * b;
    widths[static_cast<std::size_t>(ib)] = b;
    // The deflection's rate outside the gap is the dead zone's own derivative, dz_b(d)' =
    // d' (0 inside): F[dz_b]' is the damping's regressor, from the same filter. Differenced
    // from the quantized encoders and then filtered, its noise biased h 10 % low (the
    // regressor's noise attenuates its coefficient); J_l was the same.
    Svf fz;
    for (std::size_t k = 0; k < n; ++k) {
      const double d = theta[k] - q[k];
      const double dz = d > half ? d - half : (d < -half ? d + half : 0.0);
      fz.step(dz, w, ts);
      if (k < settle) continue;
      Stats& s = stats[static_cast<std::size_t>(ib)][segment_of(k)];
      const Eigen::Vector2d x(o.spring_stiffness * fz.y_at, fz.dy_at);
      s.add(x, phi1[k]);
    }
  }
  // The best gap over the segments in `use`, and its fit.
  struct Best {
    Solution s;
    double backlash = 0.0;
  };
  const auto best_over = [&](std::size_t excluded) {
    Best best;
    for (int ib = 0; ib < nb; ++ib) {
      Stats total;
      for (std::size_t i = 0; i < m; ++i) {
        if (i != excluded) total += stats[static_cast<std::size_t>(ib)][i];
      }
      const Solution s = solve(total);
      if (s.residual < best.s.residual) best = {s, widths[static_cast<std::size_t>(ib)]};
    }
    return best;
  };
  const Best all = best_over(m);  // m: none excluded
  if (!std::isfinite(all.s.residual)) {
    throw std::invalid_argument("fit_link_load: the regression is singular (no motion?)");
  }
  // Delete-one-segment jackknife: var = (M - 1) / M sum (x_i - mean)^2.
  std::vector<Best> leave(m);
  for (std::size_t i = 0; i < m; ++i) leave[i] = best_over(i);
  const auto interval = [&](auto value_of) {
    double mean = 0.0;
    for (const Best& b : leave) mean += value_of(b);
    mean /= static_cast<double>(m);
    double ss = 0.0;
    for (const Best& b : leave) ss += (value_of(b) - mean) * (value_of(b) - mean);
    const double se = std::sqrt(static_cast<double>(m - 1) / static_cast<double>(m) * ss);
    return student_t975(static_cast<int>(m) - 1) * se;
  };
  LinkLoadFit r;
  r.inertia = {all.s.inertia, interval([](const Best& b) { return b.s.inertia; })};
  r.damping = {all.s.damping, interval([](const Best& b) { return b.s.damping; })};
  // The gap is known to its grid's step at best: half a step joins its interval (every
  // segment left out picked the same grid point on the simulated joint: a spread of 0).
  const double half_step = 0.5 * o.backlash_max / o.backlash_steps;
  r.backlash = {all.backlash,
                std::hypot(interval([](const Best& b) { return b.backlash; }), half_step)};
  r.residual_share = all.s.yy > 0.0 ? std::sqrt(all.s.residual / all.s.yy) : 1.0;
  r.excitation = excitation;
  return r;
}

}  // namespace seactl::identification
