#pragma once

#include <cstdint>

#include "seactl/model/operation_mode.h"
#include "seactl/model/srpar_platform.h"

namespace seactl::hal::sim {

/// How the drive's power stage behaves this sample.
enum class PowerStage : std::uint8_t {
  kVelocityLoop,  ///< the drive regulates the motor velocity to the set-point
  kOff,           ///< no current (disabled or faulted); the drive's integrators are cleared
};

/// The simulated SRPAR-human physics with a velocity drive, one sample at a time: what the
/// backend and the tests see, whichever drive model is inside (the paper's idealized velocity PI
/// of Eq. 3, or the rig-like current and velocity loops of a real EPOS).
class SrparPhysics {
 public:
  virtual ~SrparPhysics() = default;

  /// The mode's ankle parameters take effect from the next step; positions and velocities carry
  /// over (the patient changes, the platform does not jump).
  virtual void set_mode(OperationMode mode) = 0;
  virtual OperationMode mode() const = 0;
  /// Advances one sample T_s with the velocity set-point and the patient torque held.
  virtual void step(double velocity_setpoint, double patient_torque, PowerStage stage) = 0;

  // Ground truth.
  virtual double spring_force() const = 0;       ///< F_s [N]
  virtual double spring_deflection() const = 0;  ///< X_w - X_l [m]
  virtual double motor_angle() const = 0;        ///< phi_m [rad]
  virtual double motor_velocity() const = 0;     ///< w_m [rad/s]
  virtual double ankle_angle() const = 0;        ///< phi_l [rad]
  virtual double ankle_velocity() const = 0;     ///< w_l [rad/s]
  virtual double current() const = 0;            ///< motor current at the end of the step [A]
  virtual double max_abs_current() const = 0;    ///< max |i| over the step [A]
  /// Share of the last step during which the drive held its current limit, in [0, 1].
  virtual double current_limited_fraction() const = 0;
  bool current_limited() const { return current_limited_fraction() > 0.0; }
  /// The drive's I2t state: the winding's mean-square current over its thermal time constant,
  /// as a share of the rated current squared (1: at the fold-back level). 0 for the paper model.
  virtual double i2t_load() const { return 0.0; }
  /// The drive's other limits in the last step (the rig model; the paper model has neither):
  /// the winding voltage at the supply, the set-point held back by the profile acceleration.
  virtual bool voltage_limited() const { return false; }
  virtual bool setpoint_rate_limited() const { return false; }
  /// The motor velocity as the drive measures it (from encoder counts in the rig model).
  virtual double drive_measured_velocity() const { return motor_velocity(); }

  virtual double sample_time() const = 0;
  virtual const SrparPlatform& platform() const = 0;
};

}  // namespace seactl::hal::sim
