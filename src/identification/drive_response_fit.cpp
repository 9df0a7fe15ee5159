#include "seactl/identification/drive_response_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace seactl::identification {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// The 97.5 % point of the normal distribution: a 95 % two-sided interval.
constexpr double kZ95 = 1.959963985;

using Params = Eigen::Vector4d;  // K, tau [s], f_n [Hz], zeta

DriveResponseModel model_of(const Params& p) { return {p[0], p[1], p[2], p[3]}; }

Eigen::VectorXd residuals(const Params& p, const std::vector<LineResponse>& lines,
                          const std::vector<double>& weight) {
  const DriveResponseModel m = model_of(p);
  Eigen::VectorXd r(2 * static_cast<Eigen::Index>(lines.size()));
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::complex<double> e = (m.response(lines[i].frequency) - lines[i].response) * weight[i];
    r[2 * static_cast<Eigen::Index>(i)] = e.real();
    r[2 * static_cast<Eigen::Index>(i) + 1] = e.imag();
  }
  return r;
}

Eigen::MatrixXd jacobian(const Params& p, const std::vector<LineResponse>& lines,
                         const std::vector<double>& weight) {
  const Eigen::VectorXd r0 = residuals(p, lines, weight);
  Eigen::MatrixXd j(r0.size(), 4);
  for (int k = 0; k < 4; ++k) {
    Params q = p;
    const double h = 1e-7 * std::max(std::abs(p[k]), k == 1 ? 1e-4 : 1e-3);
    q[k] += h;
    j.col(k) = (residuals(q, lines, weight) - r0) / h;
  }
  return j;
}

bool valid(const Params& p) { return p[0] > 0.0 && p[1] >= 0.0 && p[2] > 0.0 && p[3] > 0.0; }

/// Levenberg-Marquardt from `p`: the parameters at the least cost found, and that cost.
Params minimise(Params p, const std::vector<LineResponse>& lines, const std::vector<double>& w,
                double& cost, bool& converged) {
  double lambda = 1e-3;
  cost = residuals(p, lines, w).squaredNorm();
  converged = false;
  for (int it = 0; it < 500; ++it) {
    const Eigen::MatrixXd j = jacobian(p, lines, w);
    const Eigen::VectorXd r = residuals(p, lines, w);
    const Eigen::Matrix4d jtj = j.transpose() * j;
    const Eigen::Vector4d g = j.transpose() * r;
    bool stepped = false;
    for (int tries = 0; tries < 20 && !stepped; ++tries) {
      Eigen::Matrix4d a = jtj;
      a.diagonal() += lambda * jtj.diagonal().cwiseMax(1e-12);
      const Params q = p - Eigen::Vector4d(a.ldlt().solve(g));
      const double c = valid(q) ? residuals(q, lines, w).squaredNorm() : HUGE_VAL;
      if (c < cost) {
        const double gain = cost - c;
        p = q;
        cost = c;
        lambda = std::max(lambda / 3.0, 1e-12);
        stepped = true;
        if (gain < 1e-12 * (1.0 + cost)) converged = true;
      } else {
        lambda *= 4.0;
      }
    }
    if (!stepped || converged) {
      converged = true;
      break;
    }
  }
  return p;
}

}  // namespace

std::complex<double> DriveResponseModel::response(double f) const {
  const std::complex<double> s(0.0, kTwoPi * f);
  const double wn = kTwoPi * natural_frequency;
  return gain * std::exp(-s * delay) * (wn * wn) / (s * s + 2.0 * damping * wn * s + wn * wn);
}

double DriveResponseModel::bandwidth() const {
  // The first crossing of K / sqrt(2), scanned on a log grid from 0.01 w_n, then bisected.
  const double target = gain / std::sqrt(2.0);
  double lo = 0.01 * natural_frequency;
  for (double f = lo; f < 100.0 * natural_frequency; f *= 1.01) {
    if (std::abs(response(f)) < target) {
      double a = lo, b = f;
      for (int i = 0; i < 60; ++i) {
        const double m = 0.5 * (a + b);
        (std::abs(response(m)) < target ? b : a) = m;
      }
      return 0.5 * (a + b);
    }
    lo = f;
  }
  return 100.0 * natural_frequency;
}

