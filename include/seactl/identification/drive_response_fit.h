#pragma once

#include <complex>
#include <vector>

#include "seactl/identification/line_response.h"

namespace seactl::identification {

/// The drive's velocity response as a velocity source with a lag and a delay:
///   G(s) = K e^{-s tau} w_n^2 / (s^2 + 2 zeta w_n s + w_n^2),
/// K its gain, tau the transport (and computation) delay, w_n and zeta its closed velocity
/// loop. Its equivalent delay at low frequency (the phase slope) is tau + 2 zeta / w_n; the
/// force law's model takes the drive as K u delayed by that.
struct DriveResponseModel {
  double gain = 1.0;
  double delay = 0.0;              ///< tau [s]
  double natural_frequency = 0.0;  ///< w_n / 2 pi [Hz]
  double damping = 0.7;            ///< zeta [-]

  std::complex<double> response(double frequency_hz) const;
  /// Where |G| first falls to K / sqrt(2) [Hz] (from the model, also beyond the lines).
  double bandwidth() const;
  /// tau + 2 zeta / w_n [s].
  double equivalent_delay() const;
};

/// A fitted number and the half-width of its 95 % confidence interval.
struct Estimate {
  double value = 0.0;
  double ci95 = 0.0;
};

struct DriveResponseFit {
  DriveResponseModel model;
  Estimate gain, delay, natural_frequency, damping;
  Estimate bandwidth, equivalent_delay;  ///< derived (the delta method)
  /// RMS over the lines of |G_model - G| / |G|: how well the structure fits.
  double rms_relative_error = 0.0;
  double max_relative_error = 0.0;
  bool converged = false;
};

/// Weighted least squares of the model on the measured lines (Levenberg-Marquardt from several
/// starts), each line weighted by 1 / sqrt(se^2 + (structure_error |G|)^2): its measured
/// standard error, and a share of |G| for what the structure cannot follow (without it a
/// simulator's near-noiseless lines would give intervals of the noise alone, and a model that
/// does not fit would look certain). The covariance is scaled by the reduced chi-square where
/// that exceeds 1, so a poor fit widens the intervals. Needs 4 lines at least.
DriveResponseFit fit_drive_response(const std::vector<LineResponse>& lines,
                                    double structure_error = 0.01);

}  // namespace seactl::identification
