// TelemetryChannels::push is real-time safe: no allocation (a counting global operator new).
// Its own binary because it replaces the global operator new.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>

#include "seactl/telemetry/telemetry_channels.h"

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocations{0};
}  // namespace

// The replacements pair malloc with free; once inlined (the sanitizer build), GCC 12 sees a
// new-expression's pointer reach free() and warns. That pairing is the point here.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t n) {
  if (g_armed.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace seactl::telemetry {
namespace {

TEST(TelemetryAllocation, TheCounterCounts) {
  g_allocations = 0;
  g_armed = true;
  void* p = ::operator new(16);
  ::operator delete(p);
  g_armed = false;
  EXPECT_EQ(g_allocations.load(), 1);
}

TEST(TelemetryAllocation, PushAndDropAllocateNothing) {
  auto ch = std::make_unique<TelemetryChannels>();
  CycleSample s;
  StatusSample st;
  EventSample e;
  int accepted = 0;
  g_allocations = 0;
  g_armed = true;
  for (int k = 0; k < 20000; ++k) {  // beyond every capacity: drops included
    s.cycle = static_cast<std::uint64_t>(k);
    accepted += ch->push(s);
    accepted += ch->push(st);
    accepted += ch->push(e);
  }
  g_armed = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_EQ(accepted, static_cast<int>(TelemetryChannels::kSampleCapacity +
                                       TelemetryChannels::kStatusCapacity +
                                       TelemetryChannels::kEventCapacity));
  EXPECT_EQ(ch->sample_drops(), 20000u - TelemetryChannels::kSampleCapacity);
  EXPECT_EQ(ch->status_drops(), 20000u - TelemetryChannels::kStatusCapacity);
  EXPECT_EQ(ch->event_drops(), 20000u - TelemetryChannels::kEventCapacity);
}

}  // namespace
}  // namespace seactl::telemetry
