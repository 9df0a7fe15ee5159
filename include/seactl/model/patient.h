#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "seactl/model/operation_mode.h"
#include "seactl/model/signal_profile.h"

namespace seactl {

/// Second-order ankle impedance of one operation mode (Eq. 4, Table 1 human parameters).
struct AnkleImpedance {
  double inertia = 0.0;    ///< J_h [kg m^2]
  double damping = 0.0;    ///< C_h [N m s/rad]
  double stiffness = 0.0;  ///< K_h [N m/rad]
};

/// One patient: per-mode ankle parameters and the Markov chain of Eq. 36 (the impedance gains
/// and detector thresholds of a patient file belong to those laws' parameters).
struct Patient {
  std::string name;
  std::array<AnkleImpedance, kNumOperationModes> modes;  ///< indexed by mode_index()
  AnkleImpedance lower_limits;                           ///< Table 1, last column
  Eigen::Matrix3d transition_matrix;                     ///< P of Eq. 36 (rows sum to 1), per T_s
  /// The patient's own torque tau_h per mode, as a function of the time since the mode was
  /// entered [N m] (the simulated patient's behaviour; zero unless the file says otherwise).
  std::array<SignalProfile, kNumOperationModes> voluntary_torque{};
  /// The muscles' activation time constant: the voluntary torque follows its profile through a
  /// first-order lag of this much, so it never steps at a mode change [s] (0: no lag).
  double activation_time_constant = 0.0;

  const AnkleImpedance& mode(OperationMode m) const { return modes[mode_index(m)]; }
};

}  // namespace seactl
