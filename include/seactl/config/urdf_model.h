#pragma once

#include <filesystem>
#include <string>

#include "seactl/model/urdf_joint.h"

namespace seactl::config {

/// Parses `file` with urdfdom and extracts `joint`. A missing file, a joint that is not there,
/// is not revolute, has no limits, or whose child link has no inertia, is a ConfigError naming
/// the file and the element.
UrdfJoint load_urdf_joint(const std::filesystem::path& file, const std::string& joint);

}  // namespace seactl::config
