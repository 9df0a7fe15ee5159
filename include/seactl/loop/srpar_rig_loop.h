#pragma once

#include <array>
#include <cstdint>

#include "seactl/control/srpar_controller.h"
#include "seactl/hal/hardware_backend.h"
#include "seactl/loop/fixed_rate_executor.h"
#include "seactl/loop/supervisor.h"
#include "seactl/telemetry/telemetry_sink.h"

namespace seactl::loop {

/// One SRPAR control cycle on the HAL, in the order of DESIGN.md: HAL read -> supervisor
/// checks -> controller (estimate, detect, outer law, force law) -> supervisor action -> HAL
/// write -> HAL sync -> telemetry push. The loop sees only the HAL interfaces, never a backend;
/// cycle() allocates nothing, locks nothing and does no I/O beyond the HAL's own.
class SrparRigLoop {
 public:
  SrparRigLoop(hal::HardwareBackend& hw, SrparController& controller, Supervisor& supervisor,
               telemetry::TelemetrySink* sink, const std::array<char, 32>& config_hash);

  /// `executor` provides the timing histograms for the 10 Hz status (may be null).
  void set_executor(const FixedRateExecutor* executor) { executor_ = executor; }
  /// Asks for a safe stop at the next cycle (e.g. from a signal handler's flag).
  void request_stop() { supervisor_.request_stop(); }

  /// Returns kStop once the supervisor has completed a safe stop.
  CycleVerdict cycle(const CycleTiming& timing);

  const telemetry::CycleSample& last_sample() const { return sample_; }
  std::uint64_t overruns_seen() const { return overruns_; }
  void set_overruns(std::uint64_t n) { overruns_ = n; }

 private:
  void event(const CycleTiming& t, telemetry::EventKind kind, std::int32_t code, const char* text);
  void status(const CycleTiming& t);

  hal::HardwareBackend& hw_;
  SrparController& controller_;
  Supervisor& supervisor_;
  telemetry::TelemetrySink* sink_;
  const FixedRateExecutor* executor_ = nullptr;
  std::array<char, 32> config_hash_;
  telemetry::CycleSample sample_;
  OperationMode last_mode_;
  std::uint32_t reported_faults_ = 0;
  std::uint64_t overruns_ = 0;
  double start_time_ns_ = -1.0;
};

}  // namespace seactl::loop
