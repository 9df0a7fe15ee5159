#pragma once

#include <complex>
#include <cstddef>
#include <vector>

#include "seactl/model/signal_profile.h"

namespace seactl::identification {

/// The measured response y/u at one line of a periodic excitation: the mean over the periods of
/// Y_p / U_p at that DFT bin and its standard error (the periods' spread / sqrt(P)), with the
/// input's and output's amplitude there.
struct LineResponse {
  double frequency = 0.0;           ///< [Hz]
  std::complex<double> response{};  ///< mean of Y_p / U_p
  double standard_error = 0.0;      ///< |.| of the mean's standard error
  double input_amplitude = 0.0;     ///< |U| (one-sided amplitude)
  double output_amplitude = 0.0;    ///< |Y|
};

/// The response at each line of `excitation` (a kMultisine profile), from u and y sampled at
/// `sample_time` from t = 0 (sample n at n T_s), over the profile's measured periods. The
/// period must be a whole number of samples and the records long enough; throws
/// std::invalid_argument otherwise.
std::vector<LineResponse> line_responses(const SignalProfile& excitation,
                                         const std::vector<double>& u, const std::vector<double>& y,
                                         double sample_time);

/// The amplitude spectrum of y at the bins of the measured periods that no line excites,
/// between the lowest and the highest line: the noise (and the distortion) beside the lines,
/// as an RMS per bin over the periods (one-sided amplitude).
double unexcited_rms(const SignalProfile& excitation, const std::vector<double>& y,
                     double sample_time);

/// The periodic part of y up to `f_max`, differentiated `derivative_order` times, over one
/// period: y's one-sided amplitude at every harmonic of 1 / period up to f_max (the lines, and
/// the distortion between them that repeats each period), averaged over the measured periods
/// so that what does not repeat (noise) averages down, summed back into the period's N samples
/// (sample m at m T_s from a measured period's start). Of a position with order 2: the
/// acceleration over a period, its extremes without the encoder's counts differenced twice.
/// Throws as line_responses() does.
std::vector<double> periodic_waveform(const SignalProfile& excitation, const std::vector<double>& y,
                                      double sample_time, int derivative_order, double f_max);

}  // namespace seactl::identification
