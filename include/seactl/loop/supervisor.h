#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <string_view>

#include "seactl/hal/drive.h"
#include "seactl/hal/hal_status.h"
#include "seactl/loop/loop_watchdogs.h"
#include "seactl/telemetry/telemetry_types.h"

namespace seactl::loop {

/// Why the supervisor stopped the rig (bits, so several can latch in one cycle).
enum FaultFlag : std::uint32_t {
  kFaultAnkleAngle = 1u << 0,    ///< ankle (link) angle outside the URDF limits
  kFaultMotorSpeed = 1u << 1,    ///< measured motor speed above its limit
  kFaultSpringForce = 1u << 2,   ///< spring force (joint torque) above its limit
  kFaultStaleEncoder = 1u << 3,  ///< the motor encoder stopped producing new samples
  kFaultStalePotentiometer = 1u << 4,
  kFaultStaleDrive = 1u << 5,
  kFaultNonFiniteCommand = 1u << 6,  ///< the control law produced NaN or inf
  kFaultCommandLimit = 1u << 7,      ///< the control law asked for more than the limit
  kFaultDrive = 1u << 8,             ///< the drive reports a fault
  kFaultHal = 1u << 9,               ///< a HAL read or write failed
  kFaultSensorRange = 1u << 10,      ///< a sensor at its rail (e.g. potentiometer end stop)
  kFaultNonFiniteMeasurement = 1u << 11,
  kFaultOverrun = 1u << 12,   ///< too many consecutive deadline overruns
  kStopRequested = 1u << 13,  ///< a signal, an operator stop or the end of the run: not a fault
  kFaultStaleLinkEncoder = 1u << 14,  ///< the link encoder stopped producing new samples
  // The watchdogs of a loop that runs but misbehaves (loop_watchdogs.h).
  kFaultCurrentRms = 1u << 15,   ///< the motor current's RMS over its window above the limit
  kFaultI2t = 1u << 16,          ///< the winding's I2t load near the drive's fold-back
  kFaultOscillation = 1u << 17,  ///< the command's power above the cut-off: a limit cycle
  kFaultTracking = 1u << 18,     ///< the force (position) error beyond its bound too long
  /// The operator's emergency-stop switch reads open: pressed, or its circuit broken.
  kFaultEmergencyStop = 1u << 19,
  kFaultStaleEmergencyStop = 1u << 20,  ///< the emergency-stop input stopped producing samples
  // The prescription's limits (a therapist's, narrower than the device's: prescription.h).
  kFaultRangeOfMotion = 1u << 21,      ///< ankle (link) angle outside the prescribed range
  kFaultInteractionTorque = 1u << 22,  ///< |J F_s| (|tau_s|) above the prescribed torque
  kFaultAnkleSpeed = 1u << 23,         ///< |w_l| (|dq|) above the prescribed speed
};

/// Text of the lowest set flag.
std::string_view fault_name(std::uint32_t flags);

/// How the supervisor stops the rig for a fault, from the kindest to the hardest.
enum class StopKind : std::uint8_t {
  kNone = 0,
  /// Force control to zero: the force law runs on with its reference ramped to zero, so the
  /// spring lets go of the ankle and the platform follows it; at rest at zero force the quick
  /// stop (from rest) and disable follow; past its timeout the quick stop follows anyway.
  kCompliant = 1,
  /// The rotary joint's controlled stop: its cascade brings the link to rest on a bounded
  /// deceleration (the trajectory's), then the quick stop (torque off) and disable follow; past
  /// its timeout the quick stop follows anyway. A torque drive's own quick stop only removes
  /// the torque, and the joint coasts on from the speed it had.
  kBraking = 2,
  /// The drive's quick stop: zero motor velocity on its ramp (a torque drive: zero torque), then
  /// disable. The spring holds the ankle where the fault found it.
  kQuick = 3,
  /// Disable at once (the drive is faulted or unreachable: a quick stop cannot be relied on).
  kDisable = 4,
};
std::string_view to_string(StopKind k);

/// The stop each fault gets, and why (docs/safety.md prints this table): the fault's flag, the
/// stop on a rig whose controller can release the force (the SRPAR's force laws), the stop on a
/// rig whose controller brakes (the rotary joint's cascade), and the reasons.
struct FaultStopRule {
  std::uint32_t flag;
  StopKind stop;
  std::string_view reason;
  StopKind braking_stop;
  /// Why the braking rig stops otherwise; empty where `reason` says it for both.
  std::string_view braking_reason;
};
/// Every FaultFlag with its stop. Faults that leave the force sensing and the force law
/// trustworthy get the compliant stop (a braking rig: the braking stop where nothing pushes on
/// the link, else the quick stop); a sensor, a law or a timing that cannot be trusted gets the
/// quick stop; a drive that cannot take commands is disabled.
std::span<const FaultStopRule> fault_stop_table();
/// The hardest stop any of `flags` asks for: the table's `stop`, or its `braking_stop` on a rig
/// whose controlled stop is braking. A rig with no controlled stop (open loop, a controller
/// that can neither release nor brake) turns kCompliant and kBraking into kQuick.
StopKind stop_for(std::uint32_t flags, bool controlled_stop_available, bool braking = false);

/// The controlled stop's settings: the SRPAR's compliant stop (supervisor.compliant_stop) or
/// the rotary joint's braking stop (supervisor.braking_stop).
struct CompliantStopLimits {
  /// The controller can do the rig's controlled stop: release the force (SrparController) or
  /// brake (RotaryJointController's cascade, `braking`).
  bool available = false;
  bool braking = false;      ///< the controlled stop is the braking stop (rotary joint)
  double ramp_time = 0.5;    ///< compliant: the force reference's ramp to zero [s]
  double timeout = 3.0;      ///< from the fault to the quick stop if not at rest by then [s]
  double rest_force = 10.0;  ///< compliant: |F_s| [N] below which the spring has let go
  /// braking: |link velocity| [rad/s] (the estimator's) below which the link is at rest ...
  double rest_velocity = 0.05;
  /// ... for this long [s] without a break: a link that swings on its spring crosses zero
  /// velocity twice a period, but stays below the rest velocity for a quarter of one only at rest
  double rest_dwell = 0.0;
};

/// The therapist's limits for the patient strapped in (the run's prescription file; the rotary
/// joint: the task's prescription), checked beside the device's: each only narrows the
/// device's own.
struct PrescriptionLimits {
  double angle_lower = -std::numeric_limits<double>::infinity();  ///< range of motion [rad]
  double angle_upper = std::numeric_limits<double>::infinity();   ///< [rad]
  /// |F_s| [N] above which the interaction torque J F_s exceeds the prescribed torque: the
  /// torque the spring applies to the foot plate, the one interaction torque the rig measures.
  /// The rotary joint: |tau_s| [N m].
  double spring_force = std::numeric_limits<double>::infinity();
  double ankle_speed = std::numeric_limits<double>::infinity();  ///< |w_l| (|dq|) [rad/s]
};

struct SupervisorLimits {
  double angle_lower = 0.0;          ///< [rad], URDF
  double angle_upper = 0.0;          ///< [rad], URDF
  double motor_speed = 0.0;          ///< |w_m| [rad/s]
  double spring_force = 0.0;         ///< |F_s| [N] (SRPAR: URDF effort / J) or |tau_s| [N m]
  double command = 0.0;              ///< |command| let through to the drive
  int stale_cycles = 2;              ///< a sensor not advancing for more cycles than this is stale
  int stop_timeout_cycles = 200;     ///< quick stop allowed this long before the drive is disabled
  double standstill_velocity = 1.0;  ///< |w_m| [rad/s] below which the quick stop is complete
  /// What the tracking watchdog watches: the force error (SRPAR force laws), the position
  /// error (the rotary joint's cascade), or nothing (open loop).
  enum class Tracking : std::uint8_t { kNone, kForce, kPosition } tracking = Tracking::kNone;
  WatchdogLimits watchdogs;
  CompliantStopLimits compliant;
  /// The prescription's limits (none unless a prescription is given: a test).
  PrescriptionLimits prescription;
};

/// What the supervisor saw this cycle.
struct SupervisorObservation {
  hal::HalStatus encoder_status = hal::HalStatus::kOk;
  std::uint64_t encoder_sample = 0;
  hal::HalStatus potentiometer_status = hal::HalStatus::kOk;  ///< kOk when the rig has none
  std::uint64_t potentiometer_sample = 0;
  bool has_potentiometer = false;
  hal::HalStatus link_encoder_status = hal::HalStatus::kOk;  ///< kOk when the rig has none
  std::uint64_t link_encoder_sample = 0;
  bool has_link_encoder = false;
  hal::HalStatus emergency_stop_status = hal::HalStatus::kOk;  ///< kOk when the rig has none
  std::uint64_t emergency_stop_sample = 0;
  bool emergency_stop_released = true;
  bool has_emergency_stop = false;
  hal::HalStatus drive_status = hal::HalStatus::kOk;
  hal::DriveStatus drive;
  double angle = 0.0;           ///< ankle / link angle [rad]
  double velocity = 0.0;        ///< ankle / link velocity, the estimator's [rad/s]
  double spring_force = 0.0;    ///< [N] or [N m]
  double force_error = 0.0;     ///< F_d - F_s [N] (SRPAR) / tau_d - tau_s [N m]
  double position_error = 0.0;  ///< q_d - q [rad] (the rotary joint's)
};

/// What the loop must do to the drive this cycle.
struct SupervisorAction {
  double command = 0.0;     ///< to write (0 while stopping; the law's during a compliant stop)
  bool quick_stop = false;  ///< call drive.quick_stop() (once, on entering the stop)
  bool disable = false;     ///< call drive.disable()
};

/// The force law's reference scale during a compliant stop: s from 1 to 0 on a half cosine
/// over the ramp (no step in s or in its rate at either end), and ds/dt for the feedforward.
struct ForceRelease {
  double scale = 1.0;
  double scale_rate = 0.0;  ///< [1/s]
};

/// The safety supervisor: limits from the URDF and the configuration, a staleness watchdog on
/// every sensor, a NaN/inf guard on the command, drive faults and HAL errors, and the watchdogs
/// of a loop that misbehaves (current RMS, I2t, a buzzing command, a lost reference). Any of them
/// latches a safe stop of the kind the fault asks for (fault_stop_table): the compliant stop
/// (the law's reference to zero, then rest), or zero command at once with the drive's quick stop
/// (a velocity drive ramps to standstill), then disable when stopped or after the timeout. A
/// fault that asks for a harder stop than the one under way turns it into that one. A latched
/// stop needs reset().
/// Checks are pure arithmetic on the cycle's observation: real-time safe.
class Supervisor {
 public:
  explicit Supervisor(const SupervisorLimits& limits);

