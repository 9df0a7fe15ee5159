#pragma once

#include <vector>

#include "seactl/identification/impedance_fit.h"
#include "seactl/identification/line_response.h"

namespace seactl::identification {

/// What the motor sees with the platform locked: K_t i / theta_m = k - w^2 J + j w c, the
/// spring to ground through the screw k (K_s / (rho N_p)^2 at the motor), the inertia J the
/// rotor and the pulleys put on it, the viscous damping c. fit_impedance over the lines up to
/// `max_frequency`, where the drive's current loop and its report
/// of the current add no lag of their own (above ~25 Hz on the EPOS model, Im / w rises).
using MotorLoadFit = ImpedanceFit;  ///< k, J, c at the motor

/// `current_per_angle`: i / theta_m at the lines [A/rad]; `torque_constant` K_t [N m/A]. Needs
/// 3 lines at or below max_frequency; throws std::invalid_argument otherwise.
MotorLoadFit fit_motor_load(const std::vector<LineResponse>& current_per_angle,
                            double torque_constant, double max_frequency = 25.0,
                            double structure_error = 0.01);

}  // namespace seactl::identification
