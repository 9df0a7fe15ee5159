#pragma once

#include <cstdint>

#include "seactl/model/signal_profile.h"

namespace seactl::identification {

/// A periodic multisine for identification (Pintelon and Schoukens, "System Identification: A
/// Frequency Domain Approach", ch. 2): `lines` harmonics of 1 / period, spread logarithmically
/// over [f_min, f_max], each with a random phase (a fixed seed: the same signal every run) and
/// the same amplitude, or one falling as f^-amplitude_exponent. Over whole periods each line is an
/// exact DFT bin, so the response at it is read without leakage, and the periods' spread gives its
/// standard error.
struct MultisineDesign {
  double period = 4.096;  ///< [s]: its frequency resolution is 1 / period
  double f_min = 1.0;     ///< [Hz]
  double f_max = 200.0;   ///< [Hz], below the Nyquist frequency of the loop
  int lines = 48;         ///< at most SignalProfile::kMaxLines
  double rms = 5.0;  ///< [the command unit] of the whole signal (each line sqrt(2 / lines) of it)
  int periods = 5;   ///< measured periods (the spread needs 2 at least)
  std::uint32_t seed = 1;  ///< of the phases
  /// Line i's amplitude in proportion to (f_i / f_1)^-amplitude_exponent: 0, all the same; 1,
  /// the same rate at each line (a position reference whose every line asks the same speed, so
  /// that the high lines do not ask the drive for a torque the low ones never need).
  double amplitude_exponent = 0.0;
};

/// The design's signal as a SignalProfile starting at `start_time`: a fade-in period (a raised
/// cosine over it: the transient, not analysed), `periods` whole periods, a fade-out period.
/// Lines that fall on the same harmonic (below 1 / period apart) are merged, so the profile may
/// have fewer lines than asked: num_lines says how many. Throws std::invalid_argument for a
/// design that has no line or cannot be sampled (f_max at or above the Nyquist frequency of
/// `sample_time`).
SignalProfile make_multisine(const MultisineDesign& d, double start_time, double sample_time);

/// When the measured periods begin and end in such a profile [s].
inline double measured_start(const SignalProfile& m) { return m.start_time + m.period; }
inline double measured_end(const SignalProfile& m) {
  return m.start_time + m.sweep_time - m.period;
}

}  // namespace seactl::identification
