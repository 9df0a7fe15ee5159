#pragma once

#include <Eigen/Core>
#include <filesystem>

#include "seactl/config/config_node.h"
#include "seactl/control/mode_detector.h"
#include "seactl/model/patient.h"

namespace seactl::config {

/// What a patient file holds: the patient's ankle per mode and Markov chain (a model), and the
/// mode detector's thresholds (Eqs. 37-38). The impedance law's parameters are a therapist's
/// setting: the prescription file's (prescription.h).
struct PatientFile {
  Patient patient;
  ModeDetectorThresholds mode_detector;
};

PatientFile load_patient(const std::filesystem::path& file, double sample_time);
PatientFile parse_patient(const Node& root, double sample_time);

/// A person's own ankle torque over the time since the mode was entered (zero, constant, sine,
/// steps), within a person's +-150 N m and a few hertz: the simulated patient's
/// (sim.voluntary_torque of a run file).
SignalProfile parse_voluntary_torque(const Node& n);

/// Validates a row-stochastic matrix: entries in [0, 1], rows summing to 1 within 1e-9.
void validate_transition_matrix(const Node& node, const Eigen::MatrixXd& p);

}  // namespace seactl::config
