#include "seactl/experiments/frequency_response.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace seactl::experiments {
namespace {

using C = std::complex<double>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = 180.0 / std::numbers::pi;

}  // namespace

double FrequencyResponse::magnitude_db(std::size_t i) const {
  return 20.0 * std::log10(std::abs(response[i]));
}

std::vector<double> FrequencyResponse::phase_deg() const {
  std::vector<double> out(response.size());
  double prev = 0.0;
  for (std::size_t i = 0; i < response.size(); ++i) {
    double p = std::arg(response[i]) * kDeg;
    if (i > 0) p += 360.0 * std::round((prev - p) / 360.0);
    out[i] = prev = p;
  }
  return out;
}

std::vector<double> log_frequencies(double f_lo, double f_hi, std::size_t n) {
  if (!(f_lo > 0.0) || !(f_hi > f_lo) || n < 2) {
    throw std::invalid_argument("log_frequencies: expected 0 < f_lo < f_hi and n >= 2");
  }
  std::vector<double> f(n);
  const double r = std::log(f_hi / f_lo) / static_cast<double>(n - 1);
  for (std::size_t i = 0; i < n; ++i) f[i] = f_lo * std::exp(r * static_cast<double>(i));
  f.back() = f_hi;
  return f;
}

FrequencyResponse estimate_frequency_response(const std::vector<double>& u,
                                              const std::vector<double>& y, double sample_time,
                                              const std::vector<double>& frequencies) {
  if (u.size() != y.size() || u.empty()) {
    throw std::invalid_argument(
        "estimate_frequency_response: u and y must be non-empty, same size");
  }
  FrequencyResponse h;
  h.frequency = frequencies;
  h.response.reserve(frequencies.size());
  h.input_magnitude.reserve(frequencies.size());
  for (double f : frequencies) {
    // The phasor exp(-j w n T_s) by rotation, re-anchored every 1024 samples to an exact value
    // so the rounding of 10^5 products does not accumulate (|error| stays ~1e-13).
    const double w = 2.0 * std::numbers::pi * f * sample_time;
    const C step = std::polar(1.0, -w);
    C z = 1.0, su = 0.0, sy = 0.0;
    for (std::size_t n = 0; n < u.size(); ++n) {
      if ((n & 1023u) == 0) z = std::polar(1.0, -w * static_cast<double>(n));
      su += u[n] * z;
      sy += y[n] * z;
      z *= step;
    }
    h.response.push_back(sy / su);
    h.input_magnitude.push_back(std::abs(su) * sample_time);
  }
  return h;
}

ClosedLoopFigures closed_loop_figures(const FrequencyResponse& h) {
  ClosedLoopFigures r;
  r.bandwidth = r.phase_at_cutoff_deg = kNaN;
  if (h.size() == 0) return r;
  const std::vector<double> phase = h.phase_deg();
  r.peak_magnitude_db = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (h.magnitude_db(i) > r.peak_magnitude_db) {
      r.peak_magnitude_db = h.magnitude_db(i);
      r.peak_frequency = h.frequency[i];
    }
  }
  if (h.magnitude_db(0) < -3.0) return r;
  for (std::size_t i = 1; i < h.size(); ++i) {
    const double a = h.magnitude_db(i - 1) + 3.0, b = h.magnitude_db(i) + 3.0;
    if (a >= 0.0 && b < 0.0) {
      const double t = a / (a - b);
      const double la = std::log(h.frequency[i - 1]), lb = std::log(h.frequency[i]);
      r.bandwidth = std::exp(la + t * (lb - la));
      r.phase_at_cutoff_deg = phase[i - 1] + t * (phase[i] - phase[i - 1]);
      break;
    }
  }
  return r;
}

}  // namespace seactl::experiments
