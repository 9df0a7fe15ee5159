#include "seactl/identification/line_response.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <stdexcept>

#include "seactl/identification/multisine.h"

namespace seactl::identification {
namespace {

struct Window {
  std::size_t first = 0;   ///< sample of the first measured period's start
  std::size_t length = 0;  ///< N, samples per period
  std::size_t periods = 0;
};

Window window(const SignalProfile& m, std::size_t samples, double ts) {
  if (m.type != SignalProfile::Type::kMultisine || m.num_lines == 0) {
    throw std::invalid_argument("line_responses: the excitation is not a multisine");
  }
  const double n = m.period / ts;
  if (std::abs(n - std::round(n)) > 1e-6 * n) {
    throw std::invalid_argument("line_responses: the period is not a whole number of samples");
  }
  Window w;
  w.length = static_cast<std::size_t>(std::lround(n));
  w.first = static_cast<std::size_t>(std::lround(measured_start(m) / ts));
  w.periods =
      static_cast<std::size_t>(std::lround((measured_end(m) - measured_start(m)) / m.period));
  if (w.periods < 2 || w.first + w.periods * w.length > samples) {
    throw std::invalid_argument("line_responses: the records do not hold two measured periods");
  }
  return w;
}

/// One-sided DFT amplitude of x over [first, first + N) at bin h: (2 / N) sum x e^{-j 2 pi h m /
/// N}.
std::complex<double> bin(const std::vector<double>& x, std::size_t first, std::size_t n, int h) {
  std::complex<double> s{};
  const double w = -2.0 * std::numbers::pi * h / static_cast<double>(n);
  for (std::size_t m = 0; m < n; ++m)
    s += x[first + m] * std::polar(1.0, w * static_cast<double>(m));
  return s * (2.0 / static_cast<double>(n));
}

}  // namespace

std::vector<LineResponse> line_responses(const SignalProfile& m, const std::vector<double>& u,
                                         const std::vector<double>& y, double ts) {
  if (u.size() != y.size()) throw std::invalid_argument("line_responses: u and y differ in length");
  const Window w = window(m, u.size(), ts);
  std::vector<LineResponse> out;
  out.reserve(m.num_lines);
  for (std::size_t i = 0; i < m.num_lines; ++i) {
    const int h = m.harmonics[i];
    std::complex<double> mean{};
    std::vector<std::complex<double>> g(w.periods);
    double au = 0.0, ay = 0.0;
    for (std::size_t p = 0; p < w.periods; ++p) {
      const std::size_t first = w.first + p * w.length;
      const std::complex<double> U = bin(u, first, w.length, h), Y = bin(y, first, w.length, h);
      g[p] = Y / U;
      mean += g[p];
      au += std::abs(U);
      ay += std::abs(Y);
    }
    const double P = static_cast<double>(w.periods);
    mean /= P;
    double var = 0.0;
    for (const auto& gp : g) var += std::norm(gp - mean);
    var /= (P - 1.0);
    LineResponse r;
    r.frequency = h / m.period;
    r.response = mean;
    r.standard_error = std::sqrt(var / P);
    r.input_amplitude = au / P;
    r.output_amplitude = ay / P;
    out.push_back(r);
  }
  return out;
}

double unexcited_rms(const SignalProfile& m, const std::vector<double>& y, double ts) {
  const Window w = window(m, y.size(), ts);
  const int lo = m.harmonics[0], hi = m.harmonics[m.num_lines - 1];
  double sum = 0.0;
  std::size_t count = 0, next = 0;
  for (int h = lo + 1; h < hi; ++h) {
    while (next < m.num_lines && m.harmonics[next] < h) ++next;
    if (next < m.num_lines && m.harmonics[next] == h) continue;
    for (std::size_t p = 0; p < w.periods; ++p) {
      sum += std::norm(bin(y, w.first + p * w.length, w.length, h));
      ++count;
    }
  }
  return count > 0 ? std::sqrt(sum / static_cast<double>(count)) : 0.0;
}

std::vector<double> periodic_waveform(const SignalProfile& m, const std::vector<double>& y,
                                      double ts, int derivative_order, double f_max) {
  const Window w = window(m, y.size(), ts);
  // Up to f_max and below the Nyquist bin (N / 2).
  const int top = std::min(static_cast<int>(std::floor(f_max * m.period + 1e-9)),
                           static_cast<int>(w.length / 2) - 1);
  std::vector<double> out(w.length, 0.0);
  for (int h = 1; h <= top; ++h) {
    std::complex<double> mean{};
    for (std::size_t p = 0; p < w.periods; ++p) mean += bin(y, w.first + p * w.length, w.length, h);
    mean /= static_cast<double>(w.periods);
    // d/dt of Re(Y e^{j omega t}) is Re(j omega Y e^{j omega t}).
    const std::complex<double> jw(0.0, 2.0 * std::numbers::pi * h / m.period);
    for (int d = 0; d < derivative_order; ++d) mean *= jw;
    const double step = 2.0 * std::numbers::pi * h / static_cast<double>(w.length);
    for (std::size_t k = 0; k < w.length; ++k) {
      out[k] += (mean * std::polar(1.0, step * static_cast<double>(k))).real();
    }
  }
  return out;
}

}  // namespace seactl::identification
