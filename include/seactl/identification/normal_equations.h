#pragma once

#include <Eigen/Core>

namespace seactl::identification {

/// The sufficient statistics of a least squares y = x' p over rows added one at a time: X'X,
/// X'y, y'y and the count. Sums of segments' statistics are the statistics of their union (the
/// identifications' delete-one-segment jackknife adds all but one). Fixed size: no allocation.
template <int N>
struct NormalEquations {
  Eigen::Matrix<double, N, N> xx = Eigen::Matrix<double, N, N>::Zero();
  Eigen::Matrix<double, N, 1> xy = Eigen::Matrix<double, N, 1>::Zero();
  double yy = 0.0;
  double n = 0.0;
  void add(const Eigen::Matrix<double, N, 1>& x, double y) {
    xx += x * x.transpose();
    xy += x * y;
    yy += y * y;
    n += 1.0;
  }
  NormalEquations& operator+=(const NormalEquations& o) {
    xx += o.xx;
    xy += o.xy;
    yy += o.yy;
    n += o.n;
    return *this;
  }
  /// The residual's sum of squares at p: y'y - 2 p'X'y + p'X'X p (not below 0).
  double residual(const Eigen::Matrix<double, N, 1>& p) const {
    const double r = yy - 2.0 * p.dot(xy) + p.dot(xx * p);
    return r > 0.0 ? r : 0.0;
  }
};

}  // namespace seactl::identification
