#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "seactl/config/rig_config.h"
#include "seactl/hal/hardware_backend.h"
#include "seactl/hal/sim/rotary_joint_plant.h"
#include "seactl/hal/sim/sim_drive.h"
#include "seactl/hal/sim/sim_sensors.h"

namespace seactl::hal::sim {

/// The FourByThree joint as the loop sees it, simulated: a torque drive (the FPGA current loop,
/// taken as a unit gain as in Sec. 4 of the paper), the motor encoder after the harmonic drive and
/// the link encoder after the spring. A torque drive has no velocity loop to brake with, so its
/// quick stop removes the torque; braking is the supervisor's job with the cascade.
class RotarySimBackend final : public HardwareBackend {
 public:
  RotarySimBackend(const config::RotaryRig& rig, const config::SimOptions& options);

  Drive& drive() override { return drive_; }
  EncoderReader& motor_encoder() override { return motor_encoder_; }
  EncoderReader* link_encoder() override { return &link_encoder_; }
  EmergencyStopInput* emergency_stop_input() override {
    return estop_.has_value() ? &*estop_ : nullptr;
  }
  std::span<HardwareComponent* const> components() override {
    return {components_.data(), estop_.has_value() ? 4u : 3u};
  }
  HalStatus sync() override;
  const GroundTruth* ground_truth() const override { return &truth_; }

  SimDrive& sim_drive() { return drive_; }
  const RotaryJointPlant& plant() const { return plant_; }
  RotaryJointPlant& plant() { return plant_; }
  std::uint64_t sample() const { return sample_; }
  double time() const { return static_cast<double>(sample_) * plant_.sample_time(); }

 private:
  void measure();

  config::SimOptions options_;
  RotaryJointPlant plant_;
  SimDrive drive_;
  SimEncoder motor_encoder_;
  SimEncoder link_encoder_;
  std::optional<SimEmergencyStop> estop_;  // sim.emergency_stop
  std::array<HardwareComponent*, 4> components_;
  std::vector<PayloadChange> payload_changes_;  ///< the run's announced payload changes
  double amperes_per_torque_;                   ///< 1 / (N K_t): joint torque to motor current
  std::size_t next_change_ = 0;
  std::uint64_t sample_ = 0;
  double torque_ = 0.0;
  double tau_ext_ = 0.0;
  std::array<double, 5> commands_{};  ///< the last command_delay + 1 commands written
  struct Measured {
    double theta, q, velocity, torque;
  };
  Measured previous_{};
  bool have_previous_ = false;
  GroundTruth truth_;
};

}  // namespace seactl::hal::sim
