#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "seactl/telemetry/telemetry_publisher.h"
#include "seactl/telemetry/telemetry_types.h"

namespace lcm {
class LCM;
}
namespace seactl_lcm {
class cycle_sample_t;
class status_t;
class event_t;
}  // namespace seactl_lcm

namespace seactl::telemetry {

/// Publishes telemetry on LCM: CycleSample on <prefix>SAMPLE (seactl_lcm::cycle_sample_t),
/// StatusSample on <prefix>STATUS (seactl_lcm::status_t), EventSample on <prefix>EVENT
/// (seactl_lcm::event_t). Any LCM URL: "udpm://239.255.76.67:7667?ttl=0", "memq://",
/// "file:///tmp/x.lcmlog?mode=w". Used from the telemetry thread only (allocates). A message LCM
/// fails to send is counted in failures(), not thrown.
class LcmTelemetryPublisher final : public TelemetryPublisher {
 public:
  /// Throws std::runtime_error naming the URL if LCM cannot be initialised with it.
  explicit LcmTelemetryPublisher(const std::string& url,
                                 const std::string& channel_prefix = "SEACTL_");
  ~LcmTelemetryPublisher() override;
  LcmTelemetryPublisher(const LcmTelemetryPublisher&) = delete;
  LcmTelemetryPublisher& operator=(const LcmTelemetryPublisher&) = delete;

  void publish(const CycleSample& s) override;
  void publish(const StatusSample& s) override;
  void publish(const EventSample& e) override;
  /// Nothing to do: publishing needs no handle() and this publisher subscribes to nothing.
  void flush() override {}

  /// Messages LCM refused to publish (lcm_publish returned an error); they are not retried.
  std::uint64_t failures() const { return failures_.load(std::memory_order_relaxed); }

  const std::string& url() const { return url_; }
  const std::string& sample_channel() const { return sample_channel_; }
  const std::string& status_channel() const { return status_channel_; }
  const std::string& event_channel() const { return event_channel_; }
  /// The underlying LCM instance, e.g. to subscribe on the same "memq://" bus in a test.
  lcm::LCM& lcm() { return *lcm_; }

  /// Conversions to the wire types (also used by tests and tools).
  static seactl_lcm::cycle_sample_t to_lcm(const CycleSample& s);
  static seactl_lcm::status_t to_lcm(const StatusSample& s);
  static seactl_lcm::event_t to_lcm(const EventSample& e);

 private:
  std::string url_;
  std::string sample_channel_, status_channel_, event_channel_;
  std::unique_ptr<lcm::LCM> lcm_;
  std::atomic<std::uint64_t> failures_{0};
};

}  // namespace seactl::telemetry
