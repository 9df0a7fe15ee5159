#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "seactl/config/config_node.h"
#include "seactl/control/rrdmjls_design.h"
#include "seactl/model/patient.h"
#include "seactl/model/srpar_design_model.h"
#include "seactl/model/srpar_platform.h"
#include "seactl/model/srpar_rig_design_model.h"

namespace seactl::config {

/// A design file for `seactl design rrdmjls`: either the SRPAR (plant: srpar, the 5-state model
/// of Eq. 24 built from a platform and a patient) or any MJLS written out (plant: explicit).
struct RrDmjlsDesign {
  std::filesystem::path file;
  /// The design file, and for plant: srpar / srpar_rig the platform and patient files it names
  /// (read unless overridden) and the platform's URDF: what `design rrdmjls --out` must not
  /// overwrite.
  std::vector<std::filesystem::path> input_files;
  /// The SRPAR model of Eq. 24 built from a platform and a patient, or any MJLS written out.
  enum class Plant : std::uint8_t { kSrpar, kSrparRig, kExplicit };
  Plant plant = Plant::kSrpar;
  std::vector<std::string> mode_names;
  RrDmjlsProblem problem;
  // plant: srpar only
  std::filesystem::path platform_file;
  std::filesystem::path patient_file;
  SrparDesignReading reading = SrparDesignReading::kVelocitySource;
  SrparDiscretization discretization = SrparDiscretization::kExactZohJoint;
  /// plant: srpar_rig only: the rig design model (SrparRigRegulatorModel) and its estimator.
  struct Rig {
    int transport_delay = 0;  ///< samples (CANopen: the EPOS applies an RPDO at the next SYNC)
    int drive_delay = 0;      ///< samples: the drive velocity loop's equivalent delay
    SrparRigParameterRanges ranges;
    std::vector<Eigen::RowVectorXd> u_s;                      ///< per mode: the velocity-source row
    std::vector<SrparRigEstimatorModel> estimator;            ///< per mode
    Eigen::Matrix4d process_noise = Eigen::Matrix4d::Zero();  ///< W of the Kalman filter
    Eigen::Matrix2d measurement_noise = Eigen::Matrix2d::Zero();  ///< V
    double process_noise_velocity = 0.0;  ///< variance of the drive's velocity error [rad^2/s^2]
    double velocity_source_gain = 0.0;    ///< a = K_s / (rho N_p)
    int delay() const { return transport_delay + drive_delay; }
  };
  Rig rig;
  /// Hash of the inputs as written (the physical parameters, the design numbers and choices),
  /// not of derived floating-point results, so that every build agrees on it.
  std::uint64_t inputs_hash = 0;
};

/// Loads and validates a design file. For plant: srpar and srpar_rig, `platform` and `patient`
/// are the run's (the runtime checks a gain table against its own run's platform and patient
/// this way); the files the design names are read and checked all the same, and must describe
/// the same physics. Pass nullptr to use the design's own.
RrDmjlsDesign load_rrdmjls_design(const std::filesystem::path& file,
                                  const SrparPlatform* platform = nullptr,
                                  const Patient* patient = nullptr);

/// FNV-1a 64-bit hash accumulator over numbers (printed with %.17g) and words.
class InputsHash {
 public:
  void add(double v);
  void add(const std::string& word);
  void add(const Eigen::MatrixXd& m);
  std::uint64_t value() const { return h_; }

 private:
  void bytes(const char* p, std::size_t n);
  std::uint64_t h_ = 1469598103934665603ULL;
};

std::string hash_string(std::uint64_t h);

}  // namespace seactl::config
