#pragma once

#include <filesystem>

#include "seactl/config/config_node.h"
#include "seactl/model/srpar_platform.h"

namespace seactl::config {

/// Loads and validates config/srpar/platform.yaml. Throws ConfigError.
SrparPlatform load_srpar_platform(const std::filesystem::path& file);
SrparPlatform parse_srpar_platform(const Node& root);

}  // namespace seactl::config
