#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "seactl/config/rrdmjls_design_config.h"
#include "seactl/control/mjls_stability.h"
#include "seactl/control/rrdmjls_design.h"
#include "seactl/control/rrdmjls_gain_table.h"

namespace seactl::config {

/// Text of the gain-table YAML that `seactl design rrdmjls` writes.
std::string rrdmjls_gain_table_yaml(const RrDmjlsDesign& design, const RrDmjlsSolution& solution,
                                    const MjlsStabilityReport& stability);

/// The same for `plant: srpar_rig`: the whole rows (u_s + K), the Kalman gains per mode, and the
/// mean-square radius with one more sample of delay.
std::string rrdmjls_rig_gain_table_yaml(const RrDmjlsDesign& design,
                                        const RrDmjlsSolution& solution,
                                        const MjlsStabilityReport& stability,
                                        const std::vector<Eigen::MatrixXd>& kalman_gains,
                                        double delayed_radius);

/// Loads a gain table and checks it against `expected_hash` (the hash of the run's own design
/// inputs): a table made from other inputs is a ConfigError that says to redesign. A rig table
/// names the identification it was designed from (or none); where that is not the run's
/// `identification` (nullptr: none), the error says which was which.
RrDmjlsGainTable load_rrdmjls_gain_table(const std::filesystem::path& file,
                                         const std::string& expected_hash,
                                         const SrparIdentificationFile* identification = nullptr);

/// A rig table designed for another patient than its design file's (design rrdmjls --patient)
/// names that patient: `patient: {file: NAME, name: PATIENT}`. The patient's name it records,
/// or nullopt if it names none (the design file's patient). Reads only that key (the table is
/// checked whole by load_rrdmjls_gain_table); a table without it, or no table, is nullopt.
std::optional<std::string> rrdmjls_gain_table_patient(const std::filesystem::path& file);

}  // namespace seactl::config
