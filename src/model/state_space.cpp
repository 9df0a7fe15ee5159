#include "seactl/model/state_space.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

#include "seactl/model/linear_discretization.h"

namespace seactl {

namespace {

bool all_finite(const Polynomial& p) {
  for (double v : p) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

/// Steps of a balancing factor (each a factor 4 on the column norm): a double's exponent spans
/// 2^-1074 .. 2^1024, so a finite norm is balanced within 1100; more means it is not finite.
constexpr int kMaxBalanceSteps = 1100;

}  // namespace

StateSpace realize(const TransferFunction& tf) {
  if (!all_finite(tf.den) || !all_finite(tf.num)) {
    throw std::invalid_argument("realize: a coefficient is not finite");
  }
  Polynomial den = tf.den, num = tf.num;
  while (!den.empty() && den.front() == 0.0) den.erase(den.begin());
  while (!num.empty() && num.front() == 0.0 && num.size() > 1) num.erase(num.begin());
  if (den.empty()) throw std::invalid_argument("realize: zero denominator");
  const auto n = static_cast<Eigen::Index>(den.size() - 1);
  if (static_cast<Eigen::Index>(num.size()) - 1 > n) {
    throw std::invalid_argument("realize: transfer function is not proper");
  }
  const double lead = den.front();
  // Monic denominator s^n + a1 s^{n-1} + ... + an; numerator padded to n+1 coefficients.
  Eigen::VectorXd a(n), bnum = Eigen::VectorXd::Zero(n + 1);
  for (Eigen::Index i = 0; i < n; ++i) a(i) = den[static_cast<std::size_t>(i + 1)] / lead;
  for (std::size_t i = 0; i < num.size(); ++i) {
    bnum(static_cast<Eigen::Index>(n + 1 - num.size() + i)) = num[i] / lead;
  }
  if (!a.allFinite() || !bnum.allFinite()) {
    throw std::invalid_argument(
        "realize: the coefficients divided by the leading denominator coefficient overflow");
  }
  StateSpace ss;
  ss.d = bnum(0);
  ss.a = Eigen::MatrixXd::Zero(n, n);
  ss.b = Eigen::VectorXd::Zero(n);
  ss.c = Eigen::RowVectorXd::Zero(n);
  if (n == 0) return ss;
  // Controllable canonical form: x1' = -a1 x1 - ... - an xn + u, x_{i+1}' = x_i.
  ss.a.row(0) = -a.transpose();
  for (Eigen::Index i = 1; i < n; ++i) ss.a(i, i - 1) = 1.0;
  ss.b(0) = 1.0;
  for (Eigen::Index i = 0; i < n; ++i) ss.c(i) = bnum(i + 1) - bnum(0) * a(i);
  if (!ss.c.allFinite()) throw std::invalid_argument("realize: the output row overflows");
  // Osborne balancing with powers of two: T = diag(t), A <- T^-1 A T, B <- T^-1 B, C <- C T.
  Eigen::VectorXd t = Eigen::VectorXd::Ones(n);
  for (int sweep = 0; sweep < 200; ++sweep) {
    bool done = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      double r = 0.0, c = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j == i) continue;
        r += std::abs(ss.a(i, j));
        c += std::abs(ss.a(j, i));
      }
      if (r == 0.0 || c == 0.0) continue;
      // A norm that overflowed (entries near 1e308) has no balancing factor: with g2 = inf the
      // loop below never ended (issue 22).
      if (!std::isfinite(r) || !std::isfinite(c) || !std::isfinite(r * 2.0)) {
        throw std::invalid_argument(
            "realize: the companion matrix overflows (a coefficient "
            "of the denominator is too large for double precision)");
      }
      double f = 1.0;
      const double g = r / 2.0;
      double cc = c;
      int steps = 0;
      while (cc < g && steps++ < kMaxBalanceSteps) {
        f *= 2.0;
        cc *= 4.0;
      }
      const double g2 = r * 2.0;
      while (cc >= g2 && steps++ < kMaxBalanceSteps) {
        f /= 2.0;
        cc /= 4.0;
      }
      if (steps > kMaxBalanceSteps || !std::isfinite(cc) || !std::isfinite(f) || f == 0.0) {
        throw std::invalid_argument(
            "realize: the companion matrix cannot be balanced in double "
            "precision (its coefficients span too many decades)");
      }
      if ((c * f * f + r) / f < 0.95 * (c + r)) {
        done = false;
        // Scale state i by f: column i times f, row i divided by f.
        ss.a.col(i) *= f;
        ss.a.row(i) /= f;
        ss.b(i) /= f;
        ss.c(i) *= f;
        t(i) *= f;
      }
    }
    if (done) break;
  }
  if (!ss.a.allFinite() || !ss.b.allFinite() || !ss.c.allFinite()) {
    throw std::invalid_argument("realize: the balanced realization overflows");
  }
  return ss;
}

StateSpace c2d_zoh(const StateSpace& cont, double ts) {
  StateSpace d;
  const DiscreteLinearSystem z = zoh_discretize(cont.a, Eigen::MatrixXd(cont.b), ts);
  d.a = z.ad;
  d.b = z.bd.col(0);
  d.c = cont.c;
  d.d = cont.d;
  return d;
}

std::complex<double> discrete_response(const StateSpace& d, double w, double ts) {
  const auto n = d.a.rows();
  const std::complex<double> z = std::exp(std::complex<double>(0.0, w * ts));
  const Eigen::MatrixXcd m =
      z * Eigen::MatrixXcd::Identity(n, n) - d.a.cast<std::complex<double>>();
  const Eigen::VectorXcd x = m.partialPivLu().solve(d.b.cast<std::complex<double>>());
  return (d.c.cast<std::complex<double>>() * x)(0) + d.d;
}

}  // namespace seactl
