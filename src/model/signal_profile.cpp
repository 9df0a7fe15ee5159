#include "seactl/model/signal_profile.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace seactl {
namespace {

// The minimum-jerk blend (Flash & Hogan 1985) of a step over [0, 1] and its derivative: zero
// rate and acceleration at both ends, monotone, 1.875 its peak rate (at u = 1/2).
double blend(double u) {
  if (u <= 0.0) return 0.0;
  if (u >= 1.0) return 1.0;
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}
double blend_rate(double u) {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  const double w = u * (1.0 - u);
  return 30.0 * w * w;
}
constexpr double kBlendPeakRate = 1.875;

// The chirp's taper: 1 up to sweep_time - taper, then a raised cosine to 0 at sweep_time.
double taper(const SignalProfile& p, double t) {
  const double from = p.sweep_time - p.taper_time;
  if (!(p.taper_time > 0.0) || t <= from) return 1.0;
  if (t >= p.sweep_time) return 0.0;
  return 0.5 * (1.0 + std::cos(std::numbers::pi * (t - from) / p.taper_time));
}
double taper_rate(const SignalProfile& p, double t) {
  const double from = p.sweep_time - p.taper_time;
  if (!(p.taper_time > 0.0) || t <= from || t >= p.sweep_time) return 0.0;
  return -0.5 * std::numbers::pi / p.taper_time *
         std::sin(std::numbers::pi * (t - from) / p.taper_time);
}

// The multisine's fade: 0 to 1 over its first taper_time, 1 to 0 over its last, with its rate.
double fade(const SignalProfile& p, double tau) {
  if (tau <= 0.0 || tau >= p.sweep_time) return 0.0;
  if (!(p.taper_time > 0.0)) return 1.0;
  const double d = std::min(tau, p.sweep_time - tau);
  if (d >= p.taper_time) return 1.0;
  return 0.5 * (1.0 - std::cos(std::numbers::pi * d / p.taper_time));
}
double fade_rate(const SignalProfile& p, double tau) {
  if (tau <= 0.0 || tau >= p.sweep_time || !(p.taper_time > 0.0)) return 0.0;
  const bool rising = tau < p.sweep_time - tau;
  const double d = rising ? tau : p.sweep_time - tau;
  if (d >= p.taper_time) return 0.0;
  const double r =
      0.5 * std::numbers::pi / p.taper_time * std::sin(std::numbers::pi * d / p.taper_time);
  return rising ? r : -r;
}
// The lines' sum and its rate at tau from the start.
double lines(const SignalProfile& p, double tau) {
  double v = 0.0;
  for (std::size_t i = 0; i < p.num_lines; ++i) {
    v += p.line_scales[i] *
         std::cos(2.0 * std::numbers::pi * p.harmonics[i] * tau / p.period + p.line_phases[i]);
  }
  return p.amplitude * v;
}
double lines_rate(const SignalProfile& p, double tau) {
  double r = 0.0;
  for (std::size_t i = 0; i < p.num_lines; ++i) {
    const double w = 2.0 * std::numbers::pi * p.harmonics[i] / p.period;
    r -= p.line_scales[i] * w * std::sin(w * tau + p.line_phases[i]);
  }
  return p.amplitude * r;
}

}  // namespace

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
      return offset + amplitude * (end_after_sweep ? taper(*this, t) : 1.0) * std::sin(ph);
    }
    case Type::kMultisine: {
      const double tau = t - start_time;
      const double f = fade(*this, tau);
      return f > 0.0 ? offset + f * lines(*this, tau) : offset;
    }
    case Type::kSteps: {
      if (transition_time <= 0.0) {
        double v = 0.0;
        for (std::size_t i = 0; i < num_steps && step_times[i] <= t; ++i) v = step_values[i];
        return v;
      }
      // Sum of each step's change through its blend: with weights s_i >= s_{i+1} in [0, 1] the
      // value stays within the hull of 0 and the step values.
      double v = 0.0, before = 0.0;
      for (std::size_t i = 0; i < num_steps && step_times[i] <= t; ++i) {
        v += (step_values[i] - before) * blend((t - step_times[i]) / transition_time);
        before = step_values[i];
      }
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
      if (!end_after_sweep) return amplitude * std::cos(ph) * kTwoPi * f_now;
      return amplitude * (taper(*this, t) * std::cos(ph) * kTwoPi * f_now +
                          taper_rate(*this, t) * std::sin(ph));
    }
    case Type::kSteps: {
      if (transition_time <= 0.0) return 0.0;
      double r = 0.0, before = 0.0;
      for (std::size_t i = 0; i < num_steps && step_times[i] <= t; ++i) {
        r += (step_values[i] - before) * blend_rate((t - step_times[i]) / transition_time);
        before = step_values[i];
      }
      return r / transition_time;
    }
    case Type::kMultisine: {
      const double tau = t - start_time;
      if (tau <= 0.0 || tau >= sweep_time) return 0.0;
      return fade(*this, tau) * lines_rate(*this, tau) + fade_rate(*this, tau) * lines(*this, tau);
    }
    default:
      return 0.0;
  }
}

double SignalProfile::max_rate(double lag) const {
  constexpr double kPi = std::numbers::pi;
  constexpr double kTwoPi = 2.0 * kPi;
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
      // A taper adds at most A pi / (2 tau) to the sine's rate and ends it without a step.
      if (end_after_sweep && taper_time > 0.0) {
        return amplitude * (kTwoPi * std::max(f_start, f_end) + 0.5 * kPi / taper_time);
      }
      return std::max(amplitude * kTwoPi * std::max(f_start, f_end),
                      end_after_sweep ? step_rate(amplitude) : 0.0);
    case Type::kSteps: {
      // value_at is 0 before the first step.
      double h = 0.0, v = 0.0;
      for (std::size_t i = 0; i < num_steps; ++i) {
        h = std::max(h, std::abs(step_values[i] - v));
        v = step_values[i];
      }
      if (transition_time <= 0.0) return step_rate(h);
      // Blended: at any time the transitions under way are those begun within T; their rates
      // add, each at most 1.875 |h_i| / T. A first-order lag after it does not raise the peak
      // (its output's rate is the input's rate through a positive kernel of unit area).
      double worst = 0.0;
      for (std::size_t i = 0; i < num_steps; ++i) {
        double sum = 0.0, before_j = i > 0 ? step_values[i - 1] : 0.0;
        for (std::size_t j = i; j < num_steps && step_times[j] < step_times[i] + transition_time;
             ++j) {
          sum += std::abs(step_values[j] - before_j);
          before_j = step_values[j];
        }
        worst = std::max(worst, sum);
      }
      return kBlendPeakRate * worst / transition_time;
    }
    case Type::kMultisine: {
      // Each line's rate at most A s_i w_i; the fade adds at most pi / (2 taper) times the
      // lines' sum, itself at most A sum s_i.
      double r = 0.0, sum = 0.0;
      for (std::size_t i = 0; i < num_lines; ++i) {
        r += line_scales[i] * kTwoPi * harmonics[i] / period;
        sum += line_scales[i];
      }
      const double fade_part = taper_time > 0.0 ? 0.5 * kPi / taper_time * sum : 0.0;
      return amplitude * (r + fade_part);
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
    case Type::kMultisine: {
      // The bound of the lines' sum (their crest, for the phases chosen, is lower).
      double sum = 0.0;
      for (std::size_t i = 0; i < num_lines; ++i) sum += line_scales[i];
      return std::abs(offset) + amplitude * sum;
    }
  }
  return 0.0;
}

}  // namespace seactl
