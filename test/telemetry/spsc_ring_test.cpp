// SpscRing: single-thread semantics and a two-thread stress test; TelemetryChannels drop
// counting; TelemetryThread draining into a MemoryTelemetryPublisher.
#include "seactl/telemetry/spsc_ring.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include "seactl/telemetry/memory_telemetry_publisher.h"
#include "seactl/telemetry/telemetry_channels.h"
#include "seactl/telemetry/telemetry_thread.h"

namespace seactl::telemetry {
namespace {

TEST(TelemetryRing, StartsEmpty) {
  SpscRing<int, 4> r;
  int v = -1;
  EXPECT_EQ(r.size(), 0u);
  EXPECT_EQ(r.capacity(), 4u);
  EXPECT_FALSE(r.pop(v));
  EXPECT_EQ(v, -1);
}

TEST(TelemetryRing, IsFifo) {
  SpscRing<int, 8> r;
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(r.push(i));
  EXPECT_EQ(r.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    int v = -1;
    ASSERT_TRUE(r.pop(v));
    EXPECT_EQ(v, i);
  }
  int v = -1;
  EXPECT_FALSE(r.pop(v));
}

TEST(TelemetryRing, FullRingRefusesAndKeepsContents) {
  SpscRing<int, 4> r;
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(r.push(10 + i));
  EXPECT_EQ(r.size(), 4u);
  EXPECT_FALSE(r.push(99));
  EXPECT_FALSE(r.push(100));
  EXPECT_EQ(r.size(), 4u);
  int v = 0;
  ASSERT_TRUE(r.pop(v));
  EXPECT_EQ(v, 10);
  EXPECT_TRUE(r.push(14));  // one slot freed: one push accepted
  EXPECT_FALSE(r.push(15));
  for (int want = 11; want <= 14; ++want) {
    ASSERT_TRUE(r.pop(v));
    EXPECT_EQ(v, want);
  }
  EXPECT_FALSE(r.pop(v));
}

TEST(TelemetryRing, WrapsAroundManyTimes) {
  SpscRing<std::uint32_t, 4> r;
  std::uint32_t next_in = 0, next_out = 0;
  // Uneven batch sizes walk head and tail across the slot boundary in every phase.
  for (int round = 0; round < 1000; ++round) {
    const int n = 1 + round % 4;
    for (int i = 0; i < n; ++i) ASSERT_TRUE(r.push(next_in++));
    for (int i = 0; i < n; ++i) {
      std::uint32_t v = 0;
      ASSERT_TRUE(r.pop(v));
      ASSERT_EQ(v, next_out++);
    }
    ASSERT_EQ(r.size(), 0u);
  }
  EXPECT_EQ(next_out, 2500u);
}

TEST(TelemetryRing, TwoThreadStressLosesNothing) {
  constexpr std::uint64_t kCount = 2'000'000;
  auto ring = std::make_unique<SpscRing<std::uint64_t, 1024>>();
  std::uint64_t producer_full = 0;
  const auto t0 = std::chrono::steady_clock::now();
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kCount; ++i) {
      while (!ring->push(i)) {
        ++producer_full;
        std::this_thread::yield();
      }
    }
  });
  std::uint64_t expected = 0, out_of_order = 0, consumer_empty = 0;
  while (expected < kCount) {
    std::uint64_t v = 0;
    if (!ring->pop(v)) {
      ++consumer_empty;
      std::this_thread::yield();
      continue;
    }
    if (v != expected) ++out_of_order;  // a loss, a duplicate or a reordering
    expected = v + 1;
  }
  producer.join();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::uint64_t extra = 0;
  EXPECT_FALSE(ring->pop(extra)) << "element after the last: " << extra;
  EXPECT_EQ(out_of_order, 0u);
  EXPECT_EQ(expected, kCount);
  std::printf(
      "[ ring stress ] %llu elements in %.3f s: %.1f M/s (producer full %llu, consumer empty "
      "%llu)\n",
      static_cast<unsigned long long>(kCount), s, kCount / s / 1e6,
      static_cast<unsigned long long>(producer_full),
      static_cast<unsigned long long>(consumer_empty));
  RecordProperty("throughput_Mps", std::to_string(kCount / s / 1e6));
}

TEST(TelemetryChannels, CountsDropsPerKind) {
  auto ch = std::make_unique<TelemetryChannels>();
  CycleSample s;
  for (std::size_t i = 0; i < TelemetryChannels::kSampleCapacity; ++i) {
    s.cycle = i;
    ASSERT_TRUE(ch->push(s));
  }
  EXPECT_FALSE(ch->push(s));
  EXPECT_FALSE(ch->push(s));
  EXPECT_EQ(ch->sample_drops(), 2u);
  EXPECT_EQ(ch->event_drops(), 0u);
  EXPECT_EQ(ch->status_drops(), 0u);

  StatusSample st;
  for (std::size_t i = 0; i < TelemetryChannels::kStatusCapacity; ++i) ASSERT_TRUE(ch->push(st));
  EXPECT_FALSE(ch->push(st));
  EXPECT_EQ(ch->status_drops(), 1u);

  EventSample e;
  for (std::size_t i = 0; i < TelemetryChannels::kEventCapacity; ++i) ASSERT_TRUE(ch->push(e));
  EXPECT_FALSE(ch->push(e));
  EXPECT_FALSE(ch->push(e));
  EXPECT_FALSE(ch->push(e));
  EXPECT_EQ(ch->event_drops(), 3u);
  EXPECT_EQ(ch->sample_drops(), 2u);
}

