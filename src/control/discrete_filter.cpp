#include "seactl/control/discrete_filter.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace seactl {

DiscreteFilter::DiscreteFilter(const StateSpace& m, double output_limit)
    : d_(m.d), limit_(output_limit) {
  const Eigen::Index n = m.a.rows();
  if (n > kMaxOrder || m.a.cols() != n || m.b.size() != n || m.c.size() != n) {
    throw std::invalid_argument("DiscreteFilter: order above " + std::to_string(kMaxOrder) +
                                " or inconsistent matrices");
  }
  if (!(output_limit > 0.0) || !m.a.allFinite() || !m.b.allFinite() || !m.c.allFinite() ||
      !std::isfinite(m.d)) {
    throw std::invalid_argument("DiscreteFilter: non-finite model or non-positive limit");
  }
  a_ = m.a;
  b_ = m.b;
  c_ = m.c.transpose();
  x_ = Vector::Zero(n);
  next_ = Vector::Zero(n);
  // Conditional integration assumes a positive low-frequency gain: check it at 0.01 Hz.
  const double gain = discrete_response(m, 2.0 * std::numbers::pi * 0.01, 1e-3).real();
  if (!(gain > 0.0)) {
    throw std::invalid_argument("DiscreteFilter: the low-frequency gain must be positive");
  }
}

void DiscreteFilter::reset() {
  x_.setZero();
  limited_ = false;
}

double DiscreteFilter::step(double e) {
  const double u = c_.dot(x_) + d_ * e;
  limited_ = std::abs(u) > limit_;
  if (!(limited_ && u * e > 0.0)) {
    next_.noalias() = a_ * x_;
    next_ += b_ * e;
    x_ = next_;
  }
  return limited_ ? std::copysign(limit_, u) : u;
}

}  // namespace seactl
