#pragma once

#include <atomic>
#include <cstdint>

#include "seactl/telemetry/spsc_ring.h"
#include "seactl/telemetry/telemetry_types.h"

namespace seactl::telemetry {

/// The three rings between the real-time thread (the single producer) and the telemetry thread
/// (the single consumer), with drop counters. push() is real-time safe: no allocation, no lock,
/// no system call; a full ring refuses the element and the drop is counted.
///
/// The rings are stored inline (about 1.7 MB): allocate TelemetryChannels on the heap
/// (std::make_unique) or statically, not on a real-time thread's stack.
struct TelemetryChannels {
  static constexpr std::size_t kSampleCapacity = 16384;
  static constexpr std::size_t kStatusCapacity = 64;
  static constexpr std::size_t kEventCapacity = 1024;

  SpscRing<CycleSample, kSampleCapacity> samples;
  SpscRing<StatusSample, kStatusCapacity> statuses;
  SpscRing<EventSample, kEventCapacity> events;

  bool push(const CycleSample& s) noexcept { return count(samples.push(s), sample_drops_); }
  bool push(const StatusSample& s) noexcept { return count(statuses.push(s), status_drops_); }
  bool push(const EventSample& e) noexcept { return count(events.push(e), event_drops_); }

  /// Cycle samples refused because the sample ring was full.
  std::uint64_t sample_drops() const noexcept {
    return sample_drops_.load(std::memory_order_relaxed);
  }
  /// Status samples refused because the status ring was full.
  std::uint64_t status_drops() const noexcept {
    return status_drops_.load(std::memory_order_relaxed);
  }
  /// Events refused because the event ring was full.
  std::uint64_t event_drops() const noexcept {
    return event_drops_.load(std::memory_order_relaxed);
  }

 private:
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free, "drop counters must be lock-free");

  static bool count(bool pushed, std::atomic<std::uint64_t>& drops) noexcept {
    if (!pushed) drops.fetch_add(1, std::memory_order_relaxed);
    return pushed;
  }

  std::atomic<std::uint64_t> sample_drops_{0};
  std::atomic<std::uint64_t> status_drops_{0};
  std::atomic<std::uint64_t> event_drops_{0};
};

}  // namespace seactl::telemetry