TEST(TelemetryThread, DrainsEverythingInOrderOnStop) {
  auto ch = std::make_unique<TelemetryChannels>();
  MemoryTelemetryPublisher pub;
  TelemetryThread thread(*ch, pub);
  thread.start();
  EXPECT_TRUE(thread.running());
  EXPECT_THROW(thread.start(), std::logic_error);
  constexpr std::uint64_t kSamples = 50'000;  // more than the ring holds: the thread must keep up
  std::uint64_t retries = 0;
  for (std::uint64_t k = 0; k < kSamples; ++k) {
    CycleSample s;
    s.cycle = k;
    s.command = 0.5 * static_cast<double>(k);
    while (!ch->samples.push(s)) {  // retry (bypassing the drop counter) to test completeness
      ++retries;
      std::this_thread::yield();
    }
    if (k % 100 == 0) {
      StatusSample st;
      st.cycles = k;
      while (!ch->statuses.push(st)) std::this_thread::yield();
    }
    if (k % 1000 == 0) {
      EventSample e;
      e.cycle = k;
      e.kind = static_cast<std::uint8_t>(EventKind::kModeChange);
      while (!ch->events.push(e)) std::this_thread::yield();
    }
  }
  thread.stop();
  EXPECT_FALSE(thread.running());
  thread.stop();  // idempotent

  const auto samples = pub.samples();
  ASSERT_EQ(samples.size(), kSamples);
  for (std::uint64_t k = 0; k < kSamples; ++k) {
    ASSERT_EQ(samples[k].cycle, k);
    ASSERT_EQ(samples[k].command, 0.5 * static_cast<double>(k));
  }
  const auto statuses = pub.statuses();
  ASSERT_EQ(statuses.size(), kSamples / 100);
  for (std::size_t i = 0; i < statuses.size(); ++i) EXPECT_EQ(statuses[i].cycles, 100 * i);
  const auto events = pub.events();
  ASSERT_EQ(events.size(), kSamples / 1000);
  for (std::size_t i = 0; i < events.size(); ++i) EXPECT_EQ(events[i].cycle, 1000 * i);
  EXPECT_EQ(thread.samples_published(), kSamples);
  EXPECT_EQ(thread.statuses_published(), kSamples / 100);
  EXPECT_EQ(thread.events_published(), kSamples / 1000);
  EXPECT_EQ(thread.published(), kSamples + kSamples / 100 + kSamples / 1000);
  EXPECT_EQ(thread.publish_errors(), 0u);
  EXPECT_EQ(ch->sample_drops() + ch->status_drops() + ch->event_drops(), 0u);
}

TEST(TelemetryThread, IdlesAndFlushesWhenEmpty) {
  auto ch = std::make_unique<TelemetryChannels>();
  MemoryTelemetryPublisher pub;
  {
    TelemetryThread thread(*ch, pub);
    thread.start();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    CycleSample s;
    s.cycle = 7;
    ASSERT_TRUE(ch->push(s));
  }  // destructor stops and drains
  ASSERT_EQ(pub.samples().size(), 1u);
  EXPECT_EQ(pub.samples()[0].cycle, 7u);
  // ~1 ms sleeps: in 50 ms a few dozen idle passes, certainly not a busy spin of millions.
  EXPECT_GE(pub.flushes(), 5u);
  EXPECT_LE(pub.flushes(), 200u);
}

class ThrowingPublisher final : public TelemetryPublisher {
 public:
  void publish(const CycleSample& s) override {
    if (s.cycle % 2 == 1) throw std::runtime_error("odd cycle");
    ++ok;
  }
  void publish(const StatusSample&) override {}
  void publish(const EventSample&) override {}
  int ok = 0;
};

TEST(TelemetryThread, CountsPublisherExceptionsAndCarriesOn) {
  auto ch = std::make_unique<TelemetryChannels>();
  ThrowingPublisher pub;
  TelemetryThread thread(*ch, pub);
  for (std::uint64_t k = 0; k < 10; ++k) {
    CycleSample s;
    s.cycle = k;
    ASSERT_TRUE(ch->push(s));
  }
  thread.start();
  thread.stop();
  EXPECT_EQ(pub.ok, 5);
  EXPECT_EQ(thread.samples_published(), 5u);
  EXPECT_EQ(thread.publish_errors(), 5u);
  EXPECT_EQ(thread.first_error(), "odd cycle");
}

}  // namespace
}  // namespace seactl::telemetry
