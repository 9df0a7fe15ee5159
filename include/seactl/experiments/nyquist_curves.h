#pragma once

#include <complex>
#include <cstddef>
#include <optional>
#include <vector>

#include "seactl/control/sea_loop_analysis.h"

namespace seactl::experiments {

/// Figs. 6 and 7 of Ghidini et al.: the Nyquist curves of the inner (motor velocity, Eq. 11's
/// L_v) and outer (link position, Eq. 15's L_p) loops that the tuning rules give, over the rules'
/// box in reduced units (J_m = k = 1, frequency in w-hat = w / w_n), continuous as in the paper,
/// with the Ms = 1.4 circle (centre -1, radius 1 / 1.4) they are designed to stay out of.
struct NyquistCurve {
  double link_inertia = 0.0, motor_friction = 0.0, spring_damping = 0.0;  ///< hatted
  bool tested_joint = false;               ///< the joint of Table 10 (not a grid point)
  double ms = 0.0;                         ///< max |1 / (1 + L)| (sweep_loop's, 12,000 points)
  std::vector<double> frequency;           ///< w-hat
  std::vector<std::complex<double>> loop;  ///< L(j w-hat)
};

struct NyquistReport {
  int velocity_crossover = 0;  ///< w_dv-hat (the paper's figures: 10)
  std::vector<NyquistCurve> inner, outer;
  double max_inner_ms = 0.0, max_outer_ms = 0.0;  ///< over the curves
};

/// The curves on a `box_points`^3 grid of the box, plus `tested` (a joint in SI, reduced here)
/// if given, each sampled at `points` log-spaced w-hat in [1e-2, 1e3]. Not real-time code.
NyquistReport nyquist_curves(int velocity_crossover, int box_points,
                             const std::optional<RotaryJointLinearModel>& tested,
                             std::size_t points);

}  // namespace seactl::experiments
