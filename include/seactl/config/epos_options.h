#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace seactl::config {

/// Which maxon controller the EPOS backend talks to: its operating mode, analog-input object and
/// velocity unit differ (README, rig-PC guide).
enum class EposDevice : std::uint8_t {
  kEpos4,  ///< Cyclic Synchronous Velocity (9), analog input 0x3160:01, velocity unit by 0x60A9
  kEpos2,  ///< Profile Velocity (3), analog input 0x207C:01, velocity in rpm
};
constexpr std::string_view to_string(EposDevice d) {
  return d == EposDevice::kEpos4 ? "epos4" : "epos2";
}

/// How the motor encoder's zero is set before any closed loop runs (CiA 402 homing mode 6;
/// README, "Homing"). The ankle angle comes from the encoder and the potentiometer (Eq. 6), and
/// an incremental encoder's zero at boot is wherever the motor stood.
enum class EposHomingMethod : std::uint8_t {
  /// 0x6098 = 37 (EPOS4) / 35 (EPOS2), "actual position": the operator has placed the platform
  /// at neutral (phi_l = 0), and the position there becomes the zero. Nothing moves.
  kActualPosition,
  /// 0x6098 = -4, "current threshold negative speed": the drive runs toward the lower hard stop
  /// until its current reaches 0x30B2 (EPOS4) / 0x2080 (EPOS2), then moves back to neutral by
  /// the home offset 0x607C derived from the stop's angle. The platform must be unloaded.
  kCurrentThresholdNegative,
  /// 0x6098 = -3: the same toward the upper hard stop.
  kCurrentThresholdPositive,
  /// No homing: the drive's position counter is taken as it is (a drive homed earlier and not
  /// power-cycled since). The plausibility check alone guards it.
  kNone,
};
constexpr std::string_view to_string(EposHomingMethod m) {
  switch (m) {
    case EposHomingMethod::kActualPosition:
      return "actual_position";
    case EposHomingMethod::kCurrentThresholdNegative:
      return "current_threshold_negative";
    case EposHomingMethod::kCurrentThresholdPositive:
      return "current_threshold_positive";
    case EposHomingMethod::kNone:
      return "none";
  }
  return "unknown";
}

/// `epos.homing`: the method and the drive's homing parameters, in the ankle's SI units (the
/// backend converts them to increments, velocity units and mA through the platform).
struct EposHomingOptions {
  EposHomingMethod method = EposHomingMethod::kActualPosition;
  /// The ankle angle at the hard stop [rad]; unset: the URDF limit on the method's side.
  std::optional<double> stop_angle;
  double search_speed = 0.05;      ///< [rad/s] of the ankle toward the stop (0x6099:01)
  double zero_speed = 0.1;         ///< [rad/s] of the ankle back to neutral (0x6099:02)
  double acceleration = 0.5;       ///< [rad/s^2] of the ankle (0x609A)
  double current_threshold = 1.2;  ///< [A] that marks the hard stop (0x30B2 / 0x2080)
  double timeout = 30.0;           ///< [s] homing must be attained within this
};

/// `epos.home_check`: what the rig must look like after homing, before the drive is enabled.
/// Over `window` seconds of SYNCs with the drive switched on but not enabled: the ankle angle
/// phi_l from the encoder and the potentiometer within the URDF limits, the spring force small
/// (no load on the platform) and the ankle still.
struct EposHomeCheckOptions {
  double window = 0.1;           ///< [s] of samples the check looks at
  double max_rest_force = 20.0;  ///< [N] max |F_s| over the window
  double max_motion = 0.005;     ///< [rad] max - min of phi_l over the window
};

/// `epos.restart_after_power_cycle`: what the run session does after the safe stop that a drive
/// power cycle (its boot-up message in the loop) caused. Off by default (max_restarts 0).
struct EposPowerCycleRestartOptions {
  int max_restarts = 0;  ///< restarts per run; 0: a power cycle ends the run
  double hold = 1.0;     ///< [s] the ankle must stay at rest (home check) before re-enabling
  double ramp = 1.0;     ///< [s] the reference blends from the measured pose to the profile
};

/// The `epos:` section of a run file with `backend: epos`. Times in milliseconds as the objects
/// hold them (0x1016, 0x1017).
struct EposOptions {
  std::string bus;           ///< "unix:PATH" (a canhub) or "socketcan:IFACE"
  int node_id = 1;           ///< the drive's CANopen node-ID (1..127)
  int master_node_id = 127;  ///< the controller's heartbeat producer ID
  EposDevice device = EposDevice::kEpos4;
  /// The drive's device description (an EDS or DCF, CiA 306; EPOS Studio exports it), resolved
  /// against the run file; empty: the built-in table of `device` (hal/epos/epos_device_tables.h).
  /// Every object the master writes is checked against it before anything is sent.
  std::string device_description;
  /// EPOS4 0x60A9 velocity notation: the unit of 0x60FF/0x606C is 10^n rpm (n = 0, -1, -2, -3).
  /// -1 keeps every velocity the SRPAR sends inside maxon's literal ranges (epos_startup.h).
  int velocity_notation = -1;
  /// 0x6085 [rad/s^2 of the motor]: the ramp of every quick stop, the drive's own on a lost
  /// heartbeat included. Unset: the platform's drive.quick_stop_deceleration (SRPAR), or what
  /// the joint's torque limit makes on its motor inertia (rotary joint).
  std::optional<double> quick_stop_deceleration;
  /// Set by the loader, not a key: the run file's RunConfig::plant_hash, which a virtual drive
  /// must name to be taken (a real drive names none).
  std::string plant_hash;
  /// Set by the loader, not a key: the supervisor's watchdogs only report (the paper's idealized
  /// drive), so the drive must be the seactl virtual drive simulating this run file's plant;
  /// the master refuses any other at boot.
  bool require_virtual_drive = false;
  /// Set by the loader, not a key: supervisor.standstill_velocity [rad/s of the motor], below
  /// which a quick stop during the start-up (homing) has come to rest.
  double standstill_velocity = 1.0;
  int sdo_timeout_ms = 50;
  int sdo_retries = 2;
  int boot_timeout_ms = 2000;  ///< wait for the boot-up message after an NMT reset
  int boot_attempts = 3;
  int heartbeat_producer_ms = 10;        ///< the controller's heartbeat
  int drive_heartbeat_consumer_ms = 50;  ///< the drive's 0x1016:01 time for it (0x6007 acts)
  int drive_heartbeat_ms = 10;           ///< the drive's 0x1017
  int heartbeat_timeout_ms = 50;         ///< the controller's consumer time for the drive
  /// A TPDO counts for a SYNC only if it arrives within this window after it (CiA 301 0x1007).
  int sync_window_us = 800;
  /// Simulated clock only: the SYNC window, waited for in lock-step (the loop runs as fast as
  /// the drive answers).
  int lockstep_window_ms = 200;
  /// `emergency_stop_input.bit`: the operator's emergency-stop switch on a digital input of the
  /// drive, wired normally closed (the bit is 1 while the switch is released and its circuit
  /// intact): bit 16-31 of 0x60FD (EPOS4) or 0-15 of 0x2071:01 (EPOS2), read every cycle in
  /// TPDO3. Unset: no switch on the drive.
  std::optional<int> emergency_stop_bit;
  EposHomingOptions homing;
  EposHomeCheckOptions home_check;
  EposPowerCycleRestartOptions restart_after_power_cycle;
};

}  // namespace seactl::config
