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

/// The truncated series of Sec. 3.1.1 of Jutinico et al. 2017:
///   Omega = sum_{k=0}^{terms-1} (A h)^k / (k+1)!,  Ad = I + A h Omega,  Bd = Omega h B,
/// which is the ZOH discretization with the exponential's Taylor series cut after `terms` terms
/// (the paper uses 10). Its error against zoh_discretize() is bounded by
/// omega_series_error_bound().
DiscreteLinearSystem omega_series_discretize(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                             double h, int terms);

/// Bound on the truncation: ||Ad_series - Ad_exact||_2 <= sum_{k > terms} ||A h||^k / k! =: e,
/// and ||Bd_series - Bd_exact||_2 <= h ||B|| e / ||A h||.
double omega_series_error_bound(const Eigen::MatrixXd& a, double h, int terms);

}  // namespace seactl
