#include "seactl/loop/latency_histogram.h"

#include <algorithm>
#include <cmath>

namespace seactl::loop {

int LatencyHistogram::bin(std::int64_t ns) {
  if (ns < 0) ns = 0;
  if (ns < 2'000'000) return static_cast<int>(ns / 1000);
  if (ns < 52'000'000) return kFineBins + static_cast<int>((ns - 2'000'000) / 50'000);
  return kBins - 1;
}

std::int64_t LatencyHistogram::upper_edge(int b) {
  if (b < kFineBins) return (static_cast<std::int64_t>(b) + 1) * 1000;
  if (b < kFineBins + kCoarseBins) {
    return 2'000'000 + (static_cast<std::int64_t>(b - kFineBins) + 1) * 50'000;
  }
  return -1;  // overflow: the caller reports max()
}

void LatencyHistogram::add(std::int64_t ns) {
  ++bins_[static_cast<std::size_t>(bin(ns))];
  ++count_;
  max_ = std::max(max_, ns);
}

void LatencyHistogram::clear() {
  bins_.fill(0);
  count_ = 0;
  max_ = 0;
}

std::int64_t LatencyHistogram::percentile(double q) const {
  if (count_ == 0) return 0;
  const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += bins_[static_cast<std::size_t>(b)];
    if (seen >= rank) {
      const std::int64_t edge = upper_edge(b);
      return edge < 0 ? max_ : std::min(edge, max_);
    }
  }
  return max_;
}

telemetry::LatencyStats LatencyHistogram::stats() const {
  // One pass over the bins for the three ranks (the 10 Hz status runs on the loop's thread).
  telemetry::LatencyStats st{0, 0, 0, max_};
  if (count_ == 0) return st;
  const double qs[3] = {0.5, 0.99, 0.999};
  std::int64_t* out[3] = {&st.p50, &st.p99, &st.p999};
  int next = 0;
  std::uint64_t seen = 0;
  for (int b = 0; b < kBins && next < 3; ++b) {
    seen += bins_[static_cast<std::size_t>(b)];
    while (next < 3 &&
           seen >= static_cast<std::uint64_t>(std::ceil(qs[next] * static_cast<double>(count_)))) {
      const std::int64_t edge = upper_edge(b);
      *out[next++] = edge < 0 ? max_ : std::min(edge, max_);
    }
  }
  return st;
}

}  // namespace seactl::loop
