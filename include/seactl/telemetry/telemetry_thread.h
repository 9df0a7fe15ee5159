#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>

#include "seactl/telemetry/telemetry_channels.h"
#include "seactl/telemetry/telemetry_publisher.h"

namespace seactl::telemetry {

/// Drains a TelemetryChannels into a TelemetryPublisher on its own (non-real-time) std::thread.
/// The thread pops events first, then statuses, then cycle samples (bounded batches, so a busy
/// sample ring cannot starve the others), calls publisher.flush() whenever the rings are empty
/// and then sleeps `idle_sleep` (1 ms). It shares no lock with the producer: the rings are the
/// only link. stop() lets the thread drain everything already pushed, then joins; the
/// destructor stops. Both referenced objects must outlive the thread.
///
/// A publisher exception is caught and counted (publish_errors()); the element is lost.
class TelemetryThread {
 public:
  TelemetryThread(TelemetryChannels& channels, TelemetryPublisher& publisher,
                  std::chrono::microseconds idle_sleep = std::chrono::milliseconds(1));
  ~TelemetryThread();
  TelemetryThread(const TelemetryThread&) = delete;
  TelemetryThread& operator=(const TelemetryThread&) = delete;

  /// Starts the thread. Throws std::logic_error if already running, std::system_error if the
  /// thread cannot be created.
  void start();
  /// Drains what the producer pushed before this call, then joins. Idempotent.
  void stop();
  bool running() const { return thread_.joinable(); }

  /// Elements handed to the publisher without an exception (read at any time).
  std::uint64_t samples_published() const { return samples_.load(std::memory_order_relaxed); }
  std::uint64_t statuses_published() const { return statuses_.load(std::memory_order_relaxed); }
  std::uint64_t events_published() const { return events_.load(std::memory_order_relaxed); }
  std::uint64_t published() const {
    return samples_published() + statuses_published() + events_published();
  }
  /// Elements whose publish() threw.
  std::uint64_t publish_errors() const { return errors_.load(std::memory_order_relaxed); }
  /// The message of the first publisher exception (empty if none); read after stop().
  const std::string& first_error() const { return first_error_; }

 private:
  void run();
  /// Pops and publishes at most `budget` elements of each kind; returns how many it popped.
  std::size_t drain_once(std::size_t budget);
  template <typename T>
  void publish_one(const T& v, std::atomic<std::uint64_t>& counter);

  TelemetryChannels& channels_;
  TelemetryPublisher& publisher_;
  std::chrono::microseconds idle_sleep_;
  std::atomic<bool> stop_requested_{false};
  std::thread thread_;
  std::atomic<std::uint64_t> samples_{0}, statuses_{0}, events_{0}, errors_{0};
  std::string first_error_;
};

}  // namespace seactl::telemetry
