#include "seactl/identification/multisine.h"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace seactl::identification {

SignalProfile make_multisine(const MultisineDesign& d, double start_time, double sample_time) {
  if (!(d.period > 0.0) || !(d.f_min > 0.0) || !(d.f_max > d.f_min) || d.lines < 1 ||
      d.lines > static_cast<int>(SignalProfile::kMaxLines) || d.periods < 2 || !(d.rms > 0.0)) {
    throw std::invalid_argument(
        "make_multisine: a design with 1-64 lines in 0 < f_min < f_max, "
        "a positive period and rms, and at least 2 periods");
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
  // Each line A cos(...): the sum's mean square is N A^2 / 2.
  p.amplitude = d.rms * std::sqrt(2.0 / static_cast<double>(p.num_lines));
  p.sweep_time = (d.periods + 2) * d.period;
  p.taper_time = d.period;
  return p;
}

}  // namespace seactl::identification
