#pragma once

#include <cstdint>
#include <string_view>

#include "seactl/hal/hardware_component.h"

namespace seactl::hal {

/// What the drive regulates.
enum class DriveMode : std::uint8_t {
  kVelocity,  ///< command is motor velocity [rad/s] (EPOS profile velocity mode)
  kTorque,    ///< command is motor torque [N m]
};

/// The CiA 402 power states that matter to the controller, folded to four.
enum class DriveState : std::uint8_t {
  kDisabled,         ///< no torque (switch-on disabled / ready to switch on / switched on)
  kEnabled,          ///< operation enabled: the command is applied
  kQuickStopActive,  ///< ramping to standstill, then holding it; commands are ignored
  kFault,            ///< fault (reaction done): no torque until reset_fault() and enable()
};

constexpr std::string_view to_string(DriveState s) {
  switch (s) {
    case DriveState::kDisabled:
      return "disabled";
    case DriveState::kEnabled:
      return "enabled";
    case DriveState::kQuickStopActive:
      return "quick stop";
    case DriveState::kFault:
      return "fault";
  }
  return "unknown";
}

struct DriveCommand {
  double value = 0.0;  ///< [rad/s] or [N m], per mode()
};

struct DriveStatus {
  DriveState state = DriveState::kDisabled;
  std::uint32_t fault_code = 0;  ///< device-specific (EPOS error code); 0 = none
  bool command_limited = false;  ///< the last command exceeded the drive's own limit
  double velocity = 0.0;         ///< measured motor velocity [rad/s]
  double torque = 0.0;           ///< motor torque K_t i [N m]
  double current = 0.0;          ///< motor current [A]
  std::uint64_t sample = 0;      ///< index of the sample the status belongs to
};

/// A motor drive. All methods but the lifecycle ones are real-time safe: enable(), disable(),
/// quick_stop() and reset_fault() only request a state change, the drive performs it.
class Drive : public HardwareComponent {
 public:
  using HardwareComponent::HardwareComponent;

  virtual DriveMode mode() const = 0;
  /// |command| beyond which the drive limits on its own (e.g. EPOS max profile velocity).
  virtual double command_limit() const = 0;

  virtual HalStatus read(DriveStatus& status) = 0;
  /// A non-finite command is rejected with kInvalidCommand and never applied.
  virtual HalStatus write(const DriveCommand& command) = 0;

  virtual HalStatus enable() = 0;
  virtual HalStatus disable() = 0;
  virtual HalStatus quick_stop() = 0;
  virtual HalStatus reset_fault() = 0;
};

}  // namespace seactl::hal
