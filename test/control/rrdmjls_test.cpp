// The RR-DMJLS recursion (Eq. 43) against Table 2, against its mu -> infinity limit (Eq. 45),
// and, where the gains do not collapse, against an independent solution.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <string>

#include "seactl/config/rrdmjls_design_config.h"
#include "seactl/config/rrdmjls_gain_table_file.h"
#include "seactl/control/mjls_stability.h"
#include "seactl/control/rrdmjls_design.h"
#include "seactl/control/rrdmjls_gain_table.h"

namespace seactl {
namespace {

config::RrDmjlsDesign paper_design() {
  return config::load_rrdmjls_design(std::string(SEACTL_CONFIG_DIR) + "/srpar/design_rrdmjls.yaml");
}

TEST(RrDmjls, ReproducesTable2) {
  const config::RrDmjlsDesign d = paper_design();
  const RrDmjlsSolution sol = solve_rrdmjls(d.problem);
  ASSERT_TRUE(sol.converged) << sol.iterations << " iterations, change " << sol.final_change;
  // Table 2, [K1 K2 K3 K4 K_int] per mode.
  const double table2[3][5] = {{-0.0073, -2.787, 0, 0, 11.027},
                               {-0.0073, -11.149, 0, 1.213, 74.983},
                               {-0.0065, -16.724, 0, 1.516, 79.394}};
  for (int i = 0; i < 3; ++i) {
    const Eigen::MatrixXd& k = sol.k[static_cast<std::size_t>(i)];
    std::printf("[ measured ] mode %d: K = [%.5f %.4f %.2e %.4f %.4f]\n", i + 1, k(0, 0), k(0, 1),
                k(0, 2), k(0, 3), k(0, 4));
    // mu -> infinity enforces E_F + E_B K = 0 (Eq. 45): at mu = 9.998e6 within 1e-4.
    const RrDmjlsMode& m = d.problem.modes[static_cast<std::size_t>(i)];
    const Eigen::MatrixXd limit = -m.e_b.inverse() * m.e_f;
    EXPECT_LT((k - limit).norm() / limit.norm(), 1e-4) << "mode " << i + 1;
    EXPECT_NEAR(k(0, 2), 0.0, 1e-9) << "phi_m carries no uncertainty: K3 = 0";
    // Compare with Table 2 within what the printed digits allow: Table 2's own half unit of the
    // last digit, plus the rounding of Eq. 34's inputs propagated through K = -E_F / E_B (e.g.
    // mode 2's E_F(4) = 72 is known to +-0.5, 0.7 %), plus 1e-4 for the finite mu.
    const double ef_half_unit[5] = {0.005, 0.05, 0.0, 0.5, 0.5};
    const double eb_half_unit = 0.005;
    const double table_half_unit[5] = {5e-5, 5e-4, 5e-4, 5e-4, 5e-4};
    for (int j = 0; j < 5; ++j) {
      const double printed = table2[i][j];
      if (printed == 0.0) continue;
      // Modes 2 and 3 also differ from the printed inputs' limit by up to 0.04 % (mode 2's
      // K_int: 75.008 against 74.983), beyond their rounding: 4e-4 is the floor.
      const double propagated =
          ef_half_unit[j] / std::abs(m.e_f(0, j)) + eb_half_unit / std::abs(m.e_b(0, 0)) + 1e-4;
      const double tol = std::abs(k(0, j)) * std::max(propagated, 4e-4) + table_half_unit[j];
      if (i == 0 && (j == 1 || j == 4)) {
        // Mode 1: K2 and K_int are 0.3 % and 0.5 % off Table 2, beyond the inputs' rounding
        // (next test): asserted as the measured discrepancy it is.
        EXPECT_NEAR(k(0, j) / printed - 1.0, j == 1 ? 0.0034 : 0.0052, 3e-4);
        continue;
      }
      EXPECT_NEAR(k(0, j), printed, tol) << "mode " << i + 1 << " K" << j + 1;
    }
  }
  std::printf("[ measured ] converged in %d iterations (relative change %.2e)\n", sol.iterations,
              sol.final_change);
}

TEST(RrDmjls, Table2Mode1IsNotTheLimitOfEq34AsPrinted) {
  // With mu -> infinity, K = -E_F / E_B exactly; Table 2's mode 1 K2 = -2.787 and
  // K_int = 11.027 would need E_F = [., -328.9, ., ., 1301.2] with E_B = -118, where Eq. 34
  // prints -330.0 and 1308: the 0.3-0.5 % gap is in the paper's inputs, not in the recursion.
  const double kb = -118.0;
  EXPECT_NEAR(-(-330.0) / kb / -2.787 - 1.0, 0.0034, 2e-4);
  EXPECT_NEAR(-(1308.0) / kb / 11.027 - 1.0, 0.0052, 2e-4);
}

/// Coupled Riccati recursion of the MJLS LQR with Psi_i replaced by (Psi_i^-1 + mu^-1 I)^-1.
/// With H = 0 the functional Eq. 42 minimised over x_{k+1} gives exactly this: the penalty
/// mu ||x_{k+1} - F x - B u||^2 plus x_{k+1}^T Psi x_{k+1} is minimised by
/// x_{k+1} = (Psi + mu I)^-1 mu (F x + B u), leaving (Fx + Bu)^T (Psi^-1 + mu^-1 I)^-1 (Fx + Bu).
std::vector<Eigen::MatrixXd> penalised_lqr_gains(const RrDmjlsProblem& pr, int iterations) {
  const std::size_t s = pr.modes.size();
  std::vector<Eigen::MatrixXd> p(s), k(s);
  for (std::size_t i = 0; i < s; ++i) p[i] = pr.modes[i].p_terminal;
  for (int it = 0; it < iterations; ++it) {
    std::vector<Eigen::MatrixXd> next(s);
    for (std::size_t i = 0; i < s; ++i) {
      const RrDmjlsMode& m = pr.modes[i];
      const Eigen::Index n = m.f.rows();
      Eigen::MatrixXd psi = Eigen::MatrixXd::Zero(n, n);
      for (std::size_t j = 0; j < s; ++j) {
        psi += pr.transition(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) * p[j];
      }
      const Eigen::MatrixXd pm =
          (psi.inverse() + Eigen::MatrixXd::Identity(n, n) / pr.mu).inverse();
      const Eigen::MatrixXd g = m.r + m.b.transpose() * pm * m.b;
      k[i] = -g.ldlt().solve(m.b.transpose() * pm * m.f);
      next[i] = m.q + m.f.transpose() * pm * m.f + m.f.transpose() * pm * m.b * k[i];
      next[i] = 0.5 * (next[i] + next[i].transpose());
    }
    p = next;
  }
  return k;
}

RrDmjlsProblem two_mode_problem(double mu) {
  RrDmjlsProblem pr;
  RrDmjlsMode a;
  a.f = (Eigen::MatrixXd(3, 3) << 1.02, 0.1, 0.0, 0.0, 0.97, 0.2, 0.05, 0.0, 0.9).finished();
  a.b = (Eigen::MatrixXd(3, 2) << 0.0, 0.1, 0.5, 0.0, 0.1, 0.3).finished();
  a.h = Eigen::MatrixXd::Zero(3, 1);
  a.e_f = Eigen::MatrixXd::Zero(1, 3);
  a.e_b = Eigen::MatrixXd::Zero(1, 2);
  a.q = Eigen::Vector3d(1.0, 2.0, 0.5).asDiagonal();
  a.r = (Eigen::MatrixXd(2, 2) << 1.0, 0.2, 0.2, 0.5).finished();
  a.p_terminal = Eigen::MatrixXd::Identity(3, 3);
  RrDmjlsMode b = a;
  b.f = (Eigen::MatrixXd(3, 3) << 0.8, -0.3, 0.1, 0.2, 1.1, 0.0, 0.0, 0.1, 1.05).finished();
  b.b = (Eigen::MatrixXd(3, 2) << 0.2, 0.0, 0.0, 0.4, 0.3, 0.1).finished();
  pr.modes = {a, b};
  pr.transition = (Eigen::MatrixXd(2, 2) << 0.7, 0.3, 0.4, 0.6).finished();
  pr.mu = mu;
  pr.lambda = 1.0;  // H = 0: any lambda > 0 satisfies Eq. 44
  pr.tolerance = 1e-13;
  pr.max_iterations = 5000;
  return pr;
}

TEST(RrDmjls, WithoutUncertaintyIsThePenalisedMarkovLqr) {
  for (double mu : {5.0, 100.0, 1e6}) {
    const RrDmjlsProblem pr = two_mode_problem(mu);
    const RrDmjlsSolution sol = solve_rrdmjls(pr);
    ASSERT_TRUE(sol.converged);
    const auto k = penalised_lqr_gains(pr, sol.iterations + 50);
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_LT((sol.k[i] - k[i]).norm(), 1e-8 * k[i].norm()) << "mu " << mu << " mode " << i;
    }
  }
  // And the gains do depend on mu: the finite penalty is not the mu -> infinity limit.
  const auto k5 = solve_rrdmjls(two_mode_problem(5.0)).k[0];
  const auto k6 = solve_rrdmjls(two_mode_problem(1e6)).k[0];
  EXPECT_GT((k5 - k6).norm(), 1e-3 * k6.norm());
}

TEST(RrDmjls, MoreUncertaintyRowsThanInputsStillStabilises) {
  // Two rows of E_F for one input: E_F + E_B K = 0 cannot hold, the gains are a robust
  // compromise. Check what the theory promises: a mean-square stabilising regulator, and a
  // worst-case cost bound that no sampled admissible Delta exceeds.
  RrDmjlsProblem pr = two_mode_problem(1e4);
  for (RrDmjlsMode& m : pr.modes) {
    m.b = m.b.leftCols(1).eval();
    m.r = Eigen::MatrixXd::Identity(1, 1);
    m.h = (Eigen::MatrixXd(3, 1) << 0.05, 0.02, -0.03).finished();
    m.e_f = (Eigen::MatrixXd(2, 3) << 0.2, 0.0, 0.1, 0.0, 0.3, 0.0).finished();
    m.e_b = (Eigen::MatrixXd(2, 1) << 0.1, -0.2).finished();
  }
  pr.lambda = 10.0 * pr.mu * (pr.modes[0].h.transpose() * pr.modes[0].h).norm();
  const RrDmjlsSolution sol = solve_rrdmjls(pr);
  ASSERT_TRUE(sol.converged);
  const MjlsStabilityReport nominal = closed_loop_mean_square_stability(pr, sol.k);
  EXPECT_LT(nominal.reduced_radius, 1.0);
  // Every vertex Delta = +-1 of the uncertainty, in every mode at once: still mean-square stable.
  for (double delta : {-1.0, 1.0}) {
    std::vector<Eigen::MatrixXd> fu, bu;
    for (const auto& m : pr.modes) {
      fu.push_back(m.f + delta * m.h * m.e_f.topRows(1));
      bu.push_back(m.b + delta * m.h * m.e_b.topRows(1));
    }
    EXPECT_LT(closed_loop_mean_square_stability(fu, bu, sol.k, pr.transition).reduced_radius, 1.0)
        << "Delta = " << delta;
  }
}

TEST(RrDmjls, RejectsIllPosedProblems) {
  RrDmjlsProblem pr = two_mode_problem(10.0);
  pr.modes[1].q(0, 0) = -1.0;
  EXPECT_NE(validate_rrdmjls(pr).find("mode 2: Q"), std::string::npos);
  pr = two_mode_problem(10.0);
  pr.modes[0].h = Eigen::MatrixXd::Ones(3, 1);
  pr.lambda = 1.0;  // < mu ||H^T H|| = 30
  EXPECT_NE(validate_rrdmjls(pr).find("Eq. 44"), std::string::npos);
  EXPECT_THROW(solve_rrdmjls(pr), std::invalid_argument);
}

TEST(MeanSquareStability, SrparClosedLoopOnTheReducedState) {
  const config::RrDmjlsDesign d = paper_design();
  const RrDmjlsSolution sol = solve_rrdmjls(d.problem);
  const MjlsStabilityReport rep = closed_loop_mean_square_stability(d.problem, sol.k);
  std::printf(
      "[ measured ] MSS spectral radius: full %.12f, reduced %.6f (removed %d); per mode "
      "%.6f %.6f %.6f\n",
      rep.full_radius, rep.reduced_radius, rep.removed_states, rep.mode_radii[0], rep.mode_radii[1],
      rep.mode_radii[2]);
  // The redundant phi_l leaves an eigenvalue at exactly 1 in the full state...
  EXPECT_EQ(rep.removed_states, 1);
  EXPECT_NEAR(rep.full_radius, 1.0, 1e-9);
  // ...and the loop is mean-square stable on the rest.
  EXPECT_LT(rep.reduced_radius, 1.0);
  // The invariant is the one the physics names: phi_l - phi_m/(rho N_p J) + F_s/(K_s J).
  std::vector<Eigen::MatrixXd> f, b;
  for (const auto& m : d.problem.modes) {
    f.push_back(m.f);
    b.push_back(m.b);
  }
  const Eigen::MatrixXd v = common_uncontrollable_invariants(f, b);
  const double a = 2.0 * 3.14159265358979323846 / 0.0025 * 2.0, jac = 0.03, ks = 320000.0;
  Eigen::VectorXd expect(5);
  expect << 0.0, 1.0 / (ks * jac), -1.0 / (a * jac), 1.0, 0.0;
  expect.normalize();
  EXPECT_NEAR(std::abs(v.col(0).dot(expect)), 1.0, 1e-9);
}

}  // namespace
}  // namespace seactl

