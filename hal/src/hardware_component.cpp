#include "seactl/hal/hardware_component.h"

namespace seactl::hal {

HalStatus HardwareComponent::configure() {
  if (state_ != LifecycleState::kUnconfigured) return HalStatus::kInvalidTransition;
  const HalStatus s = on_configure();
  state_ = s == HalStatus::kOk ? LifecycleState::kInactive : LifecycleState::kError;
  return s;
}

HalStatus HardwareComponent::activate() {
  if (state_ != LifecycleState::kInactive) return HalStatus::kInvalidTransition;
  const HalStatus s = on_activate();
  state_ = s == HalStatus::kOk ? LifecycleState::kActive : LifecycleState::kError;
  return s;
}

HalStatus HardwareComponent::deactivate() {
  if (state_ != LifecycleState::kActive) return HalStatus::kInvalidTransition;
  const HalStatus s = on_deactivate();
  state_ = s == HalStatus::kOk ? LifecycleState::kInactive : LifecycleState::kError;
  return s;
}

HalStatus HardwareComponent::recover() {
  if (state_ != LifecycleState::kError) return HalStatus::kInvalidTransition;
  const HalStatus s = on_error();
  if (s == HalStatus::kOk) state_ = LifecycleState::kUnconfigured;
  return s;
}

}  // namespace seactl::hal
