#include "seactl/estimation/sampled_rate.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace seactl {

SampledRate::SampledRate(double sample_time, double cutoff_hz) : ts_(sample_time) {
  if (!(sample_time > 0.0) || !(cutoff_hz > 0.0)) {
    throw std::invalid_argument("SampledRate: sample time > 0 and cut-off > 0 [Hz]");
  }
  alpha_ = std::isinf(cutoff_hz) ? 1.0 : 1.0 - std::exp(-2.0 * std::numbers::pi * cutoff_hz * ts_);
}

void SampledRate::reset() noexcept {
  last_ = rate_ = 0.0;
  waited_ = 0;
  started_ = false;
}

double SampledRate::update(double value, bool is_new) noexcept {
  if (!is_new) {
    if (started_) ++waited_;
    return rate_;
  }
  if (started_) {
    const int n = waited_ + 1;
    const double diff = (value - last_) / (static_cast<double>(n) * ts_);
    const double a = n == 1 ? alpha_ : 1.0 - std::pow(1.0 - alpha_, n);
    rate_ += a * (diff - rate_);
  }
  started_ = true;
  waited_ = 0;
  last_ = value;
  return rate_;
}

}  // namespace seactl
