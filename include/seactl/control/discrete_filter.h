#pragma once

#include <Eigen/Core>

#include "seactl/model/state_space.h"

namespace seactl {

/// A discrete SISO filter of any order up to kMaxOrder, in double precision, with an output
/// limit: the runtime H-infinity force controller (force error [N] in, motor velocity [rad/s]
/// out). Anti-windup by conditional integration: while the output is limited and the input
/// would drive it further out, the state is held. That needs a positive low-frequency gain
/// (more command, more force), which the constructor checks. Storage is fixed-size: step()
/// allocates nothing.
class DiscreteFilter {
 public:
  static constexpr int kMaxOrder = 12;
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxOrder, kMaxOrder>;
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxOrder, 1>;

  DiscreteFilter(const StateSpace& discrete, double output_limit);

  void reset();
  double step(double input);
  bool output_limited() const { return limited_; }
  int order() const { return static_cast<int>(a_.rows()); }

 private:
  Matrix a_;
  Vector b_, c_, x_, next_;
  double d_, limit_;
  bool limited_ = false;
};

}  // namespace seactl
