#pragma once

#include <cstdint>

namespace seactl::hal {

/// What only a simulator knows: the plant's true state at the instant the sensors were sampled,
/// and what the actuator did over the sample that just ended. A rig backend offers none, so a
/// figure computed from it is labelled ground truth wherever it is reported.
struct GroundTruth {
  std::uint64_t sample = 0;      ///< plant sample index
  double spring_force = 0.0;     ///< true F_s [N] (SRPAR) or spring torque [N m] (rotary)
  double angle = 0.0;            ///< true ankle phi_l / link q [rad]
  double velocity = 0.0;         ///< true w_l / dq [rad/s]
  double motor_velocity = 0.0;   ///< true w_m [rad/s]
  double current = 0.0;          ///< motor current at the instant [A] (0 for a torque source)
  double max_abs_current = 0.0;  ///< max |i| over the sub-steps of the last sample [A]
  bool current_limited = false;  ///< the drive held its current limit in the last sample
  double current_limited_fraction = 0.0;  ///< share of the last sample at the current limit
  double i2t_load = 0.0;         ///< the drive I2t state, share of its fold-back level (rig drive)
  bool voltage_limited = false;  ///< the drive's winding voltage at the supply (rig drive)
  bool setpoint_rate_limited = false;  ///< the profile acceleration held the set-point back
  std::uint8_t patient_mode = 0;       ///< SRPAR: the simulated patient's mode (1..3); 0: none
  double disturbance_torque = 0.0;     ///< tau_h (SRPAR) or external link torque [N m]
  double patient_stiffness = 0.0;      ///< SRPAR: K_h of the patient's current mode [N m/rad]
  double patient_damping = 0.0;        ///< SRPAR: C_h of the patient's current mode [N m s/rad]
};

}  // namespace seactl::hal
