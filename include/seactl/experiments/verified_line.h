#pragma once

#include <complex>
#include <cstddef>
#include <string>
#include <vector>

#include "seactl/identification/line_response.h"

namespace seactl::experiments {

/// One line of a closed-loop multisine measured beside what the design predicts there
/// (`seactl verify`, on either rig).
struct VerifiedLine {
  identification::LineResponse measured;
  std::complex<double> predicted;
  double predicted_standard_error = 0.0;  ///< a simulated prediction's own (0: analytic)
  double gain_error_db = 0.0;    ///< 20 log10 |measured / predicted|
  double phase_error_deg = 0.0;  ///< arg(measured / predicted), in (-180, 180]
  double allowed_gain_db = 0.0;  ///< the tolerance plus three standard errors
  double allowed_phase_deg = 0.0;
  bool compared = false;  ///< at or below the tolerances' upper frequency
};

/// What may differ at a line: the magnitude by gain_db and the phase by phase_deg, each beyond
/// three of the line's standard errors, at the lines up to to_hz.
struct LineTolerance {
  double gain_db = 1.5;
  double phase_deg = 15.0;
  double to_hz = 50.0;
};

/// The line measured against its prediction under the tolerance. A prediction that is itself
/// measured (a simulation's lines) has a standard error too: the two add in quadrature.
VerifiedLine verify_line(const identification::LineResponse& measured,
                         std::complex<double> predicted, const LineTolerance& t,
                         double predicted_standard_error = 0.0);

/// The verdict over a record's lines: how many of the compared ones differ, and the worst (its
/// error beyond what is allowed: <= 0 within), with where it is.
struct LinesVerdict {
  int compared = 0, differing = 0;
  double worst_gain_excess_db = -1e300, worst_phase_excess_deg = -1e300;
  double worst_gain_hz = 0.0, worst_phase_hz = 0.0;
  std::size_t worst_gain = 0, worst_phase = 0;  ///< their indices (lines.size(): none)
  double measured_peak_db = -1e300, peak_frequency_hz = 0.0;  ///< the largest |measured|
};
LinesVerdict judge_lines(const std::vector<VerifiedLine>& lines);

/// The largest |gain error| [dB] and |phase error| [deg] over the compared lines.
double worst_gain_error_db(const std::vector<VerifiedLine>& lines);
double worst_phase_error_deg(const std::vector<VerifiedLine>& lines);

/// The verdict in a drive engineer's words (empty if no line differs): how many lines differ,
/// the worst magnitude ("at 4.9 Hz the <what> follows its reference with +2.1 dB where the
/// design predicts ...") and the worst phase, as a time ("0.42 ms later than the design's
/// loop"). `what` names the output ("the force", "the link").
std::string lines_verdict_text(const std::vector<VerifiedLine>& lines, const LinesVerdict& v,
                               const LineTolerance& t, const std::string& what);

}  // namespace seactl::experiments
