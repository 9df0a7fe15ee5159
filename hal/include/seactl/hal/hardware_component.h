#pragma once

#include <string>
#include <string_view>

#include "seactl/hal/hal_status.h"

namespace seactl::hal {

/// Lifecycle states, after ros2_control's hardware components.
enum class LifecycleState : std::uint8_t { kUnconfigured, kInactive, kActive, kError };

constexpr std::string_view to_string(LifecycleState s) {
  switch (s) {
    case LifecycleState::kUnconfigured:
      return "unconfigured";
    case LifecycleState::kInactive:
      return "inactive";
    case LifecycleState::kActive:
      return "active";
    case LifecycleState::kError:
      return "error";
  }
  return "unknown";
}

/// A piece of hardware with a lifecycle:
///
///   unconfigured --configure--> inactive --activate--> active
///        ^                        ^    <--deactivate--'  |
///        '------ recover ------ error <-----(fault)------'
///
/// configure/activate/deactivate/recover may block and allocate (SDO set-up, opening devices):
/// they run outside the real-time loop. The derived classes' read()/write() are real-time safe
/// and return a HalStatus.
class HardwareComponent {
 public:
  explicit HardwareComponent(std::string name) : name_(std::move(name)) {}
  virtual ~HardwareComponent() = default;
  HardwareComponent(const HardwareComponent&) = delete;
  HardwareComponent& operator=(const HardwareComponent&) = delete;

  const std::string& name() const { return name_; }
  LifecycleState state() const { return state_; }
  bool active() const { return state_ == LifecycleState::kActive; }

  HalStatus configure();
  HalStatus activate();
  HalStatus deactivate();
  /// From kError back to kUnconfigured, after on_error() has made the device safe.
  HalStatus recover();
  /// Enter kError (a fault seen by the owner or by the component itself). Real-time safe.
  void mark_error() { state_ = LifecycleState::kError; }

 protected:
  virtual HalStatus on_configure() { return HalStatus::kOk; }
  virtual HalStatus on_activate() { return HalStatus::kOk; }
  virtual HalStatus on_deactivate() { return HalStatus::kOk; }
  virtual HalStatus on_error() { return HalStatus::kOk; }

 private:
  std::string name_;
  LifecycleState state_ = LifecycleState::kUnconfigured;
};

}  // namespace seactl::hal
