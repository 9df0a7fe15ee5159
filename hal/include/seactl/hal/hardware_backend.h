#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <span>
#include <string>

#include "seactl/hal/drive.h"
#include "seactl/hal/emergency_stop_input.h"
#include "seactl/hal/encoder_reader.h"
#include "seactl/hal/ground_truth.h"
#include "seactl/hal/potentiometer_reader.h"

namespace seactl::hal {

/// The set of components of one rig that share a bus or a plant. The loop sees only this.
/// A rig has one drive and a motor encoder; the SRPAR adds the spring potentiometer, the rotary
/// joint a link encoder; either may have an emergency-stop input.
class HardwareBackend {
 public:
  virtual ~HardwareBackend() = default;

  virtual Drive& drive() = 0;
  virtual EncoderReader& motor_encoder() = 0;
  virtual EncoderReader* link_encoder() { return nullptr; }
  virtual PotentiometerReader* spring_potentiometer() { return nullptr; }
  /// The operator's emergency-stop switch, when the rig has one wired and configured
  /// (epos.emergency_stop_input, sim.emergency_stop); nullptr otherwise.
  virtual EmergencyStopInput* emergency_stop_input() { return nullptr; }

  /// Every component, for lifecycle transitions.
  virtual std::span<HardwareComponent* const> components() = 0;

  /// End of a control cycle, after every write(): a CANopen master sends SYNC here; the simulated
  /// plant advances one sample with the commands written. Real-time safe.
  virtual HalStatus sync() = 0;

  /// The loop thread has left its last cycle (called there, right after it; not real-time any
  /// more). A CANopen master disarms the drive's watch of its heartbeat here, before the
  /// heartbeat stops with the loop.
  virtual void loop_exited() {}

  /// The plant's true state as of the last sensor sample: a simulator has it, a rig does not
  /// (nullptr). Metrics use it only to report figures marked as ground truth; the controller
  /// never sees it. Real-time safe.
  virtual const GroundTruth* ground_truth() const { return nullptr; }

  /// Why the last lifecycle call failed, in the device's terms ("node 1: SDO abort 0x06020000
  /// (...) writing 0x60C2:01"); empty when the HalStatus says it all. Not real-time.
  virtual std::string error_detail() const { return {}; }
  /// What the backend has to say after a run (bus load, frames, missed cycles), one item a
  /// line; empty for none. Not real-time.
  virtual std::string report() const { return {}; }

  /// The device rebooted during the loop (a CANopen drive's boot-up message: a power cycle),
  /// and the next configure/activate restores what it lost. A run session may then restart
  /// (epos.restart_after_power_cycle). Not real-time.
  virtual bool power_cycled() const { return false; }
  /// Lifecycle of all components at once; the first failure is returned (not real-time).
  HalStatus configure_all();
  HalStatus activate_all();
  HalStatus deactivate_all();

  /// A stop asked for outside the loop: the run session points this at the flag its signal
  /// handlers set, before the start-up. Every start-up step that moves the motor or waits
  /// (an EPOS's boot-up, homing, the home check, a restart after a power cycle) polls it and
  /// ends at once, homing in the drive's quick stop to rest: a SIGTERM during a 30 s homing
  /// must not leave the motor moving. Not real-time; the flag outlives the backend's use.
  void set_stop_request(const std::atomic<int>* flag) { stop_request_ = flag; }
  bool stop_requested() const {
    return stop_request_ != nullptr && stop_request_->load(std::memory_order_relaxed) != 0;
  }

 private:
  const std::atomic<int>* stop_request_ = nullptr;
};

}  // namespace seactl::hal
