#pragma once

#include <cstdint>

#include "seactl/hal/drive.h"

namespace seactl::hal::sim {

/// The drive side of a simulated rig: the CiA 402 state machine folded to four states, command
/// latching and limiting, and fault injection. The plant asks it what to apply each sample.
class SimDrive final : public Drive {
 public:
  SimDrive(std::string name, DriveMode mode, double command_limit)
      : Drive(std::move(name)), mode_(mode), limit_(command_limit) {}

  DriveMode mode() const override { return mode_; }
  double command_limit() const override { return limit_; }

  HalStatus read(DriveStatus& status) override;
  HalStatus write(const DriveCommand& command) override;
  HalStatus enable() override;
  HalStatus disable() override;
  HalStatus quick_stop() override;
  HalStatus reset_fault() override;

  // Simulation side.
  /// The drive trips (as an EPOS does on over-current, following error, ...).
  void inject_fault(std::uint32_t code);
  DriveState power_state() const { return state_; }
  /// The latched command after the drive's own limit.
  double applied_command() const { return command_; }
  void set_measurements(double velocity, double torque, double current, std::uint64_t sample);

 protected:
  HalStatus on_activate() override;
  HalStatus on_deactivate() override;
  HalStatus on_error() override;

 private:
  DriveMode mode_;
  double limit_;
  DriveState state_ = DriveState::kDisabled;
  std::uint32_t fault_code_ = 0;
  double command_ = 0.0;
  bool limited_ = false;
  double velocity_ = 0.0;
  double torque_ = 0.0;
  double current_ = 0.0;
  std::uint64_t sample_ = 0;
};

}  // namespace seactl::hal::sim
