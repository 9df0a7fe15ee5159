#pragma once

#include <filesystem>
#include <string>

#include "seactl/config/config_node.h"
#include "seactl/control/impedance_law.h"
#include "seactl/control/virtual_wall.h"
#include "seactl/model/urdf_joint.h"

namespace seactl::config {

/// A therapist's prescription for one patient (or session), apart from the patient model
/// (issue 22, item 2): the limits the supervisor keeps for this patient, the impedance law's
/// parameters (Eq. 22) and the virtual wall before the range of motion's edges. It only narrows
/// the device's limits (the URDF's), checked at load.
struct Prescription {
  std::string name;                     ///< the prescription's own name
  std::string patient;                  ///< the patient file's `name` it is written for
  double angle_lower = 0.0;             ///< range of motion, phi_l [rad] (URDF sign)
  double angle_upper = 0.0;             ///< [rad]
  double max_interaction_torque = 0.0;  ///< |J F_s| [N m]
  double max_ankle_speed = 0.0;         ///< |w_l| [rad/s]
  ImpedanceGains impedance;             ///< K_v, B_v of Eq. 22
  double wall_margin = 0.0;             ///< m [rad]
  double wall_stiffness = 0.0;          ///< K_w at the edge [N m/rad]

  VirtualWallParams wall() const { return {angle_lower, angle_upper, wall_margin, wall_stiffness}; }
};

/// What the device allows, that a prescription must stay inside.
struct PrescriptionDevice {
  UrdfJoint ankle;                ///< the URDF's angle, effort and velocity limits
  double spring_stiffness = 0.0;  ///< K_s J^2 [N m/rad]: the stiffest an SEA renders passively
  std::string urdf_file;          ///< for the messages
};

/// Parses a prescription file: every number within its physical range, unknown keys refused.
Prescription parse_prescription(const Node& root);
/// Checks a parsed prescription against the device; the error names the prescription's field,
/// its value and the device's.
void check_prescription(const Node& root, const Prescription& p, const PrescriptionDevice& device);
/// Both, and the prescription's patient against `patient_name`.
Prescription load_prescription(const std::filesystem::path& file, const PrescriptionDevice& device,
                               const std::string& patient_name);

}  // namespace seactl::config
