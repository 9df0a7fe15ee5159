#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace seactl {

/// One mode of a discrete Markov jump linear system with norm-bounded uncertainty
/// (Eqs. 39-40 of Jutinico et al. 2017, after Cerri and Terra 2017):
///   x_{k+1} = (F + dF) x_k + (B + dB) u_k,   [dF dB] = H Delta [E_F E_B],  ||Delta|| <= 1,
/// with the weights Q, R of the functional Eq. 42 and the terminal P(N).
struct RrDmjlsMode {
  Eigen::MatrixXd f;           ///< n x n
  Eigen::MatrixXd b;           ///< n x m
  Eigen::MatrixXd h;           ///< n x t (t columns of the uncertainty)
  Eigen::MatrixXd e_f;         ///< l x n
  Eigen::MatrixXd e_b;         ///< l x m
  Eigen::MatrixXd q;           ///< n x n, positive definite (Eq. 43 inverts it)
  Eigen::MatrixXd r;           ///< m x m, positive definite
  Eigen::MatrixXd p_terminal;  ///< n x n, P_i(N) > 0
};

struct RrDmjlsProblem {
  std::vector<RrDmjlsMode> modes;
  Eigen::MatrixXd
      transition;          ///< s x s, row-stochastic: p_ij = Prob[theta_{k+1} = j | theta_k = i]
  double mu = 0.0;         ///< penalty, mu > 0 (Eq. 42)
  double lambda = 0.0;     ///< lambda > ||mu H^T H|| (Eq. 44), the same for every mode
  double tolerance = 0.0;  ///< stop when max_i ||P_i(k) - P_i(k+1)|| / ||P_i(k+1)|| < this
  int max_iterations = 0;
};

struct RrDmjlsSolution {
  std::vector<Eigen::MatrixXd> k;  ///< K_i: u = K_i x (m x n), Eq. 46
  std::vector<Eigen::MatrixXd> l;  ///< L_i: closed loop x_{k+1} = L_i x_k (n x n)
  std::vector<Eigen::MatrixXd> p;  ///< P_i at convergence (n x n)
  int iterations = 0;
  double final_change = 0.0;  ///< the relative change of P at the last step
  bool converged = false;
};

/// Checks dimensions, definiteness, the transition matrix and lambda > ||mu H^T H||; returns an
/// empty string if the problem is well posed, else what is wrong (names the mode and matrix).
std::string validate_rrdmjls(const RrDmjlsProblem& problem);

/// One backward step of Eq. 43 for mode i, given Psi_i = sum_j p_ij P_j(k+1): returns L, K, P.
struct RrDmjlsStep {
  Eigen::MatrixXd l, k, p;
};
RrDmjlsStep rrdmjls_step(const RrDmjlsMode& mode, const Eigen::MatrixXd& psi, double mu,
                         double lambda);

/// The backward recursion of Eq. 43 from P_i(N) until P converges (a stationary regulator).
/// Throws std::invalid_argument if validate_rrdmjls() finds a problem.
RrDmjlsSolution solve_rrdmjls(const RrDmjlsProblem& problem);

}  // namespace seactl
