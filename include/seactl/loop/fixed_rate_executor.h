#pragma once

#include <cstdint>
#include <string>

#include "seactl/loop/latency_histogram.h"
#include "seactl/loop/loop_clock.h"

namespace seactl::loop {

/// What to do when a cycle's work runs past the next deadline.
enum class OverrunPolicy {
  kCatchUp,  ///< run the late cycles back to back until on schedule again
  kSkip,     ///< drop the missed deadlines and wait for the next one in the future
  kFault,    ///< like kCatchUp, but `fault_after` consecutive overruns are a fault: the body is
             ///< told (CycleTiming::overrun_fault) so its owner can stop safely, and the run
             ///< ends at the body's kStop (or at once if the body ignores it, see run())
};

struct ExecutorConfig {
  std::int64_t period_ns = 1'000'000;
  OverrunPolicy policy = OverrunPolicy::kCatchUp;
  int fault_after = 5;  ///< kFault: consecutive overruns that make a fault
  /// kFault: cycles the body may run after the fault before the executor ends the run (the
  /// owner's safe stop; 0: end at once).
  std::uint64_t fault_grace = 0;
};

struct CycleTiming {
  std::uint64_t cycle = 0;  ///< k: the k-th deadline is start + k * period
  std::int64_t deadline_ns = 0;
  std::int64_t wake_ns = 0;
  std::int64_t wake_latency_ns = 0;  ///< wake - deadline
  std::int64_t last_compute_ns = 0;  ///< the previous cycle's compute time
  bool overrun_fault = false;        ///< kFault: the overrun fault has latched
};

enum class CycleVerdict { kContinue, kStop };

/// The fixed-rate loop: absolute deadlines t_k = start + k T on a LoopClock, never relative
/// sleeps, so the schedule does not drift. Overruns are counted (and skipped deadlines, with
/// kSkip) and reported, never hidden. Wake-up latency and compute time go into histograms.
/// run() allocates nothing.
class FixedRateExecutor {
 public:
  FixedRateExecutor(LoopClock& clock, const ExecutorConfig& config)
      : clock_(clock), config_(config) {}

  struct Result {
    std::uint64_t cycles = 0;
    std::uint64_t overruns = 0;
    std::uint64_t skipped = 0;  ///< deadlines dropped by kSkip
    bool overrun_fault = false;
    std::int64_t start_ns = 0;
  };

  /// Runs body(timing) each period until it returns kStop, `max_cycles` have run (0: no limit),
  /// or the overrun policy faults. The start is one period after now, deliberately not aligned
  /// to a multiple of the period: whole milliseconds coincide with the kernel's tick, and
  /// waking on the tick adds its interrupt work to every cycle's latency.
  template <typename Body>
  Result run(std::uint64_t max_cycles, Body&& body) {
    Result r;
    const std::int64_t t = config_.period_ns;
    r.start_ns = clock_.now() + t;
    std::uint64_t k = 0;
    int consecutive = 0;
    std::int64_t last_compute = 0;
    std::uint64_t cycles_since_fault = 0;
    while (max_cycles == 0 || r.cycles < max_cycles) {
      // After an overrun fault the body gets fault_grace cycles to stop; then the run ends.
      if (r.overrun_fault && cycles_since_fault++ >= config_.fault_grace) break;
      const std::int64_t deadline = r.start_ns + static_cast<std::int64_t>(k) * t;
      clock_.sleep_until(deadline);
      const std::int64_t wake = clock_.now();
      wake_.add(wake - deadline);
      const CycleTiming timing{k, deadline, wake, wake - deadline, last_compute, r.overrun_fault};
      const CycleVerdict v = body(timing);
      const std::int64_t done = clock_.now();
      last_compute = done - wake;
      compute_.add(last_compute);
      ++r.cycles;
      if (v == CycleVerdict::kStop) break;
      ++k;
      const std::int64_t next = r.start_ns + static_cast<std::int64_t>(k) * t;
      if (done > next) {
        ++r.overruns;
        overruns_ = r.overruns;
        ++consecutive;
        if (config_.policy == OverrunPolicy::kSkip) {
          const auto behind = static_cast<std::uint64_t>((done - next) / t) + 1;
          r.skipped += behind;
          k += behind;
        } else if (config_.policy == OverrunPolicy::kFault && consecutive >= config_.fault_after) {
          r.overrun_fault = true;
        }
      } else {
        consecutive = 0;
      }
    }
    overruns_ = r.overruns;
    return r;
  }

  /// Overruns so far (updated during run()).
  std::uint64_t overruns() const { return overruns_; }
  const LatencyHistogram& wake_latency() const { return wake_; }
  const LatencyHistogram& compute_time() const { return compute_; }

 private:
  LoopClock& clock_;
  ExecutorConfig config_;
  LatencyHistogram wake_, compute_;
  std::uint64_t overruns_ = 0;
};

/// What the process got of what it asked for real-time operation.
struct RealtimeReport {
  bool memory_locked = false;
  bool fifo = false;
  bool affinity = false;
  bool no_deep_idle = false;  ///< /dev/cpu_dma_latency held at 0
  std::string problems;       ///< one line per thing that failed, with the reason
};

struct RealtimeRequest {
  bool lock_memory = true;
  int priority = 80;  ///< SCHED_FIFO priority, 0 = keep SCHED_OTHER
  int cpu = -1;       ///< pin the calling thread to this CPU, -1 = no pinning
  std::size_t prefault_stack_bytes = 256 * 1024;
  bool no_deep_idle = true;  ///< hold /dev/cpu_dma_latency at 0 while the process runs
};

/// mlockall, a prefaulted stack, no deep CPU idle states, SCHED_FIFO and CPU affinity for the
/// calling thread. Never
/// throws; what failed (e.g. missing CAP_SYS_NICE) is in the report, for the caller to say once
/// and carry on, or refuse if real time is required.
RealtimeReport enter_realtime(const RealtimeRequest& request);

}  // namespace seactl::loop
