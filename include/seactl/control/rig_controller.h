#pragma once

#include <cstdint>
#include <string_view>

#include "seactl/model/operation_mode.h"

namespace seactl {

/// Which control law a run uses (the run file's `controller.type`, typed at load).
enum class ControllerType : std::uint8_t {
  kOpenLoop,  ///< a command profile straight to the drive
  kRrDmjls,   ///< SRPAR: RR-DMJLS force control (Eq. 46)
  kHinf,      ///< SRPAR: the discretized H-infinity filter
  kCascade,   ///< rotary joint: the PD-PI cascade with tuning-rule gains (Ghidini et al.)
};

constexpr std::string_view to_string(ControllerType t) {
  switch (t) {
    case ControllerType::kOpenLoop:
      return "open_loop";
    case ControllerType::kRrDmjls:
      return "rrdmjls";
    case ControllerType::kHinf:
      return "hinf";
    case ControllerType::kCascade:
      return "cascade";
  }
  return "unknown";
}

/// What the HAL gave the controller this cycle, in SI units. A rig fills what it has: the SRPAR
/// a spring potentiometer, the rotary joint a link encoder.
struct RigReadings {
  double time = 0.0;               ///< [s] since the first cycle: cycle index times T_s
  double motor_angle = 0.0;        ///< motor encoder [rad]
  double motor_velocity = 0.0;     ///< as the drive measures it [rad/s]
  double spring_deflection = 0.0;  ///< SRPAR: potentiometer through its calibration [m]
  double link_angle = 0.0;         ///< rotary joint: link encoder [rad]
  double motor_current = 0.0;      ///< as the drive reports it [A]
  /// Whether each sensor brought a new sample this cycle (its sample counter advanced). False:
  /// the HAL repeated its last reading (a TPDO late or lost on the bus); the estimators then
  /// hold their rates and take the next new sample's difference over the periods between the
  /// two (SampledRate), instead of seeing a stop and a jump.
  bool motor_angle_new = true;
  bool spring_deflection_new = true;
  bool link_angle_new = true;
};

/// What one cycle decided, for the drive, the supervisor and telemetry. The rig-neutral names
/// read as the SRPAR's quantities; the rotary joint's are given beside them.
struct RigControlOutput {
  double command = 0.0;  ///< to the drive: motor velocity [rad/s] or torque [N m]
  /// The part of `command` fed forward from a reference known in advance (a force profile's
  /// rate through the velocity source): commanded motion, not feedback, so the supervisor's
  /// limit-cycle watchdog does not count it (a 5 N chirp to 100 Hz is not a buzz). 0 where the
  /// reference depends on the measurement (the impedance law) or the law has no feedforward.
  /// With a drive compensation (DriveLagCompensator) its share of the command is added: the
  /// motor moves as the design's drive under the command before it.
  double command_feedforward = 0.0;
  double force_reference = 0.0;   ///< SRPAR F_d [N]; rotary: spring-torque reference [N m]
  double spring_force = 0.0;      ///< measured F_s [N]; rotary: spring torque [N m]
  double angle = 0.0;             ///< ankle phi_l / link q [rad], what the limits apply to
  double velocity = 0.0;          ///< w_l / dq, filtered [rad/s]
  double desired_angle = 0.0;     ///< phi_l^d / q^d [rad]
  double desired_velocity = 0.0;  ///< [rad/s]
  double velocity_error = 0.0;    ///< rotary cascade: inner loop's d theta_sp - d theta [rad/s]
  OperationMode mode = OperationMode::kFixed;  ///< SRPAR: the gain row in use
  bool mode_changed = false;
  bool command_limited = false;    ///< the law hit its own output limit
  bool reference_limited = false;  ///< the outer law hit its effort limit
  /// SRPAR: the virtual wall's torque tau_w in F_d (J F_d includes it) [N m]; 0 between walls.
  double wall_torque = 0.0;
  // SRPAR: the patient as the controller estimates it (0 where a controller estimates nothing).
  double ankle_stiffness = 0.0;        ///< K_h-hat [N m/rad] (held unless the ankle moves)
  double ankle_damping = 0.0;          ///< C_h-hat [N m s/rad]
  double ankle_stiffness_bound = 0.0;  ///< sigma_tau / sigma_phi, what the locked rule tests
  /// |dK_h-hat / d tau_h'| times the mode's bound on tau_h', plus K_h-hat's standard error
  /// [N m/rad]: how far the patient's drifting push and the sensor's noise can have moved
  /// K_h-hat (held unless the ankle moves)
  double ankle_stiffness_uncertainty = 0.0;
  double impedance_fit = 0.0;         ///< share of the torque variance the fit explains
  double patient_torque = 0.0;        ///< tau_h-hat of the disturbance observer [N m]
  std::uint8_t ankle_excitation = 0;  ///< AnkleExcitation: 0 none, 1 moving, 2 locked
  bool impedance_confident = false;
  // The rotary joint: its link inertia (0 on the SRPAR).
  double link_inertia = 0.0;           ///< J_l of the payload in place (the schedule) [kg m^2]
  double gain_link_inertia = 0.0;      ///< J_l the cascade's gains are tuned for [kg m^2]
  double link_inertia_estimate = 0.0;  ///< J_l-hat of the estimator [kg m^2]
  bool link_inertia_confident = false;
};

/// A rig's controller as the one rig loop sees it: a plain object with reset() and a step()
/// that takes the cycle's readings and returns a command. No I/O, no clock, and step()
/// allocates nothing (everything is sized in the constructor).
class RigController {
 public:
  virtual ~RigController() = default;
  virtual void reset() = 0;
  /// After the rig was stopped and its hardware restarted (a drive power cycle): start afresh
  /// at `time` without a jump, the reference blended from the pose measured at the first step
  /// to its own profile over `ramp` seconds. Default: reset() only.
  virtual void resume(double time, double ramp) {
    (void)time;
    (void)ramp;
    reset();
  }
  /// The compliant stop (Supervisor, StopKind::kCompliant): whether this controller can bring
  /// its force to zero on a ramp, and the ramp's scale s in [0, 1] (with ds/dt) by which the
  /// next step() multiplies its force reference. A controller that cannot (a position cascade
  /// holding a payload, open loop) says false and the supervisor uses the quick stop.
  virtual bool can_release_force() const { return false; }
  virtual void set_force_release(double scale, double scale_rate) {
    (void)scale;
    (void)scale_rate;
  }
  /// The braking stop (Supervisor, StopKind::kBraking): whether this controller can bring its
  /// rig to rest on its own loop (the rotary joint's cascade), and, each cycle, whether to: from
  /// the first step() told so, the reference leaves its profile for a stop from the measured
  /// state on a bounded deceleration, held at rest once there.
  virtual bool can_brake() const { return false; }
  virtual void set_braking(bool braking) { (void)braking; }
  virtual const RigControlOutput& step(const RigReadings& in) = 0;
  virtual const RigControlOutput& output() const = 0;
  virtual ControllerType type() const = 0;
};

}  // namespace seactl
