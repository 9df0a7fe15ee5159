#include "seactl/control/steady_state_kalman.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <stdexcept>

namespace seactl {

SteadyStateKalman steady_state_kalman(const Eigen::MatrixXd& a, const Eigen::MatrixXd& c,
                                      const Eigen::MatrixXd& w, const Eigen::MatrixXd& v,
                                      double tolerance, int max_iterations) {
  const Eigen::Index n = a.rows();
  const Eigen::Index p = c.rows();
  if (a.cols() != n || c.cols() != n || w.rows() != n || w.cols() != n || v.rows() != p ||
      v.cols() != p) {
    throw std::invalid_argument("steady_state_kalman: inconsistent matrix shapes");
  }
  if (Eigen::LLT<Eigen::MatrixXd>(v).info() != Eigen::Success) {
    throw std::invalid_argument("steady_state_kalman: V must be positive definite");
  }
  SteadyStateKalman out;
  Eigen::MatrixXd cov = w;
  for (int it = 1; it <= max_iterations; ++it) {
    const Eigen::MatrixXd s = c * cov * c.transpose() + v;
    const Eigen::MatrixXd gain = cov * c.transpose() * s.inverse();
    const Eigen::MatrixXd posterior = cov - gain * c * cov;
    Eigen::MatrixXd next = a * posterior * a.transpose() + w;
    next = 0.5 * (next + next.transpose());
    const double change = (next - cov).norm() / std::max(next.norm(), 1e-300);
    cov = next;
    out.iterations = it;
    if (change < tolerance) {
      out.converged = true;
      break;
    }
  }
  out.p = cov;
  out.l = cov * c.transpose() * (c * cov * c.transpose() + v).inverse();
  return out;
}

}  // namespace seactl
