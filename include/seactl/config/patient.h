#pragma once

#include <Eigen/Core>
#include <filesystem>

#include "seactl/config/config_node.h"
#include "seactl/control/impedance_law.h"
#include "seactl/control/mode_detector.h"
#include "seactl/model/patient.h"

namespace seactl::config {

/// What a patient file holds: the patient's ankle per mode and Markov chain (a model), and the
/// therapy settings that are the impedance law's and the mode detector's parameters.
struct PatientFile {
  Patient patient;
  ImpedanceGains impedance;
  ModeDetectorThresholds mode_detector;
};

PatientFile load_patient(const std::filesystem::path& file, double sample_time);
PatientFile parse_patient(const Node& root, double sample_time);

/// Validates a row-stochastic matrix: entries in [0, 1], rows summing to 1 within 1e-9.
void validate_transition_matrix(const Node& node, const Eigen::MatrixXd& p);

}  // namespace seactl::config
