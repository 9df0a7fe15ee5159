#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>

#include "seactl/config/rig_config.h"
#include "seactl/hal/hardware_backend.h"
#include "seactl/hal/sim/sim_drive.h"
#include "seactl/hal/sim/sim_sensors.h"
#include "seactl/hal/sim/srpar_physics.h"

namespace seactl::hal::sim {

/// The SRPAR as the loop sees it, simulated: an EPOS-like velocity drive, the motor encoder and
/// the spring potentiometer, over the SRPAR physics with the drive model the options name (the
/// paper's SrparPlant or the rig-like SrparRigPlant); the patient switches operation modes by a
/// schedule or by the Markov chain of Eq. 36 (one transition every mode_switching.period) and
/// applies tau_h: the run file's patient_torque plus the patient file's voluntary torque of the
/// current mode, timed from the mode's entry (a patient starts pushing when they start to
/// resist). Deterministic for a given seed.
class SrparSimBackend final : public HardwareBackend {
 public:
  SrparSimBackend(const config::SrparRig& rig, const config::SimOptions& options);

  Drive& drive() override { return drive_; }
  EncoderReader& motor_encoder() override { return encoder_; }
  PotentiometerReader* spring_potentiometer() override { return &pot_; }
  EmergencyStopInput* emergency_stop_input() override {
    return estop_.has_value() ? &*estop_ : nullptr;
  }
  std::span<HardwareComponent* const> components() override {
    return {components_.data(), estop_.has_value() ? 4u : 3u};
  }
  HalStatus sync() override;
  const GroundTruth* ground_truth() const override { return &truth_; }

  // Simulation side: truth and fault injection, for tests and run reports.
  SimDrive& sim_drive() { return drive_; }
  const SrparPhysics& plant() const { return *plant_; }
  SrparPhysics& plant() { return *plant_; }
  std::uint64_t sample() const { return sample_; }
  double time() const { return static_cast<double>(sample_) * plant_->sample_time(); }
  OperationMode mode() const { return plant_->mode(); }
  double patient_torque() const { return tau_h_; }

 private:
  void update_mode();
  void set_patient_mode(OperationMode m);
  void measure();

  config::SimOptions options_;
  config::ModeSwitching switching_;
  Eigen::Matrix3d transition_;
  std::unique_ptr<SrparPhysics> plant_;
  SimDrive drive_;
  SimEncoder encoder_;
  SimPotentiometer pot_;
  std::optional<SimEmergencyStop> estop_;  // sim.emergency_stop
  std::array<HardwareComponent*, 4> components_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::uint64_t sample_ = 0;
  std::uint64_t markov_period_samples_ = 1;
  std::size_t schedule_index_ = 0;
  double tau_h_ = 0.0;
  std::array<SignalProfile, kNumOperationModes> voluntary_torque_{};  ///< the patient's, per mode
  std::array<AnkleImpedance, kNumOperationModes> ankle_{};            ///< the patient's, per mode
  double mode_entry_time_ = 0.0;  ///< when the patient entered its current mode [s]
  double activation_ = 1.0;       ///< per-sample gain of the muscles' first-order lag
  double voluntary_ = 0.0;        ///< the voluntary torque through that lag [N m]
  bool voluntary_started_ = false;
  double quick_stop_velocity_ = 0.0;
  DriveState last_state_ = DriveState::kDisabled;
  std::array<double, 5> commands_{};  ///< the last command_delay + 1 commands written

  // One-sample measurement delay: what the sensors saw at the previous sample.
  struct Measured {
    double motor_angle, pot_voltage, velocity, torque, current;
  };
  Measured previous_{};
  bool have_previous_ = false;
  GroundTruth truth_;
};

}  // namespace seactl::hal::sim
