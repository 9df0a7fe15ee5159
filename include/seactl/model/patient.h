#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "seactl/model/operation_mode.h"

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

  const AnkleImpedance& mode(OperationMode m) const { return modes[mode_index(m)]; }
};

}  // namespace seactl
