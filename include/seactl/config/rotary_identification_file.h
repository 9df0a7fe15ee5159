#pragma once

#include <filesystem>
#include <string>

#include "seactl/identification/drive_response_fit.h"
#include "seactl/model/rotary_joint.h"

namespace seactl::config {

/// What `design tune --identified` takes from a rotary joint's identification
/// (`seactl identify --out ID.yaml` on a rotary run file, `rig: fourbythree_joint`): the link
/// as measured, its payload mounted. Issue 21, item 2.
struct RotaryIdentificationFile {
  std::filesystem::path file;
  std::string payload;                      ///< the payload it was measured with (its name)
  identification::Estimate link_inertia;    ///< J_l [kg m^2]
  identification::Estimate spring_damping;  ///< h [N m s/rad]
  identification::Estimate backlash;        ///< total width [rad]
  /// The motor's side, where the file has it (`motor:`, written since the motor fit):
  /// J_m, f_m and C_m.
  bool has_motor = false;
  identification::Estimate motor_inertia;  ///< J_m [kg m^2]
  identification::Estimate motor_viscous;  ///< f_m [N m s/rad]
  identification::Estimate motor_coulomb;  ///< C_m [N m]
};

/// Loads and checks a rotary joint's identification for `joint` (its sample time must be the
/// joint's). A file of another kind or of the SRPAR, or a number out of its range, is a
/// ConfigError naming the file and the field.
RotaryIdentificationFile load_rotary_identification(const std::filesystem::path& file,
                                                    const RotaryJoint& joint);

}  // namespace seactl::config
