#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace seactl::experiments {

/// The RMS of x[from, to) about its own mean (a sensor's noise at rest, a motion's size); 0 for
/// an empty range.
inline double rms_about_mean(const std::vector<double>& x, std::size_t from, std::size_t to) {
  if (to <= from) return 0.0;
  double mean = 0.0;
  for (std::size_t k = from; k < to; ++k) mean += x[k];
  mean /= static_cast<double>(to - from);
  double ss = 0.0;
  for (std::size_t k = from; k < to; ++k) ss += (x[k] - mean) * (x[k] - mean);
  return std::sqrt(ss / static_cast<double>(to - from));
}

}  // namespace seactl::experiments
