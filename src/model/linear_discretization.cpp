#include "seactl/model/linear_discretization.h"

#include <Eigen/Eigenvalues>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

namespace seactl {

DiscreteLinearSystem zoh_discretize(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double h) {
  if (a.rows() != a.cols() || b.rows() != a.rows() || !(h > 0.0)) {
    throw std::invalid_argument("zoh_discretize: A must be n x n, B n x m, h > 0");
  }
  const Eigen::Index n = a.rows();
  const Eigen::Index m = b.cols();
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + m, n + m);
  aug.topLeftCorner(n, n) = a * h;
  aug.topRightCorner(n, m) = b * h;
  const Eigen::MatrixXd e = aug.exp();
  return {e.topLeftCorner(n, n), e.topRightCorner(n, m)};
}

DiscreteLinearSystem omega_series_discretize(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                             double h, int terms) {
  if (a.rows() != a.cols() || b.rows() != a.rows() || !(h > 0.0) || terms < 1) {
    throw std::invalid_argument("omega_series_discretize: A n x n, B n x m, h > 0, terms >= 1");
  }
  const Eigen::Index n = a.rows();
  const Eigen::MatrixXd ah = a * h;
  Eigen::MatrixXd omega = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd power = Eigen::MatrixXd::Identity(n, n);  // (A h)^k
  double factorial = 1.0;                                   // (k+1)!
  for (int k = 0; k < terms; ++k) {
    factorial *= static_cast<double>(k + 1);
    omega += power / factorial;
    power = power * ah;
  }
  return {Eigen::MatrixXd::Identity(n, n) + ah * omega, omega * h * b};
}

double omega_series_error_bound(const Eigen::MatrixXd& a, double h, int terms) {
  const double x = (a * h).operatorNorm();
  // sum_{k >= terms+1} x^k / k!
  double term = 1.0, sum = 0.0;
  for (int k = 1; k <= terms + 60; ++k) {
    term *= x / static_cast<double>(k);
    if (k > terms) sum += term;
  }
  return sum;
}

}  // namespace seactl
