// LcmTelemetryPublisher: a memq:// round trip (same process, member-function handlers) and a
// file:// log written through TelemetryThread and read back with lcm::LogFile.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "seactl/telemetry/lcm_telemetry_publisher.h"
#include "seactl/telemetry/telemetry_channels.h"
#include "seactl/telemetry/telemetry_thread.h"
#include "seactl_lcm/cycle_sample_t.hpp"
#include "seactl_lcm/event_t.hpp"
#include "seactl_lcm/status_t.hpp"
#include "telemetry_test_data.h"

namespace seactl::telemetry {
namespace {

namespace fs = std::filesystem;
using test::make_event;
using test::make_sample;
using test::make_status;

void expect_equal(const seactl_lcm::cycle_sample_t& m, const CycleSample& s) {
  EXPECT_EQ(m.time_ns, s.time_ns);
  EXPECT_EQ(static_cast<std::uint64_t>(m.cycle), s.cycle);
  EXPECT_EQ(m.mode, s.mode);
  EXPECT_EQ(m.supervisor_state, s.supervisor_state);
  EXPECT_EQ(static_cast<std::uint32_t>(m.fault_flags), s.fault_flags);
  EXPECT_GE(m.fault_flags, 0);
  EXPECT_EQ(m.force_reference, s.force_reference);
  EXPECT_EQ(m.spring_force, s.spring_force);
  EXPECT_EQ(m.ankle_angle, s.ankle_angle);
  EXPECT_EQ(m.ankle_velocity, s.ankle_velocity);
  EXPECT_EQ(m.desired_angle, s.desired_angle);
  EXPECT_EQ(m.motor_angle, s.motor_angle);
  EXPECT_EQ(m.motor_velocity, s.motor_velocity);
  EXPECT_EQ(m.command, s.command);
  EXPECT_EQ(m.motor_current, s.motor_current);
  EXPECT_EQ(m.potentiometer_voltage, s.potentiometer_voltage);
  EXPECT_EQ(m.encoder_counts, s.encoder_counts);
  EXPECT_EQ(m.wake_latency_ns, s.wake_latency_ns);
  EXPECT_EQ(m.compute_ns, s.compute_ns);
  EXPECT_EQ(m.ankle_stiffness, s.ankle_stiffness);
  EXPECT_EQ(m.ankle_damping, s.ankle_damping);
  EXPECT_EQ(m.ankle_stiffness_bound, s.ankle_stiffness_bound);
  EXPECT_EQ(m.ankle_stiffness_uncertainty, s.ankle_stiffness_uncertainty);
  EXPECT_EQ(m.impedance_fit, s.impedance_fit);
  EXPECT_EQ(m.patient_torque, s.patient_torque);
  EXPECT_EQ(static_cast<std::uint8_t>(m.ankle_excitation), s.ankle_excitation);
  EXPECT_EQ(static_cast<std::uint8_t>(m.impedance_confident), s.impedance_confident);
  EXPECT_EQ(static_cast<std::uint8_t>(m.rig), s.rig);
  EXPECT_EQ(m.link_inertia, s.link_inertia);
  EXPECT_EQ(m.gain_link_inertia, s.gain_link_inertia);
  EXPECT_EQ(m.link_inertia_estimate, s.link_inertia_estimate);
  EXPECT_EQ(static_cast<std::uint8_t>(m.link_inertia_confident), s.link_inertia_confident);
  EXPECT_EQ(m.wall_torque, s.wall_torque);
}

void expect_equal(const seactl_lcm::latency_stats_t& m, const LatencyStats& l) {
  EXPECT_EQ(m.p50, l.p50);
  EXPECT_EQ(m.p99, l.p99);
  EXPECT_EQ(m.p999, l.p999);
  EXPECT_EQ(m.max, l.max);
}

void expect_equal(const seactl_lcm::status_t& m, const StatusSample& s) {
  EXPECT_EQ(m.time_ns, s.time_ns);
  EXPECT_EQ(static_cast<std::uint64_t>(m.cycles), s.cycles);
  EXPECT_EQ(static_cast<std::uint64_t>(m.overruns), s.overruns);
  EXPECT_EQ(static_cast<std::uint64_t>(m.sample_drops), s.sample_drops);
  EXPECT_EQ(static_cast<std::uint64_t>(m.event_drops), s.event_drops);
  expect_equal(m.wake_latency, s.wake_latency);
  expect_equal(m.compute, s.compute);
  EXPECT_EQ(m.supervisor_state, s.supervisor_state);
  EXPECT_EQ(static_cast<std::uint32_t>(m.fault_flags), s.fault_flags);
  EXPECT_EQ(m.config_hash, std::string(s.config_hash.data()));
}

void expect_equal(const seactl_lcm::event_t& m, const EventSample& e) {
  EXPECT_EQ(m.time_ns, e.time_ns);
  EXPECT_EQ(static_cast<std::uint64_t>(m.cycle), e.cycle);
  EXPECT_EQ(m.kind, e.kind);
  EXPECT_EQ(m.code, e.code);
  EXPECT_EQ(m.text, std::string(e.text.data()));
}

/// LCM 1.3.1 C++ handlers are member functions.
class Receiver {
 public:
  void on_sample(const lcm::ReceiveBuffer*, const std::string& channel,
                 const seactl_lcm::cycle_sample_t* m) {
    channels.push_back(channel);
    samples.push_back(*m);
  }
  void on_status(const lcm::ReceiveBuffer*, const std::string& channel,
                 const seactl_lcm::status_t* m) {
    channels.push_back(channel);
    statuses.push_back(*m);
  }
  void on_event(const lcm::ReceiveBuffer*, const std::string& channel,
                const seactl_lcm::event_t* m) {
    channels.push_back(channel);
    events.push_back(*m);
  }
  std::vector<std::string> channels;
  std::vector<seactl_lcm::cycle_sample_t> samples;
  std::vector<seactl_lcm::status_t> statuses;
  std::vector<seactl_lcm::event_t> events;
};

/// A fresh directory under the system temp dir, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "seactl_telemetry_XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

TEST(TelemetryLcm, BadUrlThrowsNamingTheUrl) {
  try {
    LcmTelemetryPublisher pub("nosuchprovider://nowhere");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nosuchprovider://nowhere"), std::string::npos)
        << e.what();
  }
}

TEST(TelemetryLcm, ChannelNamesFollowThePrefix) {
  LcmTelemetryPublisher def("memq://");
  EXPECT_EQ(def.sample_channel(), "SEACTL_SAMPLE");
  EXPECT_EQ(def.status_channel(), "SEACTL_STATUS");
  EXPECT_EQ(def.event_channel(), "SEACTL_EVENT");
  LcmTelemetryPublisher rig("memq://", "RIG2_");
  EXPECT_EQ(rig.sample_channel(), "RIG2_SAMPLE");
  EXPECT_EQ(rig.status_channel(), "RIG2_STATUS");
  EXPECT_EQ(rig.event_channel(), "RIG2_EVENT");
}

TEST(TelemetryLcm, MemqRoundTripKeepsEveryField) {
  LcmTelemetryPublisher pub("memq://");
  Receiver rx;
  auto& lcm = pub.lcm();
  ASSERT_NE(lcm.subscribe(pub.sample_channel(), &Receiver::on_sample, &rx), nullptr);
  ASSERT_NE(lcm.subscribe(pub.status_channel(), &Receiver::on_status, &rx), nullptr);
  ASSERT_NE(lcm.subscribe(pub.event_channel(), &Receiver::on_event, &rx), nullptr);

  constexpr int kSamples = 50, kStatuses = 5, kEvents = 4;
  for (int k = 0; k < kSamples; ++k) pub.publish(make_sample(k));
  for (int k = 0; k < kStatuses; ++k) pub.publish(make_status(k));
  for (int k = 0; k < kEvents; ++k) pub.publish(make_event(k));
  // Extremes that the wire types must carry.
  CycleSample big = make_sample(1);
  big.cycle = (1ULL << 62) + 12345;
  big.fault_flags = 0xFFFFFFFFu;
  pub.publish(big);
  EventSample long_text = make_event(9);
  std::memset(long_text.text.data(), 'x', long_text.text.size());  // no NUL: must not overrun
  pub.publish(long_text);
  EXPECT_EQ(pub.failures(), 0u);

  const std::size_t want = kSamples + kStatuses + kEvents + 2;
  for (int spins = 0; rx.channels.size() < want && spins < 1000; ++spins) {
    if (lcm.handleTimeout(100) <= 0) break;
  }
  ASSERT_EQ(rx.samples.size(), static_cast<std::size_t>(kSamples + 1));
  ASSERT_EQ(rx.statuses.size(), static_cast<std::size_t>(kStatuses));
  ASSERT_EQ(rx.events.size(), static_cast<std::size_t>(kEvents + 1));
  for (int k = 0; k < kSamples; ++k) {
    SCOPED_TRACE(k);
    expect_equal(rx.samples[k], make_sample(k));
  }
  expect_equal(rx.samples.back(), big);
  for (int k = 0; k < kStatuses; ++k) {
    SCOPED_TRACE(k);
    expect_equal(rx.statuses[k], make_status(k));
    EXPECT_EQ(rx.statuses[k].config_hash.size(), 31u);
  }
  for (int k = 0; k < kEvents; ++k) {
    SCOPED_TRACE(k);
    expect_equal(rx.events[k], make_event(k));
  }
  EXPECT_EQ(rx.events.back().text, std::string(long_text.text.size(), 'x'));
  EXPECT_EQ(rx.channels.front(), "SEACTL_SAMPLE");
  EXPECT_EQ(rx.channels[kSamples], "SEACTL_STATUS");
  EXPECT_EQ(rx.channels[kSamples + kStatuses], "SEACTL_EVENT");
  EXPECT_EQ(lcm.handleTimeout(0), 0) << "nothing left";
}

TEST(TelemetryLcm, FileLogThroughTelemetryThreadReadsBackInOrder) {
  TempDir dir;
  const fs::path log = dir.path() / "telemetry.lcmlog";
  constexpr std::uint64_t kSamples = 5000;
  {
    auto channels = std::make_unique<TelemetryChannels>();
    LcmTelemetryPublisher pub("file://" + log.string() + "?mode=w");
    TelemetryThread thread(*channels, pub);
    thread.start();
    for (std::uint64_t k = 0; k < kSamples; ++k) ASSERT_TRUE(channels->push(make_sample(k)));
    thread.stop();
    EXPECT_EQ(thread.samples_published(), kSamples);
    EXPECT_EQ(thread.publish_errors(), 0u);
    EXPECT_EQ(channels->sample_drops(), 0u);
    EXPECT_EQ(pub.failures(), 0u);
  }  // LCM closes the log

  lcm::LogFile in(log.string(), "r");
  ASSERT_TRUE(in.good());
  std::uint64_t n = 0;
  std::int64_t last_eventnum = -1, last_timestamp = 0;
  while (const lcm::LogEvent* ev = in.readNextEvent()) {
    SCOPED_TRACE(n);
    ASSERT_EQ(ev->channel, "SEACTL_SAMPLE");
    EXPECT_GT(ev->eventnum, last_eventnum);
    EXPECT_GE(ev->timestamp, last_timestamp);
    last_eventnum = ev->eventnum;
    last_timestamp = ev->timestamp;
    seactl_lcm::cycle_sample_t m;
    ASSERT_EQ(m.decode(ev->data, 0, ev->datalen), ev->datalen);
    ASSERT_LT(n, kSamples);
    expect_equal(m, make_sample(n));
    if (HasFailure()) break;
    ++n;
  }
  EXPECT_EQ(n, kSamples);
}

}  // namespace
}  // namespace seactl::telemetry
