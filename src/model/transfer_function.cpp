#include "seactl/model/transfer_function.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace seactl {

Polynomial poly_multiply(const Polynomial& a, const Polynomial& b) {
  if (a.empty() || b.empty()) return {};
  Polynomial out(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) out[i + j] += a[i] * b[j];
  }
  return out;
}

Polynomial poly_add(const Polynomial& a, const Polynomial& b) {
  const std::size_t n = std::max(a.size(), b.size());
  Polynomial out(n, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) out[n - a.size() + i] += a[i];
  for (std::size_t i = 0; i < b.size(); ++i) out[n - b.size() + i] += b[i];
  return out;
}

Polynomial poly_scale(const Polynomial& a, double k) {
  Polynomial out = a;
  for (double& c : out) c *= k;
  return out;
}

std::complex<double> poly_eval(const Polynomial& p, std::complex<double> x) {
  std::complex<double> acc = 0.0;
  for (double c : p) acc = acc * x + c;
  return acc;
}

std::vector<std::complex<double>> poly_roots(const Polynomial& p) {
  std::size_t first = 0;
  while (first < p.size() && p[first] == 0.0) ++first;
  if (first == p.size()) throw std::invalid_argument("poly_roots: zero polynomial");
  const auto n = static_cast<Eigen::Index>(p.size() - first - 1);
  if (n == 0) return {};
  // Substitute s = sigma s' so the coefficients of the monic polynomial in s' are balanced
  // (sigma^n = |p_n / p_0|, the geometric mean of the root magnitudes): the SRPAR polynomials
  // span twenty decades otherwise.
  std::size_t last = p.size() - 1;
  while (p[last] == 0.0) --last;
  const double sigma = std::pow(std::abs(p[last] / p[first]),
                                1.0 / static_cast<double>(last - first == 0 ? 1 : last - first));
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    // coefficient of s'^(n-1-j) divided by the leading one: p_{j+1} sigma^{-(j+1)} / p_0
    c(0, j) = -p[first + 1 + static_cast<std::size_t>(j)] / p[first] /
              std::pow(sigma, static_cast<double>(j + 1));
  }
  for (Eigen::Index i = 1; i < n; ++i) c(i, i - 1) = 1.0;
  const Eigen::EigenSolver<Eigen::MatrixXd> es(c, false);
  std::vector<std::complex<double>> out(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    out[static_cast<std::size_t>(i)] = sigma * es.eigenvalues()(i);
  }
  return out;
}

std::complex<double> TransferFunction::sampled_zoh_response(double w, double t,
                                                            int alias_terms) const {
  const double ws = 2.0 * std::numbers::pi / t;
  std::complex<double> sum = 0.0;
  const auto term = [&](int k) {
    const std::complex<double> s(0.0, w + ws * k);
    return eval(s) * (1.0 - std::exp(-s * t)) / s;
  };
  // Pairs (k, -k) from the outside in, so the small aliases are added first.
  for (int k = alias_terms; k >= 1; --k) sum += term(k) + term(-k);
  sum += term(0);
  return sum / t;
}

std::complex<double> TransferFunction::zoh_response_by_residues(double w, double t) const {
  Polynomial d = den, n = num;
  while (!d.empty() && d.front() == 0.0) d.erase(d.begin());
  while (n.size() > 1 && n.front() == 0.0) n.erase(n.begin());
  if (d.empty() || n.size() > d.size()) {
    throw std::invalid_argument("zoh_response_by_residues: improper transfer function");
  }
  double direct = 0.0;
  if (n.size() == d.size()) {  // split off the direct term: n = direct * d + remainder
    direct = n.front() / d.front();
    for (std::size_t i = 0; i < d.size(); ++i) n[i] -= direct * d[i];
    n.erase(n.begin());
  }
  // d'(s)
  Polynomial dd;
  for (std::size_t i = 0; i + 1 < d.size(); ++i) {
    dd.push_back(d[i] * static_cast<double>(d.size() - 1 - i));
  }
  const std::complex<double> z = std::exp(std::complex<double>(0.0, w * t));
  std::complex<double> sum = direct;
  for (const std::complex<double>& p : poly_roots(d)) {
    const std::complex<double> r = poly_eval(n, p) / poly_eval(dd, p);
    if (std::abs(p * t) < 1e-12) {
      sum += r * t / (z - 1.0);
    } else {
      const std::complex<double> e = std::exp(p * t);
      sum += r * (e - 1.0) / (p * (z - e));
    }
  }
  return sum;
}

}  // namespace seactl
