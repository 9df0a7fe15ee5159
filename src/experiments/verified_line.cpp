#include "seactl/experiments/verified_line.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace seactl::experiments {
namespace {

double db(double x) { return 20.0 * std::log10(x); }

}  // namespace

VerifiedLine verify_line(const identification::LineResponse& l, std::complex<double> predicted,
                         const LineTolerance& t, double predicted_standard_error) {
  VerifiedLine v;
  v.measured = l;
  v.predicted = predicted;
  v.predicted_standard_error = predicted_standard_error;
  const std::complex<double> ratio = l.response / predicted;
  v.gain_error_db = db(std::abs(ratio));
  v.phase_error_deg = std::arg(ratio) * 180.0 / std::numbers::pi;
  // Three standard errors of the difference, as dB and degrees of the measured magnitude.
  const double se = predicted_standard_error > 0.0
                        ? std::hypot(l.standard_error, predicted_standard_error)
                        : l.standard_error;
  const double rel = std::min(0.9, 3.0 * se / std::abs(l.response));
  v.allowed_gain_db = t.gain_db - db(1.0 - rel);
  v.allowed_phase_deg = t.phase_deg + std::asin(rel) * 180.0 / std::numbers::pi;
  v.compared = l.frequency <= t.to_hz;
  return v;
}

LinesVerdict judge_lines(const std::vector<VerifiedLine>& lines) {
  LinesVerdict r;
  r.worst_gain = r.worst_phase = lines.size();
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const VerifiedLine& v = lines[i];
    const double g = db(std::abs(v.measured.response));
    if (g > r.measured_peak_db) {
      r.measured_peak_db = g;
      r.peak_frequency_hz = v.measured.frequency;
    }
    if (!v.compared) continue;
    const double ge = std::abs(v.gain_error_db) - v.allowed_gain_db;
    const double pe = std::abs(v.phase_error_deg) - v.allowed_phase_deg;
    ++r.compared;
    if (ge > 0.0 || pe > 0.0) ++r.differing;
    if (ge > r.worst_gain_excess_db) {
      r.worst_gain_excess_db = ge;
      r.worst_gain_hz = v.measured.frequency;
      r.worst_gain = i;
    }
    if (pe > r.worst_phase_excess_deg) {
      r.worst_phase_excess_deg = pe;
      r.worst_phase_hz = v.measured.frequency;
      r.worst_phase = i;
    }
  }
  return r;
}

double worst_gain_error_db(const std::vector<VerifiedLine>& lines) {
  double w = 0.0;
  for (const VerifiedLine& v : lines) {
    if (v.compared) w = std::max(w, std::abs(v.gain_error_db));
  }
  return w;
}

double worst_phase_error_deg(const std::vector<VerifiedLine>& lines) {
  double w = 0.0;
  for (const VerifiedLine& v : lines) {
    if (v.compared) w = std::max(w, std::abs(v.phase_error_deg));
  }
  return w;
}

std::string lines_verdict_text(const std::vector<VerifiedLine>& lines, const LinesVerdict& v,
                               const LineTolerance& t, const std::string& what) {
  if (v.differing == 0) return {};
  std::string why;
  char b[320];
  std::snprintf(b, sizeof b, "%d of %d lines up to %.0f Hz differ from the design's prediction",
                v.differing, v.compared, t.to_hz);
  why += b;
  if (v.worst_gain < lines.size() && v.worst_gain_excess_db > 0.0) {
    const VerifiedLine& w = lines[v.worst_gain];
    std::snprintf(b, sizeof b,
                  "; at %.1f Hz %s follows its reference with %+.1f dB where the design predicts "
                  "%+.1f dB (%+.1f dB; allowed +-%.1f)",
                  w.measured.frequency, what.c_str(), db(std::abs(w.measured.response)),
                  db(std::abs(w.predicted)), w.gain_error_db, w.allowed_gain_db);
    why += b;
  }
  if (v.worst_phase < lines.size() && v.worst_phase_excess_deg > 0.0) {
    const VerifiedLine& w = lines[v.worst_phase];
    const double lag_ms = -w.phase_error_deg / 360.0 / w.measured.frequency * 1e3;
    std::snprintf(b, sizeof b,
                  "; at %.1f Hz its phase is %+.0f deg off the prediction (allowed +-%.0f): "
                  "%.2f ms %s than the design's loop",
                  w.measured.frequency, w.phase_error_deg, w.allowed_phase_deg, std::fabs(lag_ms),
                  lag_ms > 0.0 ? "later" : "earlier");
    why += b;
  }
  return why;
}

}  // namespace seactl::experiments
