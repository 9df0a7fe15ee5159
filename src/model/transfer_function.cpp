#include "seactl/model/transfer_function.h"

#include <algorithm>
#include <numbers>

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

}  // namespace seactl
