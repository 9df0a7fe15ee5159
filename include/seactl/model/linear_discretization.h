#pragma once

#include <Eigen/Core>

namespace seactl {

/// Exact zero-order-hold discretization of dx/dt = A x + B u over a step h:
/// x[k+1] = Ad x[k] + Bd u[k], with Ad = e^{A h} and Bd = int_0^h e^{A s} ds B, computed together
/// as the exponential of the augmented matrix [[A, B], [0, 0]] h (Van Loan). Off-line only.
struct DiscreteLinearSystem {
  Eigen::MatrixXd ad;
  Eigen::MatrixXd bd;
};

DiscreteLinearSystem zoh_discretize(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double h);

}  // namespace seactl
