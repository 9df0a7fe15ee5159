#include "seactl/telemetry/telemetry_thread.h"

#include <exception>
#include <stdexcept>

namespace seactl::telemetry {
namespace {
// Per kind and per pass: large enough to keep up with bursts, small enough to interleave kinds.
constexpr std::size_t kBatch = 256;
}  // namespace

TelemetryThread::TelemetryThread(TelemetryChannels& channels, TelemetryPublisher& publisher,
                                 std::chrono::microseconds idle_sleep)
    : channels_(channels), publisher_(publisher), idle_sleep_(idle_sleep) {}

TelemetryThread::~TelemetryThread() { stop(); }

void TelemetryThread::start() {
  if (thread_.joinable()) throw std::logic_error("TelemetryThread::start: already running");
  stop_requested_.store(false, std::memory_order_relaxed);
  thread_ = std::thread([this] { run(); });
}

void TelemetryThread::stop() {
  if (!thread_.joinable()) return;
  stop_requested_.store(true, std::memory_order_release);
  thread_.join();
}

template <typename T>
void TelemetryThread::publish_one(const T& v, std::atomic<std::uint64_t>& counter) {
  try {
    publisher_.publish(v);
    counter.fetch_add(1, std::memory_order_relaxed);
  } catch (const std::exception& e) {
    if (errors_.fetch_add(1, std::memory_order_relaxed) == 0) first_error_ = e.what();
  } catch (...) {
    if (errors_.fetch_add(1, std::memory_order_relaxed) == 0) first_error_ = "unknown exception";
  }
}

std::size_t TelemetryThread::drain_once(std::size_t budget) {
  std::size_t popped = 0;
  EventSample e;
  for (std::size_t i = 0; i < budget && channels_.events.pop(e); ++i, ++popped)
    publish_one(e, events_);
  StatusSample st;
  for (std::size_t i = 0; i < budget && channels_.statuses.pop(st); ++i, ++popped)
    publish_one(st, statuses_);
  CycleSample s;
  for (std::size_t i = 0; i < budget && channels_.samples.pop(s); ++i, ++popped)
    publish_one(s, samples_);
  return popped;
}

void TelemetryThread::run() {
  while (!stop_requested_.load(std::memory_order_acquire)) {
    if (drain_once(kBatch) == 0) {
      try {
        publisher_.flush();
      } catch (...) {
        errors_.fetch_add(1, std::memory_order_relaxed);
      }
      std::this_thread::sleep_for(idle_sleep_);
    }
  }
  // Everything pushed before stop() happens-before the acquire load above: drain it all.
  while (drain_once(kBatch) != 0) {
  }
  try {
    publisher_.flush();
  } catch (...) {
    errors_.fetch_add(1, std::memory_order_relaxed);
  }
}

}  // namespace seactl::telemetry
