#pragma once

#include <complex>
#include <cstddef>
#include <vector>

namespace seactl::experiments {

/// A frequency response H(f) = Y(f) / U(f) estimated from one record of an input u and an
/// output y sampled every T_s, as the ratio of their discrete-time Fourier transforms
///   X(f) = sum_n x[n] exp(-j 2 pi f n T_s)
/// at any frequencies f (not only the DFT bins). For a discrete LTI system whose input is zero
/// outside the record and whose output has decayed to zero by the record's end (a chirp
/// followed by a rest), Y(f) = H(exp(j 2 pi f T_s)) U(f) holds exactly: no window, no leakage,
/// no quasi-stationarity assumption about the sweep. What is left is the output's tail beyond
/// the record, noise and the plant's nonlinearity, all in the measured ratio. Not for the
/// real-time thread (it allocates).
struct FrequencyResponse {
  std::vector<double> frequency;               ///< [Hz], increasing
  std::vector<std::complex<double>> response;  ///< H at each frequency
  std::vector<double> input_magnitude;         ///< |U(f)| [input unit s]: how well excited
  std::size_t size() const { return frequency.size(); }
  double magnitude_db(std::size_t i) const;
  /// Phase [deg], unwrapped from the lowest frequency on (continuous along the curve).
  std::vector<double> phase_deg() const;
};

/// `n` log-spaced frequencies in [f_lo, f_hi] [Hz] (n >= 2, 0 < f_lo < f_hi).
std::vector<double> log_frequencies(double f_lo, double f_hi, std::size_t n);

/// H = Y / U at `frequencies` from the records `u` and `y` (same length) sampled every
/// `sample_time` [s].
FrequencyResponse estimate_frequency_response(const std::vector<double>& u,
                                              const std::vector<double>& y, double sample_time,
                                              const std::vector<double>& frequencies);

/// The figures the SRPAR paper reads off a closed-loop force response (Fig. 9): the peak
/// magnitude, the -3 dB bandwidth and the phase there. |H| is taken against 0 dB, which is the
/// closed loop's gain at DC when it has integral action.
struct ClosedLoopFigures {
  double peak_magnitude_db = 0.0;  ///< max |H| over the evaluated frequencies [dB]
  double peak_frequency = 0.0;     ///< where [Hz]
  /// The first frequency at which |H| falls through -3 dB, interpolated in dB against log f
  /// [Hz]; NaN if |H| stays above -3 dB up to the highest evaluated frequency (or starts below).
  double bandwidth = 0.0;
  double phase_at_cutoff_deg = 0.0;  ///< the unwrapped phase at `bandwidth` [deg] (NaN likewise)
};
ClosedLoopFigures closed_loop_figures(const FrequencyResponse& h);

}  // namespace seactl::experiments