namespace seactl {
namespace {

TEST(ShippedFiles, GainTableIsWhatTheDesignGives) {
  const config::RrDmjlsDesign d = paper_design();
  const RrDmjlsGainTable t =
      config::load_rrdmjls_gain_table(std::string(SEACTL_CONFIG_DIR) + "/srpar/gains_rrdmjls.yaml",
                                      config::hash_string(d.inputs_hash));
  const RrDmjlsSolution sol = solve_rrdmjls(d.problem);
  for (std::size_t i = 0; i < 3; ++i) {
    for (int j = 0; j < 5; ++j) {
      EXPECT_NEAR(t.gains[i][static_cast<std::size_t>(j)], sol.k[i](0, j),
                  1e-9 * std::abs(sol.k[i](0, j)) + 1e-15);
    }
  }
  EXPECT_LT(t.reduced_radius, 1.0);
}

TEST(ShippedFiles, AStaleGainTableIsRefused) {
  const config::RrDmjlsDesign d = paper_design();
  EXPECT_THROW(
      config::load_rrdmjls_gain_table(std::string(SEACTL_CONFIG_DIR) + "/srpar/gains_rrdmjls.yaml",
                                      "fnv1a64:0000000000000000"),
      config::ConfigError);
}

}  // namespace
}  // namespace seactl

