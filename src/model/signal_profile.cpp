#include "seactl/model/signal_profile.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace seactl {

double SignalProfile::value_at(double t) const {
  switch (type) {
    case Type::kZero:
      return 0.0;
    case Type::kConstant:
      return offset;
    case Type::kSine:
      return offset + amplitude * std::sin(2.0 * std::numbers::pi * frequency * t + phase);
    case Type::kChirp: {
      // Linear chirp: instantaneous frequency f0 + (f1 - f0) t / T, held at f1 after T (or
      // ended there).
      if (end_after_sweep && t > sweep_time) return offset;
      const double tt = t < sweep_time ? t : sweep_time;
      const double k = (f_end - f_start) / sweep_time;
      double ph = 2.0 * std::numbers::pi * (f_start * tt + 0.5 * k * tt * tt);
      if (t > sweep_time) ph += 2.0 * std::numbers::pi * f_end * (t - sweep_time);
      return offset + amplitude * std::sin(ph);
    }
    case Type::kSteps: {
      double v = 0.0;
      for (std::size_t i = 0; i < num_steps && step_times[i] <= t; ++i) v = step_values[i];
      return v;
    }
  }
  return 0.0;
}

double SignalProfile::derivative_at(double t) const {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  switch (type) {
    case Type::kSine:
      return amplitude * kTwoPi * frequency * std::cos(kTwoPi * frequency * t + phase);
    case Type::kChirp: {
      if (end_after_sweep && t > sweep_time) return 0.0;
      const double tt = t < sweep_time ? t : sweep_time;
      const double k = (f_end - f_start) / sweep_time;
      double ph = kTwoPi * (f_start * tt + 0.5 * k * tt * tt);
      if (t > sweep_time) ph += kTwoPi * f_end * (t - sweep_time);
      const double f_now = t < sweep_time ? f_start + k * t : f_end;
      return amplitude * std::cos(ph) * kTwoPi * f_now;
    }
    default:
      return 0.0;
  }
}

double SignalProfile::max_rate(double lag) const {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  // A step of height h through the lag rises at h / lag at most (unbounded without a lag).
  const auto step_rate = [lag](double h) {
    if (h == 0.0) return 0.0;
    return lag > 0.0 ? h / lag : std::numeric_limits<double>::infinity();
  };
  switch (type) {
    case Type::kZero:
    case Type::kConstant:
      return 0.0;
    case Type::kSine:
      return amplitude * kTwoPi * frequency;
    case Type::kChirp:
      // The sweep's end (if it ends) drops the sine's value to the offset: a step of at most
      // the amplitude.
      return std::max(amplitude * kTwoPi * std::max(f_start, f_end),
                      end_after_sweep ? step_rate(amplitude) : 0.0);
    case Type::kSteps: {
      // value_at is 0 before the first step.
      double h = 0.0, v = 0.0;
      for (std::size_t i = 0; i < num_steps; ++i) {
        h = std::max(h, std::abs(step_values[i] - v));
        v = step_values[i];
      }
      return step_rate(h);
    }
  }
  return 0.0;
}

double SignalProfile::max_abs() const {
  switch (type) {
    case Type::kZero:
      return 0.0;
    case Type::kConstant:
      return std::abs(offset);
    case Type::kSine:
    case Type::kChirp:
      return std::abs(offset) + amplitude;
    case Type::kSteps: {
      double m = 0.0;
      for (std::size_t i = 0; i < num_steps; ++i) m = std::max(m, std::abs(step_values[i]));
      return m;
    }
  }
  return 0.0;
}

}  // namespace seactl
