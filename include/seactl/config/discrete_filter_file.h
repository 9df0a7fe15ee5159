#pragma once

#include <filesystem>
#include <string>

#include "seactl/model/state_space.h"
#include "seactl/model/transfer_function.h"

namespace seactl::config {

/// The discrete filter YAML that `seactl design hinf --c2d` writes and the runtime loads.
struct DiscreteFilterFile {
  std::string name;
  double sample_time = 0.0;
  double output_limit = 0.0;
  StateSpace model;
  std::string source_hash;            ///< hash of the continuous file it was made from
  std::filesystem::path source_file;  ///< the continuous file it names (read for its hash)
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
/// `source`: the continuous file's path as the filter file names it (relative to the filter).
std::string discrete_filter_yaml(const ContinuousControllerFile& c, const std::string& source,
                                 const StateSpace& d, double ts);
/// Loads a discrete filter file; sample_time must equal `ts` (ConfigError otherwise).
DiscreteFilterFile load_discrete_filter(const std::filesystem::path& file, double ts);

}  // namespace seactl::config
