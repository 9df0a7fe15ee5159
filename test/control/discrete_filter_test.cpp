#include "seactl/control/discrete_filter.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "seactl/config/discrete_filter_file.h"
#include "seactl/model/state_space.h"

namespace seactl {
namespace {

// Eq. 53 of the paper, as printed: coefficients from 1 to 7e13.
TransferFunction eq53() {
  return {{2.78e9, 2.18e12, 6.95e13, 6.95e10}, {1.0, 5.52e6, 3.34e11, 1.35e13, 4.3e6}};
}

TEST(C2d, BalancedRealizationKeepsTheTransferFunction) {
  const TransferFunction k = eq53();
  const StateSpace ss = realize(k);
  for (double f : {0.001, 1.0, 100.0, 1e4, 1e6}) {
    const std::complex<double> s(0.0, 2.0 * std::numbers::pi * f);
    const Eigen::MatrixXcd m =
        s * Eigen::MatrixXcd::Identity(4, 4) - ss.a.cast<std::complex<double>>();
    const std::complex<double> g = (ss.c.cast<std::complex<double>>() *
                                    m.partialPivLu().solve(ss.b.cast<std::complex<double>>()))(0) +
                                   ss.d;
    EXPECT_LT(std::abs(g - k.eval(s)) / std::abs(k.eval(s)), 1e-9) << f << " Hz";
  }
}

TEST(C2d, ExactZohOfEq53MatchesTheSampledDataResponse) {
  // In double precision the ZOH equivalent keeps the integrator-like pole at -3.2e-7 and the
  // DC gain 16163; the 3-digit Eq. 54 does not (its numerator sums to ~0 at z = 1).
  const TransferFunction k = eq53();
  const StateSpace d = c2d_zoh(realize(k), 1e-3);
  for (double f : {0.01, 1.0, 10.0, 100.0, 400.0}) {
    const double w = 2.0 * std::numbers::pi * f;
    // Reference by partial fractions (independent of the companion form, the balancing and the
    // matrix exponential): K_c(s) has relative degree 1, where the aliasing sum is too slow.
    const std::complex<double> ref = k.zoh_response_by_residues(w, 1e-3);
    EXPECT_LT(std::abs(discrete_response(d, w, 1e-3) - ref) / std::abs(ref), 1e-6) << f << " Hz";
  }
  const double dc = 6.95e10 / 4.3e6;  // 16163
  EXPECT_NEAR(std::abs(discrete_response(d, 1e-9, 1e-3)), dc, 1e-3 * dc);
  const Polynomial eq54_num = {6.16, -12.11, 5.95};
  EXPECT_NEAR(poly_eval(eq54_num, 1.0).real(), 0.0, 1e-12);
}

TEST(DiscreteFilter, StepMatchesTheStateSpaceAndLimitsWithoutWindup) {
  // A discrete PI: x+ = x + T e, u = 2 e + 50 x.
  StateSpace pi;
  pi.a = Eigen::MatrixXd::Identity(1, 1);
  pi.b = Eigen::VectorXd::Constant(1, 1e-3);
  pi.c = Eigen::RowVectorXd::Constant(1, 50.0);
  pi.d = 2.0;
  DiscreteFilter f(pi, 10.0);
  EXPECT_NEAR(f.step(1.0), 2.0, 1e-15);
  EXPECT_NEAR(f.step(1.0), 2.0 + 50.0 * 1e-3, 1e-15);
  for (int k = 0; k < 10000; ++k) f.step(1.0);
  EXPECT_TRUE(f.output_limited());
  // Held at the limit: the integral stopped near (10 - 2)/50 = 0.16, so a reversed error
  // brings the output off the limit immediately.
  EXPECT_LT(f.step(-1.0), 10.0);
}

// Issue 24 (one-sided checks): the limit holds on both signs, at the limit's magnitude with the
// output's own sign, and the integral is held on the negative side as on the positive one.
TEST(DiscreteFilter, TheLimitHoldsOnBothSignsWithTheOutputsOwnSign) {
  StateSpace pi;  // the PI above: x+ = x + T e, u = 2 e + 50 x
  pi.a = Eigen::MatrixXd::Identity(1, 1);
  pi.b = Eigen::VectorXd::Constant(1, 1e-3);
  pi.c = Eigen::RowVectorXd::Constant(1, 50.0);
  pi.d = 2.0;
  for (const double sign : {1.0, -1.0}) {
    DiscreteFilter f(pi, 10.0);
    double u = 0.0;
    for (int k = 0; k < 10000; ++k) u = f.step(sign);
    EXPECT_TRUE(f.output_limited()) << sign;
    EXPECT_EQ(u, sign * 10.0);  // exactly the limit: copysign(limit, u)
    // Held at the limit: the reversed error brings the output off it at once (to about
    // sign * (50 * 0.16 - 2) = sign * 6).
    EXPECT_LT(sign * f.step(-sign), 10.0) << sign;
    EXPECT_FALSE(f.output_limited()) << sign;
  }
}

TEST(DiscreteFilter, RefusesANegativeGainOrTooHighOrder) {
  StateSpace neg;
  neg.a = Eigen::MatrixXd::Constant(1, 1, 0.5);
  neg.b = Eigen::VectorXd::Constant(1, 1.0);
  neg.c = Eigen::RowVectorXd::Constant(1, -1.0);
  EXPECT_THROW(DiscreteFilter(neg, 1.0), std::invalid_argument);
  StateSpace big;
  big.a = Eigen::MatrixXd::Identity(13, 13) * 0.5;
  big.b = Eigen::VectorXd::Ones(13);
  big.c = Eigen::RowVectorXd::Ones(13);
  EXPECT_THROW(DiscreteFilter(big, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace seactl

namespace seactl {
namespace {

TEST(ShippedFiles, DiscreteFiltersAreTheZohOfTheirContinuousControllers) {
  // The rig's 7th-order filter to 1e-4 (measured 1.3e-5: its coefficients span 17 decades, and
  // the residues of the ZOH reference lose digits to that), the others to 1e-6.
  const std::pair<const char*, double> files[] = {
      {"hinf_paper", 1e-6}, {"hinf_synthesized", 1e-6}, {"hinf_rig", 1e-4}};
  for (const auto& [name, tol] : files) {
    const std::string dir = std::string(SEACTL_CONFIG_DIR) + "/srpar/";
    const config::ContinuousControllerFile c =
        config::load_continuous_controller(dir + name + ".yaml");
    const config::DiscreteFilterFile f =
        config::load_discrete_filter(dir + name + "_1khz.yaml", 1e-3);
    EXPECT_EQ(f.source_hash, config::continuous_controller_hash(c)) << name;
    for (double hz : {0.01, 1.0, 10.0, 100.0}) {
      const double w = 2.0 * std::numbers::pi * hz;
      const std::complex<double> ref = c.tf.zoh_response_by_residues(w, 1e-3);
      EXPECT_LT(std::abs(discrete_response(f.model, w, 1e-3) - ref) / std::abs(ref), tol)
          << name << " " << hz << " Hz";
    }
  }
}

}  // namespace
}  // namespace seactl
