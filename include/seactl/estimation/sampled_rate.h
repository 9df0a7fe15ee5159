#pragma once

namespace seactl {

/// The filtered rate of a sampled signal, taken over the samples the signal really has.
///
/// A reading the HAL repeats (a TPDO late or lost on the bus: the sensor's sample counter did
/// not advance) is not a new sample of the signal. Differenced as if it were, it gives a rate of
/// zero for one cycle and twice the true rate the next; through a velocity loop's gain that is
/// a command kick of the gain times the speed (measured on the rotary joint over the virtual
/// EPOS: +-30 N m spikes, a limit cycle to the supervisor, at 1 rad/s with one TPDO in a
/// hundred missing). Here a repeated sample leaves the rate where it was, and the next new
/// sample is differenced over every period since the last new one: n T_s, n >= 1.
///
/// The filter is the one-pole low-pass of cut-off f_v, y += a (diff - y) with
/// a = 1 - e^{-2 pi f_v T_s} (exact discretization for an input held over T_s). Over n periods
/// with one mean slope the same exact discretization gives a_n = 1 - (1 - a)^n: the filter's
/// state decays for the whole interval it waited. A cut-off of infinity is a plain backward
/// difference (a = 1). Arithmetic only: real-time safe.
class SampledRate {
 public:
  /// `cutoff_hz` > 0 (infinity: no filter), `sample_time` > 0; throws std::invalid_argument.
  SampledRate(double sample_time, double cutoff_hz);

  void reset() noexcept;
  /// One cycle. `is_new`: the sensor brought a new sample this cycle (false: `value` repeats
  /// the last one and is ignored). The first new sample only starts the difference. Returns
  /// the rate [unit of value per second].
  double update(double value, bool is_new) noexcept;
  double rate() const { return rate_; }
  /// Periods since the last new sample (1 right after one).
  int periods_waited() const { return waited_ + 1; }

 private:
  double ts_, alpha_;
  double last_ = 0.0, rate_ = 0.0;
  int waited_ = 0;  ///< cycles since the last new sample
  bool started_ = false;
};

}  // namespace seactl
