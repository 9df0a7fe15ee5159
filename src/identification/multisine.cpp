#include "seactl/identification/multisine.h"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace seactl::identification {

SignalProfile make_multisine(const MultisineDesign& d, double start_time, double sample_time) {
  if (!(d.period > 0.0) || !(d.f_min > 0.0) || !(d.f_max > d.f_min) || d.lines < 1 ||
      d.lines > static_cast<int>(SignalProfile::kMaxLines) || d.periods < 2 || !(d.rms > 0.0) ||
      !(d.amplitude_exponent >= 0.0 && d.amplitude_exponent <= 4.0)) {
    throw std::invalid_argument(
        "make_multisine: a design with 1-64 lines in 0 < f_min < f_max, "
        "a positive period and rms, at least 2 periods and an amplitude exponent in [0, 4]");
  }
  if (!(d.f_max < 0.5 / sample_time)) {
    throw std::invalid_argument("make_multisine: f_max at or above the Nyquist frequency");
  }
  SignalProfile p;
  p.type = SignalProfile::Type::kMultisine;
  p.start_time = start_time;
  p.period = d.period;
  // Log-spaced harmonics, rounded to whole bins, duplicates merged (at low frequency several
  // log steps fall in one bin); bin 0 (DC) is never one.
  std::mt19937 rng(d.seed);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * std::numbers::pi);
  int last = 0;
  for (int i = 0; i < d.lines; ++i) {
    const double f = d.lines == 1 ? d.f_min
                                  : d.f_min * std::pow(d.f_max / d.f_min,
                                                       static_cast<double>(i) / (d.lines - 1));
    const int h = std::max(1, static_cast<int>(std::lround(f * d.period)));
    if (h <= last) continue;
    p.harmonics[p.num_lines] = h;
    p.line_phases[p.num_lines] = phase(rng);
    ++p.num_lines;
    last = h;
  }
  // Each line A s_i cos(...): the sum's mean square is A^2 sum s_i^2 / 2 (N A^2 / 2 unshaped).
  double sum_squares = 0.0;
  for (std::size_t i = 0; i < p.num_lines; ++i) {
    const double s =
        d.amplitude_exponent == 0.0
            ? 1.0
            : std::pow(static_cast<double>(p.harmonics[i]) / p.harmonics[0], -d.amplitude_exponent);
    p.line_scales[i] = s;
    sum_squares += s * s;
  }
  p.amplitude = d.rms * std::sqrt(2.0 / sum_squares);
  p.sweep_time = (d.periods + 2) * d.period;
  p.taper_time = d.period;
  return p;
}

}  // namespace seactl::identification