  /// Start of cycle `cycle`, before the control law.
  void observe(std::uint64_t cycle, const SupervisorObservation& o);
  /// After the control law: the proposed command becomes the action for the drive.
  /// `feedforward`: the part of the command fed forward from a known reference
  /// (RigControlOutput::command_feedforward), left out of the limit-cycle watchdog.
  SupervisorAction act(double proposed_command, double measured_motor_velocity,
                       double feedforward = 0.0);
  /// A stop that is not a fault (signal, operator, end of run); latched at the next observe().
  void request_stop() { stop_requested_ = true; }
  /// A fault found outside the supervisor's own checks (e.g. the executor's overrun policy).
  void report(std::uint32_t flags) { latch(flags); }

  telemetry::SupervisorState state() const { return state_; }
  bool running() const { return state_ == telemetry::SupervisorState::kRunning; }
  bool stopped() const { return state_ == telemetry::SupervisorState::kStopped; }
  std::uint32_t faults() const { return faults_; }
  std::uint32_t first_faults() const { return first_faults_; }
  /// What the last observe() found wrong now (what a reset() waits for to clear).
  std::uint32_t active_faults() const { return active_; }
  std::uint64_t fault_cycle() const { return fault_cycle_; }
  /// The stop under way or done (kNone while running), and the one the first fault asked for
  /// (they differ when a harder fault came during a compliant stop, or its timeout passed).
  StopKind stop_kind() const { return stop_kind_; }
  StopKind first_stop_kind() const { return first_stop_kind_; }
  /// The cycle the quick stop (or disable) began: the fault's, or a compliant stop's end.
  std::uint64_t quick_stop_cycle() const { return quick_stop_cycle_; }
  /// True if a controlled (compliant or braking) stop ended in the quick stop because its
  /// timeout passed.
  bool compliant_timed_out() const { return compliant_timed_out_; }
  /// The controlled stop's time from the fault to rest (at zero force: compliant) [s] (0 unless
  /// it got there).
  double compliant_release_time() const { return release_time_; }
  /// What the controller's force reference is scaled by this cycle: 1 running, the ramp while
  /// releasing, 0 stopping or stopped (nothing is asked of the law).
  ForceRelease force_release() const;
  /// Whether the controller is to brake this cycle (the braking stop under way).
  bool braking() const {
    return state_ == telemetry::SupervisorState::kReleasing && stop_kind_ == StopKind::kBraking;
  }
  /// The most cycles any watched sample went without advancing while the loop was watching
  /// (what limits_.stale_cycles bounds): how close the run came to a staleness stop.
  std::uint64_t longest_stale() const { return longest_stale_; }
  /// The highest each watchdog's quantity came: how close the run came to those stops.
  const WatchdogPeaks& watchdog_peaks() const { return watchdogs_.peaks(); }
  const SupervisorLimits& limits() const { return limits_; }
  /// From kStopped back to running, only if the cause is gone (limits back in range, sensors
  /// fresh, drive not faulted). Returns false otherwise.
  /// After the owner restarted the hardware that latched the stop (a drive power cycle: boot,
  /// configure, home check, enable, all outside the loop): the cause went with the device's own
  /// restart, so the stop clears as reset() would, and the next observe() judges the restarted
  /// rig afresh. Returns false unless stopped.
  bool restart_after_hardware_restart();
  bool reset();

