#include "seactl/config/urdf_model.h"

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>

#include "seactl/config/config_error.h"
#include "seactl/config/input_file.h"

namespace seactl::config {
namespace {

constexpr int kMaxUrdfDepth = 64;

/// The deepest element nesting of an XML text, by a scan of its tags (comments, declarations
/// and CDATA skipped; self-closing tags do not nest). Stops counting once past the limit.
int xml_nesting_depth(const std::string& s) {
  int depth = 0, deepest = 0;
  for (std::size_t i = s.find('<'); i != std::string::npos && deepest <= kMaxUrdfDepth;
       i = s.find('<', i + 1)) {
    if (s.compare(i, 4, "<!--") == 0) {
      i = s.find("-->", i);
      if (i == std::string::npos) break;
      continue;
    }
    if (s.compare(i, 9, "<![CDATA[") == 0) {
      i = s.find("]]>", i);
      if (i == std::string::npos) break;
      continue;
    }
    if (i + 1 < s.size() && (s[i + 1] == '?' || s[i + 1] == '!')) continue;
    const std::size_t close = s.find('>', i);
    if (close == std::string::npos) break;
    if (i + 1 < s.size() && s[i + 1] == '/') {
      --depth;
    } else if (s[close - 1] != '/') {
      deepest = std::max(deepest, ++depth);
    }
    i = close;
  }
  return deepest;
}

}  // namespace

UrdfJoint load_urdf_joint(const std::filesystem::path& file, const std::string& joint_name) {
  const std::string label = file.lexically_normal().string();
  const std::string text = read_input_file(file, "URDF file");
  // The XML parser recurses per element: a deeply nested file would overflow its stack. A
  // robot's URDF nests a handful of levels; refuse anything beyond kMaxUrdfDepth before parsing.
  const int depth = xml_nesting_depth(text);
  if (depth > kMaxUrdfDepth) {
    throw ConfigError(label, "",
                      "expected XML nested at most " + std::to_string(kMaxUrdfDepth) +
                          " elements deep, got " + std::to_string(depth));
  }
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  if (!model) throw ConfigError(label, "", "not a valid URDF (urdfdom could not parse it)");

  const urdf::JointConstSharedPtr joint = model->getJoint(joint_name);
  const std::string where = "joint[@name='" + joint_name + "']";
  if (!joint) throw ConfigError(label, where, "missing: the URDF has no joint of that name");
  if (joint->type != urdf::Joint::REVOLUTE) {
    throw ConfigError(label, where, "expected a revolute joint (with position limits)");
  }
  if (!joint->limits) throw ConfigError(label, where + "/limit", "missing (required)");
  UrdfJoint out;
  out.name = joint_name;
  out.lower = joint->limits->lower;
  out.upper = joint->limits->upper;
  out.effort = joint->limits->effort;
  out.velocity = joint->limits->velocity;
  // Two-sided: a limit of 1e300 would switch the supervisor's checks off.
  const double turn = 2.0 * 3.14159265358979323846;
  if (!(out.lower < out.upper) || !(out.lower >= -turn) || !(out.upper <= turn)) {
    throw ConfigError(label, where + "/limit",
                      "expected -2 pi <= lower < upper <= 2 pi [rad], got lower " +
                          std::to_string(out.lower) + ", upper " + std::to_string(out.upper));
  }
  if (!(out.effort > 0.0 && out.effort <= 1e4) || !(out.velocity > 0.0 && out.velocity <= 1e3)) {
    throw ConfigError(label, where + "/limit",
                      "expected an effort in (0, 1e4] N m and a velocity in (0, 1e3] rad/s");
  }
  out.axis = Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z);
  if (!(out.axis.norm() > 0.0))
    throw ConfigError(label, where + "/axis", "expected a non-zero axis");
  out.axis.normalize();

  out.child_link = joint->child_link_name;
  const urdf::LinkConstSharedPtr link = model->getLink(out.child_link);
  const std::string link_where = "link[@name='" + out.child_link + "']";
  if (!link) throw ConfigError(label, link_where, "missing: the joint's child link is not defined");
  if (!link->inertial) {
    throw ConfigError(label, link_where + "/inertial", "missing: the link has no inertia");
  }
  const urdf::Inertial& in_l = *link->inertial;
  Eigen::Matrix3d ic;
  ic << in_l.ixx, in_l.ixy, in_l.ixz, in_l.ixy, in_l.iyy, in_l.iyz, in_l.ixz, in_l.iyz, in_l.izz;
  if (!(in_l.mass > 0.0 && in_l.mass <= 1e4)) {
    throw ConfigError(label, link_where + "/inertial/mass", "expected a mass in (0, 1e4] kg");
  }
  // A physical inertia tensor is symmetric positive definite (and its principal moments obey
  // the triangle inequality: no one exceeds the sum of the other two).
  if (!ic.allFinite()) {
    throw ConfigError(label, link_where + "/inertial/inertia", "expected finite entries");
  }
  const Eigen::Vector3d principal =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(ic).eigenvalues();
  if (!(principal.minCoeff() > 0.0) ||
      principal.maxCoeff() > principal.sum() - principal.maxCoeff() + 1e-12 * principal.sum()) {
    throw ConfigError(label, link_where + "/inertial/inertia",
                      "expected a positive definite tensor whose principal moments obey the "
                      "triangle inequality");
  }
  double qx, qy, qz, qw;
  in_l.origin.rotation.getQuaternion(qx, qy, qz, qw);
  const Eigen::Matrix3d r = Eigen::Quaterniond(qw, qx, qy, qz).toRotationMatrix();
  const Eigen::Vector3d c(in_l.origin.position.x, in_l.origin.position.y, in_l.origin.position.z);
  // Inertia about the joint origin in the link frame (parallel-axis theorem), then about the axis.
  const Eigen::Matrix3d i_origin =
      r * ic * r.transpose() +
      in_l.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  out.child_mass = in_l.mass;
  out.child_axis_inertia = out.axis.dot(i_origin * out.axis);
  if (!(out.child_axis_inertia > 0.0)) {
    throw ConfigError(label, link_where + "/inertial",
                      "expected a positive inertia about the joint axis");
  }
  return out;
}

}  // namespace seactl::config