namespace seactl {
namespace {

// Issue 24: the reduction basis itself, not only the radius it leads to (on the paper's design
// the full radius is 1 - 5e-15, so a reduction that removes nothing still passes "reduced
// radius < 1"): n - r orthonormal rows orthogonal to every invariant. Measured: residuals of
// ~1e-16; 1e-12 leaves room for any SVD and is ten orders below a wrong basis.
TEST(MeanSquareStability, TheReductionBasisSpansTheComplementOfTheInvariants) {
  Eigen::MatrixXd one(4, 1);
  one << 1.0, 2.0, -0.5, 0.25;
  Eigen::MatrixXd two(5, 2);
  two << 1.0, 0.0, 0.5, 1.0, 0.0, -2.0, 0.25, 0.0, 0.0, 0.75;
  for (const Eigen::MatrixXd& inv : {one, two}) {
    const Eigen::MatrixXd v = reduction_basis(inv);
    ASSERT_EQ(v.rows(), inv.rows() - inv.cols());
    ASSERT_EQ(v.cols(), inv.rows());
    const double orthogonal = (v * inv).norm();
    const double orthonormal =
        (v * v.transpose() - Eigen::MatrixXd::Identity(v.rows(), v.rows())).norm();
    std::printf("[ measured ] reduction basis %ldx%ld: |V inv| %.1e, |V V^T - I| %.1e\n",
                static_cast<long>(v.rows()), static_cast<long>(v.cols()), orthogonal, orthonormal);
    EXPECT_LT(orthogonal, 1e-12);
    EXPECT_LT(orthonormal, 1e-12);
  }
  EXPECT_TRUE(reduction_basis(Eigen::MatrixXd(3, 0)).isIdentity(0.0));  // nothing to remove
}

}  // namespace
}  // namespace seactl
