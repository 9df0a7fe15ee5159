#pragma once

#include <vector>

#include "seactl/identification/drive_response_fit.h"
#include "seactl/identification/line_response.h"

namespace seactl::identification {

/// A mass, a damper and a spring measured as an impedance: Z(j w) = k - w^2 J + j w c, the
/// torque (or force) over the angle (or position) at each line. Linear in (k, J, c): weighted
/// least squares over the lines in [min_frequency, max_frequency], each line's real and
/// imaginary part weighted by 1 / (its standard error (+) structure_error |Z|), the covariance
/// scaled by the reduced chi-square where that exceeds 1 (a poor fit widens the intervals).
struct ImpedanceFit {
  Estimate stiffness;  ///< k
  Estimate inertia;    ///< J
  Estimate damping;    ///< c
  /// RMS over the lines used of |Z_model - Z| / |Z|: how well a mass-damper-spring fits.
  double rms_relative_error = 0.0;
  int lines_used = 0;
};

/// `impedance`: Z at the lines (response = Z, standard_error its own). Needs 3 lines in the band;
/// throws std::invalid_argument otherwise.
ImpedanceFit fit_impedance(const std::vector<LineResponse>& impedance, double min_frequency,
                           double max_frequency, double structure_error = 0.01);

}  // namespace seactl::identification
