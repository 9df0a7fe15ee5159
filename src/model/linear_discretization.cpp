#include "seactl/model/linear_discretization.h"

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

}  // namespace seactl
