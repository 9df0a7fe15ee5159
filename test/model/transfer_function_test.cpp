#include "seactl/model/transfer_function.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "seactl/model/linear_discretization.h"

namespace seactl {
namespace {

TEST(Polynomial, ArithmeticAndRoots) {
  const Polynomial p = poly_multiply({1.0, 2.0}, {1.0, -3.0});  // s^2 - s - 6
  ASSERT_EQ(p.size(), 3u);
  EXPECT_DOUBLE_EQ(p[1], -1.0);
  EXPECT_DOUBLE_EQ(poly_add({1.0}, {1.0, 0.0})[0], 1.0);
  auto r = poly_roots(p);
  ASSERT_EQ(r.size(), 2u);
  const double a = std::min(r[0].real(), r[1].real());
  const double b = std::max(r[0].real(), r[1].real());
  EXPECT_NEAR(a, -2.0, 1e-12);
  EXPECT_NEAR(b, 3.0, 1e-12);
}

TEST(Polynomial, RootsOfABadlyScaledPolynomial) {
  // (s + 4)(s + 2000)(s + 33000): coefficients over 10 decades.
  const Polynomial p = poly_multiply(poly_multiply({1.0, 4.0}, {1.0, 2000.0}), {1.0, 33000.0});
  auto r = poly_roots(p);
  std::vector<double> re;
  for (auto z : r) re.push_back(z.real());
  std::sort(re.begin(), re.end());
  EXPECT_NEAR(re[0], -33000.0, 1e-6 * 33000.0);
  EXPECT_NEAR(re[1], -2000.0, 1e-6 * 2000.0);
  EXPECT_NEAR(re[2], -4.0, 1e-6 * 4.0);
}

TEST(SampledResponse, MatchesTheExactZohDiscretizationOfASecondOrderSystem) {
  // G = wn^2 / (s^2 + 2 zeta wn s + wn^2); its exact ZOH equivalent from the matrix exponential.
  const double wn = 2.0 * std::numbers::pi * 30.0, zeta = 0.2, t = 1e-3;
  const TransferFunction g{{wn * wn}, {1.0, 2.0 * zeta * wn, wn * wn}};
  Eigen::MatrixXd a(2, 2), b(2, 1);
  a << 0.0, 1.0, -wn * wn, -2.0 * zeta * wn;
  b << 0.0, wn * wn;
  const DiscreteLinearSystem d = zoh_discretize(a, b, t);
  for (double f : {0.1, 10.0, 30.0, 100.0, 400.0}) {
    const double w = 2.0 * std::numbers::pi * f;
    const std::complex<double> z = std::exp(std::complex<double>(0.0, w * t));
    const Eigen::Matrix2cd m = z * Eigen::Matrix2cd::Identity() - d.ad.cast<std::complex<double>>();
    const Eigen::Vector2cd x = m.inverse() * d.bd.cast<std::complex<double>>();
    const std::complex<double> exact = x(0);  // output y = first state
    const std::complex<double> summed = g.sampled_zoh_response(w, t, 4000);
    // Relative degree 2: the aliases fall off as k^-3, the truncated tail as K^-2 ~ 1e-7.
    EXPECT_LT(std::abs(summed - exact) / std::abs(exact), 1e-6) << f << " Hz";
  }
}

TEST(ZohDiscretize, DoubleIntegrator) {
  Eigen::MatrixXd a(2, 2), b(2, 1);
  a << 0, 1, 0, 0;
  b << 0, 1;
  const auto d = zoh_discretize(a, b, 0.1);
  EXPECT_NEAR(d.ad(0, 1), 0.1, 1e-15);
  EXPECT_NEAR(d.bd(0, 0), 0.005, 1e-15);  // h^2 / 2
  EXPECT_NEAR(d.bd(1, 0), 0.1, 1e-15);
}

}  // namespace
}  // namespace seactl
