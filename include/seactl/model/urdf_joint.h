#pragma once

#include <Eigen/Core>
#include <string>

namespace seactl {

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

}  // namespace seactl
