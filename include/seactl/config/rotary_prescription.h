#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "seactl/config/config_node.h"
#include "seactl/model/rotary_joint.h"
#include "seactl/model/urdf_joint.h"

namespace seactl::config {

/// One payload change a task plans: the payload mounted from `time` on.
struct PlannedPayload {
  double time = 0.0;           ///< [s] from the run's start
  std::filesystem::path file;  ///< its payload file
  Payload payload;
};

/// What an integrator prescribes for one task of the rotary joint, apart from the joint's model
/// (issue 22, item 2; the SRPAR's therapist's prescription is config::Prescription): the
/// payload it starts with and the changes it plans, and the limits the supervisor keeps for the
/// task, each narrower than the device's (the URDF's) and checked against it at load.
struct RotaryPrescription {
  std::string name;                    ///< the prescription's own name
  std::string joint;                   ///< the joint file's `name` it is written for
  double angle_lower = 0.0;            ///< the link's range of motion q [rad]
  double angle_upper = 0.0;            ///< [rad]
  double max_spring_torque = 0.0;      ///< |tau_s| [N m]: what the link may be pushed with
  double max_link_speed = 0.0;         ///< |dq| [rad/s], the estimator's
  std::filesystem::path payload_file;  ///< the payload mounted at the start
  Payload payload;
  std::vector<PlannedPayload> payload_schedule;  ///< times strictly increasing
};

/// Loads and checks a rotary prescription: every number within its physical range, unknown keys
/// refused, each limit strictly inside the URDF's `link` (named in the messages with
/// `urdf_file`), and the prescription's joint against `joint_name`. The payload schedule's times
/// are checked against the run (its duration) and its inertias against the tuning rules by the
/// run loader, which names this file's fields.
RotaryPrescription load_rotary_prescription(const Node& root, const UrdfJoint& link,
                                            const std::string& urdf_file,
                                            const std::string& joint_name);

}  // namespace seactl::config
