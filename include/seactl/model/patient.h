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
  /// The fastest this patient changes their own ankle torque tau_h per mode [N m/s]: the
  /// impedance estimator's bound on tau_h' (how far a push can move K_h-hat). A property of the
  /// person (a clinician's estimate, or measured), not of a simulation; the simulated patient's
  /// torque (the run file's sim.voluntary_torque) must stay within it. Fixed mode: the ankle is
  /// locked and nothing is estimated (0).
  std::array<double, kNumOperationModes> push_rate{};

  const AnkleImpedance& mode(OperationMode m) const { return modes[mode_index(m)]; }
};

}  // namespace seactl