 private:
  void latch(std::uint32_t flags);
  void begin_quick_stop();
  /// The checks of a command the law proposes (finite, within the limit, not buzzing): the
  /// fault to latch, or 0. A running loop's watchdog trips are recorded even in report mode.
  std::uint32_t check_command(double proposed, double feedforward);
  void watch(std::uint64_t cycle, std::uint64_t sample, std::uint64_t& last_sample,
             std::uint64_t& last_advance, std::uint32_t flag);

  SupervisorLimits limits_;
  LoopWatchdogs watchdogs_;
  telemetry::SupervisorState state_ = telemetry::SupervisorState::kRunning;
  std::uint32_t faults_ = 0, first_faults_ = 0, active_ = 0;
  std::uint64_t cycle_ = 0, fault_cycle_ = 0, quick_stop_cycle_ = 0;
  std::uint64_t longest_stale_ = 0;
  std::uint64_t stop_cycles_ = 0;
  bool quick_stop_sent_ = false;
  StopKind stop_kind_ = StopKind::kNone, first_stop_kind_ = StopKind::kNone;
  bool compliant_timed_out_ = false;
  double release_time_ = 0.0;
  double spring_force_ = 0.0;      ///< the last observation's, for the compliant stop's rest test
  double velocity_ = 0.0;          ///< the last observation's link velocity, the braking stop's
  std::uint64_t rest_cycles_ = 0;  ///< the braking stop's: cycles at rest without a break
  std::uint64_t enc_sample_ = 0, enc_advance_ = 0, pot_sample_ = 0, pot_advance_ = 0,
                link_sample_ = 0, link_advance_ = 0, drv_sample_ = 0, drv_advance_ = 0,
                estop_sample_ = 0, estop_advance_ = 0;
  bool watching_ = false;
  bool stop_requested_ = false;
};

}  // namespace seactl::loop
