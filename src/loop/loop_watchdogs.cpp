#include "seactl/loop/loop_watchdogs.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace seactl::loop {
namespace {

/// The factor of a first-order exponential window of time constant `tau`, sampled at `ts`
/// (exact for a held input: 1 - e^(-T_s / tau)); 0 switches the window off.
double window_alpha(double ts, double tau) { return tau > 0.0 ? -std::expm1(-ts / tau) : 0.0; }

}  // namespace

LoopWatchdogs::LoopWatchdogs(const WatchdogLimits& limits, const Flags& flags)
    : l_(limits),
      flags_(flags),
      current_alpha_(window_alpha(limits.sample_time, limits.current_window)),
      i2t_alpha_(window_alpha(limits.sample_time, limits.thermal_time_constant)),
      oscillation_alpha_(window_alpha(limits.sample_time, limits.oscillation_window)),
      oscillation_now_alpha_(limits.oscillation_cutoff > 0.0
                                 ? window_alpha(limits.sample_time, 1.0 / limits.oscillation_cutoff)
                                 : 0.0) {
  if (l_.current_rms_limit <= 0.0) l_.current_rms_limit = l_.rated_current;
  // The fourth-order Butterworth high-pass (ButterworthHighPass4). Fourth order, not second:
  // a force chirp to 40 Hz (README: `experiment force-chirp --f-end 40`) kept 21 % of its power
  // through a second-order 50 Hz high-pass at 36 Hz and tripped the watchdog; through the
  // fourth order it keeps at most 14 % below 40 Hz, while a 56 Hz limit cycle keeps 71 %. (The
  // loader keeps f_c below the Nyquist frequency.)
  high_pass_ = ButterworthHighPass4(l_.oscillation_cutoff, l_.sample_time);
}

double LoopWatchdogs::current_rms() const { return std::sqrt(current_ms_); }

double LoopWatchdogs::i2t_load() const {
  return l_.rated_current > 0.0 ? i2t_ / (l_.rated_current * l_.rated_current) : 0.0;
}

std::uint32_t LoopWatchdogs::observe(double current, double tracking_error) {
  std::uint32_t tripped = 0;
  if (std::isfinite(current)) {
    const double sq = current * current;
    current_ms_ += (sq - current_ms_) * current_alpha_;
    i2t_ += (sq - i2t_) * i2t_alpha_;
  }
  if (l_.current_rms_limit > 0.0 && current_alpha_ > 0.0) {
    const double rms = current_rms();
    peaks_.current_rms = std::max(peaks_.current_rms, rms);
    if (rms > l_.current_rms_limit) tripped |= flags_.current_rms;
  }
  if (l_.rated_current > 0.0 && i2t_alpha_ > 0.0 && l_.i2t_limit > 0.0) {
    const double load = i2t_load();
    peaks_.i2t_load = std::max(peaks_.i2t_load, load);
    if (load > l_.i2t_limit) tripped |= flags_.i2t;
  }
  if (l_.tracking_bound > 0.0 && std::isfinite(tracking_error)) {
    const double e = std::abs(tracking_error);
    peaks_.tracking_error = std::max(peaks_.tracking_error, e);
    over_cycles_ = e > l_.tracking_bound ? over_cycles_ + 1 : 0;
    const double over = static_cast<double>(over_cycles_) * l_.sample_time;
    peaks_.tracking_over_time = std::max(peaks_.tracking_over_time, over);
    if (over > l_.tracking_time) tripped |= flags_.tracking;
  }
  return tripped;
}

std::uint32_t LoopWatchdogs::observe_command(double u) {
  if (!(l_.oscillation_share > 0.0) || oscillation_alpha_ <= 0.0 || !std::isfinite(u)) return 0;
  const double y = high_pass_.step(u);
  high_ms_ += (y * y - high_ms_) * oscillation_alpha_;
  total_ms_ += (u * u - total_ms_) * oscillation_alpha_;
  high_now_ms_ += (y * y - high_now_ms_) * oscillation_now_alpha_;
  const double high_rms = std::sqrt(high_ms_);
  peaks_.oscillation_rms = std::max(peaks_.oscillation_rms, high_rms);
  // Above the floor over the share's window and now: the window alone remembers a transient
  // (loop_watchdogs.h), "now" alone passes a quiet loop's bursts.
  if (high_rms <= l_.oscillation_floor || std::sqrt(high_now_ms_) <= l_.oscillation_floor ||
      !(total_ms_ > 0.0)) {
    oscillating_cycles_ = 0;
    return 0;
  }
  const double share = high_ms_ / total_ms_;
  peaks_.oscillation_share = std::max(peaks_.oscillation_share, share);
  oscillating_cycles_ = share > l_.oscillation_share ? oscillating_cycles_ + 1 : 0;
  const double over = static_cast<double>(oscillating_cycles_) * l_.sample_time;
  peaks_.oscillation_over_time = std::max(peaks_.oscillation_over_time, over);
  return over > l_.oscillation_window ? flags_.oscillation : 0u;
}

void LoopWatchdogs::record_trip(std::uint32_t flags, std::uint64_t cycle) {
  if (flags == 0) return;
  if (peaks_.tripped == 0) peaks_.first_trip_cycle = cycle;
  peaks_.tripped |= flags;
}

void LoopWatchdogs::restart() {
  high_pass_.reset();
  high_ms_ = total_ms_ = high_now_ms_ = 0.0;
  over_cycles_ = oscillating_cycles_ = 0;
}

}  // namespace seactl::loop
