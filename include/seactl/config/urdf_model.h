#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>

namespace seactl::config {

/// What the controller takes from a rig's URDF: the limits of one joint (they feed the
/// supervisor) and the inertia of the joint's child link about the joint axis.
struct UrdfJoint {
  std::string name;
  double lower = 0.0;     ///< position limit [rad]
  double upper = 0.0;     ///< [rad]
  double effort = 0.0;    ///< |torque| limit [N m]
  double velocity = 0.0;  ///< |velocity| limit [rad/s]
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  std::string child_link;
  double child_mass = 0.0;          ///< [kg]
  double child_axis_inertia = 0.0;  ///< inertia of the child link about the joint axis [kg m^2]
};

/// Parses `file` with urdfdom and extracts `joint`. A missing file, a joint that is not there,
/// is not revolute, has no limits, or whose child link has no inertia, is a ConfigError naming
/// the file and the element.
UrdfJoint load_urdf_joint(const std::filesystem::path& file, const std::string& joint);

}  // namespace seactl::config
