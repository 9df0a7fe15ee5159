#pragma once

#include <cstdint>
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

/// The `epos:` section of a run file with `backend: epos`. Times in milliseconds as the objects
/// hold them (0x1016, 0x1017).
struct EposOptions {
  std::string bus;           ///< "unix:PATH" (a canhub) or "socketcan:IFACE"
  int node_id = 1;           ///< the drive's CANopen node-ID (1..127)
  int master_node_id = 127;  ///< the controller's heartbeat producer ID
  EposDevice device = EposDevice::kEpos4;
  /// EPOS4 0x60A9 velocity notation: the unit of 0x60FF/0x606C is 10^n rpm (n = 0, -1, -2, -3).
  int velocity_notation = -3;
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
};

}  // namespace seactl::config
