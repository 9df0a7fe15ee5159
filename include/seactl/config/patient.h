#pragma once

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <string>

#include "seactl/config/config_node.h"
#include "seactl/model/operation_mode.h"

namespace seactl::config {

/// Second-order ankle impedance of one operation mode (Eq. 4, Table 1 human parameters).
struct AnkleImpedance {
  double inertia = 0.0;    ///< J_h [kg m^2]
  double damping = 0.0;    ///< C_h [N m s/rad]
  double stiffness = 0.0;  ///< K_h [N m/rad]
};

/// Desired impedance of Eq. 22.
struct ImpedanceGains {
  double stiffness = 0.0;  ///< K_v [N m/rad]
  double damping = 0.0;    ///< B_v [N m s/rad]
};

/// Mode detector of Eqs. 37-38, with Table 1 numbering.
struct ModeDetectorSpec {
  double cutoff_frequency = 0.0;        ///< f_c of the |w_l| low-pass, Eq. 38 [Hz]
  double fixed_max_velocity = 0.0;      ///< w_l^f <= this and |phi_l| < angle_threshold: fixed
  double resistive_max_velocity = 0.0;  ///< w_l^f <= this and |phi_l| >= angle_threshold: resistive
  double angle_threshold = 0.0;         ///< [rad]
  double dwell_time = 0.0;  ///< a new mode must persist this long before it is taken [s]
};

/// One patient: per-mode ankle parameters, the Markov chain of Eq. 36, impedance gains and the
/// mode detector's thresholds.
struct Patient {
  std::string name;
  std::array<AnkleImpedance, kNumOperationModes> modes;  ///< indexed by mode_index()
  AnkleImpedance lower_limits;                           ///< Table 1, last column
  Eigen::Matrix3d transition_matrix;                     ///< P of Eq. 36 (rows sum to 1), per T_s
  ImpedanceGains impedance;
  ModeDetectorSpec mode_detector;

  const AnkleImpedance& mode(OperationMode m) const { return modes[mode_index(m)]; }
};

Patient load_patient(const std::filesystem::path& file, double sample_time);
Patient parse_patient(const Node& root, double sample_time);

/// Validates a row-stochastic matrix: entries in [0, 1], rows summing to 1 within 1e-9.
void validate_transition_matrix(const Node& node, const Eigen::MatrixXd& p);

}  // namespace seactl::config
