#pragma once

#include <Eigen/Core>

#include "seactl/model/transfer_function.h"

namespace seactl {

/// A SISO state-space model x' = A x + B u, y = C x + D u (continuous or discrete).
struct StateSpace {
  Eigen::MatrixXd a;
  Eigen::VectorXd b;
  Eigen::RowVectorXd c;
  double d = 0.0;
};

/// A balanced realization of a proper transfer function: the controllable companion form, then
/// a diagonal similarity (Osborne balancing, powers of two) so that rows and columns of A have
/// comparable norms. Coefficients spanning many decades (Eq. 53 runs from 1 to 7e13) are then
/// safe to exponentiate. Throws std::invalid_argument for a zero denominator, an improper
/// function, a non-finite coefficient, or one whose realization overflows double precision
/// (every loop is bounded: a coefficient of 1e308 once made the balancing spin forever).
StateSpace realize(const TransferFunction& tf);

/// Exact ZOH discretization of a continuous SISO model with sample time ts.
StateSpace c2d_zoh(const StateSpace& continuous, double ts);

/// Frequency response of a discrete model at z = e^{j w ts}.
std::complex<double> discrete_response(const StateSpace& d, double w, double ts);

}  // namespace seactl
