#pragma once

#include <string>

#include "seactl/config/run_config.h"

namespace seactl::test {

/// The shipped default run configurations, loaded as a user's would be.
inline config::RunConfig srpar_default() {
  return config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/srpar/run_open_loop.yaml");
}
inline config::RunConfig rotary_default() {
  return config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/fourbythree/run_default.yaml");
}

}  // namespace seactl::test
