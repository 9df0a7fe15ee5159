#pragma once

#include <array>
#include <cstdint>

#include "seactl/telemetry/telemetry_types.h"

namespace seactl::loop {

/// A fixed-bin histogram of durations in nanoseconds: 1 us bins to 2 ms, then 50 us bins to
/// 52 ms, then one overflow bin; plus the exact maximum. add() is O(1) and allocation-free; the
/// percentiles are the upper edge of the bin that reaches the rank (so they never under-report).
class LatencyHistogram {
 public:
  static constexpr int kFineBins = 2000;    // [0, 2 ms) by 1 us
  static constexpr int kCoarseBins = 1000;  // [2 ms, 52 ms) by 50 us
  static constexpr int kBins = kFineBins + kCoarseBins + 1;

  void add(std::int64_t ns);
  void clear();
  std::uint64_t count() const { return count_; }
  std::int64_t max() const { return max_; }
  /// q in (0, 1]: the smallest bin upper edge below which at least q of the samples lie.
  std::int64_t percentile(double q) const;
  telemetry::LatencyStats stats() const;

 private:
  static int bin(std::int64_t ns);
  static std::int64_t upper_edge(int bin);
  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  std::int64_t max_ = 0;
};

}  // namespace seactl::loop
