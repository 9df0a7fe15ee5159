#pragma once

#include <complex>
#include <vector>

namespace seactl {

/// A real polynomial, coefficients from the highest power down (MATLAB order).
using Polynomial = std::vector<double>;

Polynomial poly_multiply(const Polynomial& a, const Polynomial& b);
Polynomial poly_add(const Polynomial& a, const Polynomial& b);
Polynomial poly_scale(const Polynomial& a, double k);
std::complex<double> poly_eval(const Polynomial& p, std::complex<double> x);
/// Roots of p (eigenvalues of its companion matrix); leading zeros are dropped.
std::vector<std::complex<double>> poly_roots(const Polynomial& p);

/// A continuous-time SISO transfer function num(s)/den(s).
struct TransferFunction {
  Polynomial num;
  Polynomial den;

  std::complex<double> eval(std::complex<double> s) const {
    return poly_eval(num, s) / poly_eval(den, s);
  }

  /// Frequency response at w [rad/s] of the sampled-data loop the rig has: the input held by a
  /// zero-order hold of period T, the output sampled at the same instants. Exact by the
  /// aliasing sum  Y/U (e^{jwT}) = (1/T) sum_k G(j w_k) H0(j w_k),  w_k = w + 2 pi k / T,
  /// H0(s) = (1 - e^{-sT})/s, truncated at |k| <= alias_terms (G H0 must be strictly proper).
  std::complex<double> sampled_zoh_response(double w, double t, int alias_terms) const;

  /// The same sampled-data response by partial fractions, K(s) = d + sum r_i / (s - p_i), each
  /// term discretized in closed form, r (e^{pT} - 1) / (p (z - e^{pT})) (r T / (z - 1) for a pole
  /// at the origin). Exact for distinct poles whatever the relative degree, where the aliasing
  /// sum converges slowly (relative degree 1: as 1/alias_terms).
  std::complex<double> zoh_response_by_residues(double w, double t) const;
};

}  // namespace seactl
