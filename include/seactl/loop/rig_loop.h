#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "seactl/control/rig_controller.h"
#include "seactl/hal/hardware_backend.h"
#include "seactl/loop/fixed_rate_executor.h"
#include "seactl/loop/loop_observer.h"
#include "seactl/loop/supervisor.h"
#include "seactl/telemetry/telemetry_sink.h"

namespace seactl::loop {

/// The one control cycle of every rig, every run, every experiment and every closed-loop test:
///   read (HAL) -> supervise (limits, staleness, faults) -> control (the rig's controller) ->
///   act (the supervisor turns the proposal into the command) -> write (HAL) -> sync (SYNC on
///   CANopen, one plant step in simulation) -> publish (telemetry ring, observers).
/// It sees only the HAL interfaces and a RigController: it knows no backend and no rig.
/// cycle() allocates nothing, locks nothing and does no I/O beyond the HAL's own.
class RigLoop {
 public:
  static constexpr std::size_t kMaxObservers = 8;

  RigLoop(hal::HardwareBackend& hw, RigController& controller, Supervisor& supervisor,
          telemetry::TelemetrySink* sink, const std::array<char, 32>& config_hash,
          double sample_time);

  /// `executor` provides the timing histograms for the 10 Hz status (may be null).
  void set_executor(const FixedRateExecutor* executor) { executor_ = executor; }
  /// Observers see each cycle after it (at most kMaxObservers; returns false beyond that).
  bool add_observer(LoopObserver& observer);
  /// Asks for a safe stop at the next cycle (e.g. from a signal handler's flag).
  void request_stop() { supervisor_.request_stop(); }
  void set_overruns(std::uint64_t n) { overruns_ = n; }
  /// After a latched stop whose cause is gone: the supervisor runs again and the controller
  /// starts afresh. Returns false (and changes nothing) while a cause remains.
  bool reset();
  /// After the session restarted the hardware of a stopped rig (a drive power cycle): the
  /// supervisor runs again and the controller resumes at `time` from the measured pose, its
  /// reference blended in over `ramp` seconds (RigController::resume). False unless stopped.
  bool restart(double time, double ramp);

  /// Returns kStop once the supervisor has completed a safe stop.
  CycleVerdict cycle(const CycleTiming& timing);

  const telemetry::CycleSample& last_sample() const { return sample_; }
  const Supervisor& supervisor() const { return supervisor_; }

 private:
  void event(const CycleTiming& t, telemetry::EventKind kind, std::int32_t code, const char* text);
  void status(const CycleTiming& t);

  hal::HardwareBackend& hw_;
  RigController& controller_;
  Supervisor& supervisor_;
  telemetry::TelemetrySink* sink_;
  const FixedRateExecutor* executor_ = nullptr;
  std::array<char, 32> config_hash_;
  double ts_;
  std::array<LoopObserver*, kMaxObservers> observers_{};
  std::size_t num_observers_ = 0;
  telemetry::CycleSample sample_;
  OperationMode last_mode_;
  std::uint32_t reported_faults_ = 0;
  std::uint64_t overruns_ = 0;
  hal::DriveStatus drive_;
  hal::GroundTruth truth_;
  /// Each sensor's sample counter as last read: a reading whose counter did not advance is a
  /// repeat (RigReadings::*_new). The maximum is "none read yet".
  static constexpr std::uint64_t kNoSample = ~std::uint64_t{0};
  std::uint64_t last_encoder_sample_ = kNoSample, last_potentiometer_sample_ = kNoSample,
                last_link_sample_ = kNoSample;
};

}  // namespace seactl::loop
