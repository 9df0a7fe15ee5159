#pragma once

#include <filesystem>
#include <string>

#include "seactl/model/rotary_joint_transfer_function.h"
#include "seactl/model/srpar_platform.h"  // EncoderSpec

namespace seactl {

/// The FourByThree SEA joint 1, Eq. 1 and Table 10 of Ghidini et al.
struct RotaryJoint {
  std::string name;
  double sample_time = 0.0;       ///< [s]
  double motor_inertia = 0.0;     ///< J_m [kg m^2] (motor + harmonic drive, link side)
  double motor_viscous = 0.0;     ///< f_m [N m s/rad]
  double motor_coulomb = 0.0;     ///< C_m [N m], a model mismatch (Sec. 4)
  double spring_stiffness = 0.0;  ///< k [N m/rad]
  double spring_damping = 0.0;    ///< h [N m s/rad]
  double backlash = 0.0;          ///< total backlash width [rad], a model mismatch (Sec. 4)
  double max_torque = 0.0;        ///< |tau| the drive can deliver [N m]
  // The motor behind the torque drive, for backend: epos (CST's per-mille units, README "EPOS
  // backend"); not in the paper, whose current loop is an FPGA's.
  double gear_ratio = 0.0;                   ///< N: motor-shaft turns per turn of theta
  double motor_rated_torque = 0.0;           ///< [N m] at the motor shaft (EPOS 0x6076)
  double motor_torque_constant = 0.0;        ///< K_t [N m/A] at the motor shaft
  double motor_thermal_time_constant = 0.0;  ///< of the winding [s] (the I2t watchdog's)
  EncoderSpec motor_encoder;                 ///< after the harmonic drive
  EncoderSpec link_encoder;                  ///< after the spring
  std::filesystem::path urdf_file;
  std::string joint;  ///< the URDF joint whose child is the link
  std::string link;   ///< the URDF link whose axis inertia is J_l without payload
};

/// Eq. 1's linear parameters of the joint carrying a link of inertia J_l (its motor, its
/// spring): what the tuning rules and the loop analyses take.
inline RotaryJointLinearModel linear_model(const RotaryJoint& j, double link_inertia) {
  return {j.motor_inertia, link_inertia, j.motor_viscous, j.spring_stiffness, j.spring_damping};
}

/// A payload change a run announces: from `time` on, the link inertia is `link_inertia`.
struct PayloadChange {
  double time = 0.0;          ///< [s]
  double link_inertia = 0.0;  ///< J_l = URDF link inertia + the new payload's [kg m^2]
};

/// A payload fixed to the flange (Table 11 disk payloads).
struct Payload {
  std::string name;
  double mass = 0.0;          ///< [kg]
  double axis_inertia = 0.0;  ///< inertia it adds about the joint axis [kg m^2]
};

}  // namespace seactl
