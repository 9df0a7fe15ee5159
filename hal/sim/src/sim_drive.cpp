#include "seactl/hal/sim/sim_drive.h"

#include <cmath>

namespace seactl::hal::sim {

HalStatus SimDrive::read(DriveStatus& s) {
  if (!active()) return HalStatus::kNotActive;
  s.state = state_;
  s.fault_code = fault_code_;
  s.command_limited = limited_;
  s.velocity = velocity_;
  s.torque = torque_;
  s.current = current_;
  s.sample = sample_;
  return state_ == DriveState::kFault ? HalStatus::kDeviceFault : HalStatus::kOk;
}

HalStatus SimDrive::write(const DriveCommand& c) {
  if (!active()) return HalStatus::kNotActive;
  if (!std::isfinite(c.value)) return HalStatus::kInvalidCommand;  // keep the last valid one
  limited_ = std::abs(c.value) > limit_;
  command_ = limited_ ? std::copysign(limit_, c.value) : c.value;
  return HalStatus::kOk;
}

HalStatus SimDrive::enable() {
  if (!active()) return HalStatus::kNotActive;
  if (state_ == DriveState::kFault) return HalStatus::kDeviceFault;
  if (state_ == DriveState::kDisabled) command_ = 0.0;  // no jump on power-up
  state_ = DriveState::kEnabled;
  return HalStatus::kOk;
}

HalStatus SimDrive::disable() {
  if (!active()) return HalStatus::kNotActive;
  if (state_ != DriveState::kFault) state_ = DriveState::kDisabled;
  return HalStatus::kOk;
}

HalStatus SimDrive::quick_stop() {
  if (!active()) return HalStatus::kNotActive;
  if (state_ == DriveState::kEnabled) state_ = DriveState::kQuickStopActive;
  return state_ == DriveState::kFault ? HalStatus::kDeviceFault : HalStatus::kOk;
}

HalStatus SimDrive::reset_fault() {
  if (!active()) return HalStatus::kNotActive;
  if (state_ == DriveState::kFault) {
    state_ = DriveState::kDisabled;
    fault_code_ = 0;
  }
  return HalStatus::kOk;
}

void SimDrive::inject_fault(std::uint32_t code) {
  state_ = DriveState::kFault;
  fault_code_ = code;
}

void SimDrive::set_measurements(double velocity, double torque, double current,
                                std::uint64_t sample) {
  velocity_ = velocity;
  torque_ = torque;
  current_ = current;
  sample_ = sample;
}

HalStatus SimDrive::on_activate() {
  state_ = DriveState::kDisabled;
  command_ = 0.0;
  return HalStatus::kOk;
}

HalStatus SimDrive::on_deactivate() {
  if (state_ != DriveState::kFault) state_ = DriveState::kDisabled;
  return HalStatus::kOk;
}

HalStatus SimDrive::on_error() {
  state_ = DriveState::kDisabled;
  fault_code_ = 0;
  return HalStatus::kOk;
}

}  // namespace seactl::hal::sim
