#pragma once

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "seactl/config/run_config.h"
#include "seactl/telemetry/lcm_telemetry_publisher.h"
#include "seactl/telemetry/telemetry_channels.h"
#include "seactl/telemetry/telemetry_sink.h"
#include "seactl/telemetry/telemetry_thread.h"

namespace seactl::run {

/// The rings the real-time thread pushes into, as the loop's TelemetrySink. In real time a full
/// ring drops the element (counted): the loop never waits. On the simulated clock (`lossless`)
/// the loop runs faster than any publisher, so it waits for room instead, up to a second per
/// element: an experiment's log then holds every cycle, run after run.
class ChannelsSink final : public telemetry::TelemetrySink {
 public:
  ChannelsSink(telemetry::TelemetryChannels& c, bool lossless) : c_(c), lossless_(lossless) {}
  bool push(const telemetry::CycleSample& s) noexcept override {
    if (lossless_) wait_for_room(c_.samples);
    return c_.push(s);
  }
  bool push(const telemetry::StatusSample& s) noexcept override {
    if (lossless_) wait_for_room(c_.statuses);
    return c_.push(s);
  }
  bool push(const telemetry::EventSample& e) noexcept override {
    if (lossless_) wait_for_room(c_.events);
    return c_.push(e);
  }
  std::uint64_t sample_drops() const noexcept override { return c_.sample_drops(); }
  std::uint64_t event_drops() const noexcept override { return c_.event_drops(); }

 private:
  template <typename Ring>
  static void wait_for_room(const Ring& ring) noexcept {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    while (ring.size() >= ring.capacity() && std::chrono::steady_clock::now() < until) {
      std::this_thread::yield();
    }
  }

  telemetry::TelemetryChannels& c_;
  bool lossless_;
};

/// Telemetry of a run, if the run file enables it: rings, the LCM publisher (its URL is opened
/// here, before anything moves: a bad URL is an error at start-up) and the publishing thread.
class TelemetryRuntime {
 public:
  explicit TelemetryRuntime(const config::RunConfig& rc) {
    if (!rc.telemetry.enabled) return;
    const std::string& url = rc.telemetry.url;
    if (url.starts_with("file://")) {  // a log file: make its folder (relative to the CWD)
      const std::string path = url.substr(7, url.find('?') - 7);
      const std::filesystem::path parent = std::filesystem::path(path).parent_path();
      if (!parent.empty()) std::filesystem::create_directories(parent);
    }
    channels_ = std::make_unique<telemetry::TelemetryChannels>();
    sink_ =
        std::make_unique<ChannelsSink>(*channels_, rc.loop.clock == config::ClockKind::kSimulated);
    publisher_ = std::make_unique<telemetry::LcmTelemetryPublisher>(rc.telemetry.url,
                                                                    rc.telemetry.channel_prefix);
    thread_ = std::make_unique<telemetry::TelemetryThread>(*channels_, *publisher_);
  }
  telemetry::TelemetrySink* sink() { return sink_.get(); }
  void start() {
    if (thread_) thread_->start();
  }
  void stop() {
    if (thread_) thread_->stop();
  }
  std::uint64_t published() const { return thread_ ? thread_->published() : 0; }
  std::uint64_t drops() const {
    return channels_
               ? channels_->sample_drops() + channels_->status_drops() + channels_->event_drops()
               : 0;
  }

 private:
  std::unique_ptr<telemetry::TelemetryChannels> channels_;
  std::unique_ptr<ChannelsSink> sink_;
  std::unique_ptr<telemetry::LcmTelemetryPublisher> publisher_;
  std::unique_ptr<telemetry::TelemetryThread> thread_;
};

}  // namespace seactl::run