double DriveResponseModel::equivalent_delay() const {
  return delay + 2.0 * damping / (kTwoPi * natural_frequency);
}

DriveResponseFit fit_drive_response(const std::vector<LineResponse>& lines,
                                    double structure_error) {
  if (lines.size() < 4) throw std::invalid_argument("fit_drive_response: needs 4 lines or more");
  std::vector<double> w(lines.size());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const double s =
        std::hypot(lines[i].standard_error, structure_error * std::abs(lines[i].response));
    w[i] = 1.0 / std::max(s, 1e-12);
  }
  // Starts: K from the lowest line, the equivalent delay from the phase slope of the lowest
  // lines (small phases, no wrap), split between tau and the lag for each guess of f_n.
  const double k0 = std::abs(lines.front().response);
  const std::size_t n_low = std::max<std::size_t>(2, lines.size() / 4);
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < n_low; ++i) {
    const double om = kTwoPi * lines[i].frequency;
    num += -std::arg(lines[i].response) * om;
    den += om * om;
  }
  const double slope = std::max(num / den, 0.0);  // [s]
  const double f_top = lines.back().frequency;
  DriveResponseFit best;
  double best_cost = HUGE_VAL;
  for (const double fn : {0.5 * f_top, f_top, 2.0 * f_top, 4.0 * f_top, 8.0 * f_top}) {
    for (const double zeta : {0.4, 0.7, 1.0}) {
      Params p(k0, std::max(0.0, slope - 2.0 * zeta / (kTwoPi * fn)), fn, zeta);
      double cost = 0.0;
      bool converged = false;
      p = minimise(p, lines, w, cost, converged);
      if (cost < best_cost) {
        best_cost = cost;
        best.model = model_of(p);
        best.converged = converged;
      }
    }
  }
  // The covariance (J' J)^-1, scaled by the reduced chi-square where the fit is worse than the
  // weights say; derived quantities by the delta method.
  const Params p(best.model.gain, best.model.delay, best.model.natural_frequency,
                 best.model.damping);
  const Eigen::MatrixXd j = jacobian(p, lines, w);
  const double dof = static_cast<double>(2 * lines.size()) - 4.0;
  const double chi2 = best_cost / std::max(dof, 1.0);
  const Eigen::Matrix4d cov = (j.transpose() * j).inverse() * std::max(1.0, chi2);
  const auto ci = [&cov](int k) { return kZ95 * std::sqrt(std::max(cov(k, k), 0.0)); };
  best.gain = {p[0], ci(0)};
  best.delay = {p[1], ci(1)};
  best.natural_frequency = {p[2], ci(2)};
  best.damping = {p[3], ci(3)};
  const auto derived = [&](auto f) {
    Eigen::Vector4d g;
    const double v = f(model_of(p));
    for (int k = 0; k < 4; ++k) {
      Params q = p;
      const double h = 1e-6 * std::max(std::abs(p[k]), k == 1 ? 1e-4 : 1e-3);
      q[k] += h;
      g[k] = (f(model_of(q)) - v) / h;
    }
    return Estimate{v, kZ95 * std::sqrt(std::max(double(g.transpose() * cov * g), 0.0))};
  };
  best.bandwidth = derived([](const DriveResponseModel& m) { return m.bandwidth(); });
  best.equivalent_delay = derived([](const DriveResponseModel& m) { return m.equivalent_delay(); });
  double ss = 0.0;
  for (const LineResponse& l : lines) {
    const double e = std::abs(best.model.response(l.frequency) - l.response) / std::abs(l.response);
    ss += e * e;
    best.max_relative_error = std::max(best.max_relative_error, e);
  }
  best.rms_relative_error = std::sqrt(ss / static_cast<double>(lines.size()));
  return best;
}

}  // namespace seactl::identification
