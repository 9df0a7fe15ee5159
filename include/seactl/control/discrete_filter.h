#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>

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

/// The discrete filter YAML that `seactl design hinf --c2d` writes and the runtime loads.
struct DiscreteFilterFile {
  std::string name;
  double sample_time = 0.0;
  double output_limit = 0.0;
  StateSpace model;
  std::string source_hash;  ///< hash of the continuous file it was made from
};

/// Continuous controller YAML (num/den, highest power first) as tools/hinf writes it.
struct ContinuousControllerFile {
  std::string name;
  std::string plant;
  TransferFunction tf;
  double output_limit = 0.0;
};

ContinuousControllerFile load_continuous_controller(const std::filesystem::path& file);
std::string continuous_controller_hash(const ContinuousControllerFile& c);
std::string discrete_filter_yaml(const ContinuousControllerFile& c, const StateSpace& d, double ts);
/// Loads a discrete filter file; sample_time must equal `ts` (ConfigError otherwise).
DiscreteFilterFile load_discrete_filter(const std::filesystem::path& file, double ts);

}  // namespace seactl
