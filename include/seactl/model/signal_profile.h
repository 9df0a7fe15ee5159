#pragma once

#include <array>
#include <cstddef>

namespace seactl {

/// A scalar reference or disturbance signal of time: zero, constant, sinusoid, linear chirp, a
/// piecewise-constant step sequence, or a periodic multisine. Fixed-size storage, so evaluating
/// it allocates nothing.
struct SignalProfile {
  enum class Type { kZero, kConstant, kSine, kChirp, kSteps, kMultisine };
  static constexpr std::size_t kMaxSteps = 32;
  static constexpr std::size_t kMaxLines = 64;

  Type type = Type::kZero;
  double offset = 0.0;      ///< constant part (all types but kSteps)
  double amplitude = 0.0;   ///< kSine, kChirp; kMultisine: each line's, times its line_scales
  double frequency = 0.0;   ///< kSine [Hz]
  double phase = 0.0;       ///< kSine [rad]
  double f_start = 0.0;     ///< kChirp [Hz]
  double f_end = 0.0;       ///< kChirp [Hz]
  double sweep_time = 0.0;  ///< kChirp: f goes linearly from f_start to f_end over this [s]
                            ///< kMultisine: how long it lasts from start_time [s]
  /// kChirp: after sweep_time the sweep ends (the value is `offset`) instead of holding f_end.
  /// A frequency-response record needs the input to stop: see experiments/frequency_response.h.
  bool end_after_sweep = false;
  /// kChirp: the amplitude fades to 0 over the sweep's last `taper_time` seconds (a raised
  /// cosine), so that the sweep ends with neither its value nor its rate jumping: a rate that
  /// steps is an acceleration spike to a feedforward through the drive's loop.
  double taper_time = 0.0;
  std::size_t num_steps = 0;
  std::array<double, kMaxSteps> step_times{};   ///< kSteps: strictly increasing [s]
  std::array<double, kMaxSteps> step_values{};  ///< value from step_times[i] on
  /// kSteps: each step's change is made over this time [s] from its step time by the
  /// minimum-jerk blend s(u) = 10u^3 - 15u^4 + 6u^5 (u = (t - t_i) / T), so value, rate and
  /// acceleration are continuous and the rate, 1.875 h / T at most, is known to the force law's
  /// feedforward. Overlapping transitions add. 0: sharp steps (a scripted mode schedule, a
  /// disturbance).
  double transition_time = 0.0;
  /// kMultisine: sum_i amplitude cos(2 pi h_i (t - start_time) / period + phi_i) over
  /// [start_time, start_time + sweep_time], faded in over its first taper_time seconds and out
  /// over its last by raised cosines (no step in value or rate), `offset` outside. Its lines are
  /// harmonics h_i of 1 / period: over whole periods each is an exact DFT bin (identification/
  /// multisine.h designs it).
  double start_time = 0.0;
  double period = 0.0;
  std::size_t num_lines = 0;
  std::array<int, kMaxLines> harmonics{};
  std::array<double, kMaxLines> line_phases{};
  /// kMultisine: line i's amplitude is amplitude * line_scales[i] (1 unless the design shapes
  /// its spectrum: identification::MultisineDesign::amplitude_exponent).
  std::array<double, kMaxLines> line_scales = unit_scales();

  double value_at(double t) const;
  /// d/dt of value_at (0 for constants and between sharp steps).
  double derivative_at(double t) const;
  /// Largest |value| the profile can take.
  double max_abs() const;
  /// Largest |d/dt| of the profile seen through a first-order lag of time constant `lag` [s]
  /// (a step of height h then rises at h / lag at most; with lag 0 a step's rate is infinite).
  double max_rate(double lag) const;

 private:
  static constexpr std::array<double, kMaxLines> unit_scales() {
    std::array<double, kMaxLines> a{};
    for (double& x : a) x = 1.0;
    return a;
  }
};

}  // namespace seactl
