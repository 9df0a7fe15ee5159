#pragma once

#include <Eigen/Core>

namespace seactl {

/// The steady-state Kalman filter of x_{k+1} = A x_k + B u_k + w_k, y_k = C x_k + v_k with
/// E[w w^T] = W, E[v v^T] = V, in the form the runtime runs every sample:
///   update:  x^+ = x^- + L (y - C x^-),   predict: x^-_{k+1} = A x^+ + B u_k,
/// with L = P C^T (C P C^T + V)^-1 and P the stabilizing solution of the filter Riccati equation
///   P = A P A^T + W - A P C^T (C P C^T + V)^-1 C P A^T   (the prior covariance).
struct SteadyStateKalman {
  Eigen::MatrixXd l;  ///< n x p
  Eigen::MatrixXd p;  ///< n x n, prior covariance
  int iterations = 0;
  bool converged = false;
};

/// Iterates the Riccati recursion from P = W until the relative change is below `tolerance`.
/// Throws std::invalid_argument on inconsistent shapes or V not positive definite.
SteadyStateKalman steady_state_kalman(const Eigen::MatrixXd& a, const Eigen::MatrixXd& c,
                                      const Eigen::MatrixXd& w, const Eigen::MatrixXd& v,
                                      double tolerance = 1e-12, int max_iterations = 1000000);

}  // namespace seactl
