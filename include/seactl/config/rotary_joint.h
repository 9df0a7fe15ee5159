#pragma once

#include <filesystem>

#include "seactl/config/config_node.h"
#include "seactl/model/rotary_joint.h"

namespace seactl::config {

RotaryJoint load_rotary_joint(const std::filesystem::path& file);
RotaryJoint parse_rotary_joint(const Node& root);
Payload load_payload(const std::filesystem::path& file);
Payload parse_payload(const Node& root);

}  // namespace seactl::config
