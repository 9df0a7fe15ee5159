// TelemetryChannels::push is real-time safe: no allocation (a counting global operator new).
// Its own binary because it replaces the global operator new.
#include <gtest/gtest.h>

#include <memory>

#include "../support/counting_allocator.h"
#include "seactl/telemetry/telemetry_channels.h"

namespace seactl::telemetry {
namespace {

TEST(TelemetryAllocation, TheCounterCounts) {
  long n = 0;
  {
    test::CountAllocations c;
    void* p = ::operator new(16);
    ::operator delete(p);
    n = c.count();
  }
  EXPECT_EQ(n, 1);
}

TEST(TelemetryAllocation, PushAndDropAllocateNothing) {
  auto ch = std::make_unique<TelemetryChannels>();
  CycleSample s;
  StatusSample st;
  EventSample e;
  int accepted = 0;
  long allocations = 0;
  {
    test::CountAllocations c;
    for (int k = 0; k < 20000; ++k) {  // beyond every capacity: drops included
      s.cycle = static_cast<std::uint64_t>(k);
      accepted += ch->push(s);
      accepted += ch->push(st);
      accepted += ch->push(e);
    }
    allocations = c.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(accepted, static_cast<int>(TelemetryChannels::kSampleCapacity +
                                       TelemetryChannels::kStatusCapacity +
                                       TelemetryChannels::kEventCapacity));
  EXPECT_EQ(ch->sample_drops(), 20000u - TelemetryChannels::kSampleCapacity);
  EXPECT_EQ(ch->status_drops(), 20000u - TelemetryChannels::kStatusCapacity);
  EXPECT_EQ(ch->event_drops(), 20000u - TelemetryChannels::kEventCapacity);
}

}  // namespace
}  // namespace seactl::telemetry
