#pragma once

#include <cstddef>
#include <mutex>
#include <vector>

#include "seactl/telemetry/telemetry_publisher.h"
#include "seactl/telemetry/telemetry_types.h"

namespace seactl::telemetry {

/// Keeps everything it is given, for tests. Written by the telemetry thread, read after
/// TelemetryThread::stop() (or concurrently: every access takes the mutex, and the getters
/// return copies).
class MemoryTelemetryPublisher final : public TelemetryPublisher {
 public:
  void publish(const CycleSample& s) override {
    std::lock_guard lock(mutex_);
    samples_.push_back(s);
  }
  void publish(const StatusSample& s) override {
    std::lock_guard lock(mutex_);
    statuses_.push_back(s);
  }
  void publish(const EventSample& e) override {
    std::lock_guard lock(mutex_);
    events_.push_back(e);
  }
  void flush() override {
    std::lock_guard lock(mutex_);
    ++flushes_;
  }

  std::vector<CycleSample> samples() const {
    std::lock_guard lock(mutex_);
    return samples_;
  }
  std::vector<StatusSample> statuses() const {
    std::lock_guard lock(mutex_);
    return statuses_;
  }
  std::vector<EventSample> events() const {
    std::lock_guard lock(mutex_);
    return events_;
  }
  std::size_t flushes() const {
    std::lock_guard lock(mutex_);
    return flushes_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<CycleSample> samples_;
  std::vector<StatusSample> statuses_;
  std::vector<EventSample> events_;
  std::size_t flushes_ = 0;
};

}  // namespace seactl::telemetry
