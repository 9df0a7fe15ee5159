#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "seactl/config/config_node.h"
#include "seactl/config/identification_file.h"
#include "seactl/control/drive_lag_compensator.h"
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
  /// The patient the design is for: the design file's `patient:`, or the one given in its place
  /// (patient_given: `design rrdmjls --patient`, or at run time the run's own patient file when
  /// its gain table says it was designed so).
  std::filesystem::path patient_file;
  std::filesystem::path design_file_patient;  ///< the design file's `patient:`
  std::string patient_name;                   ///< the patient file's `name`
  bool patient_given = false;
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
    /// The drive's lag after the delay (a design from an identification); none: the drive is a
    /// gain and a pure delay.
    std::optional<SrparDriveLag> drive;
    /// A design from an identification whose drive lags the design file's
    /// `drive_compensation.target` by more than kCompensatedLagExcess: the measured drive made
    /// to answer as the target (DriveLagCompensator), and `drive` is the target's lag.
    std::optional<DriveCompensation> compensation;
    int delay() const { return transport_delay + drive_delay; }
  };
  Rig rig;
  /// A design from an identification (`design rrdmjls --identified ID.yaml`, plant: srpar_rig):
  /// the platform's K_s, the delay split, the ranges of K_s and of the drive's gain and the
  /// potentiometer's noise are the identification's, in place of the design file's.
  struct Identified {
    SrparIdentificationFile file;
    /// What the design file said, replaced (for the report).
    int file_transport_delay = 0, file_drive_delay = 0;
    double file_spring_range = 0.0, file_drive_gain_range = 0.0, file_force_noise = 0.0;
    double force_noise = 0.0;        ///< the one used: the larger of the file's and the measured
    double drive_model_error = 0.0;  ///< max |G e^{j w D T_s} / K_nominal - 1| over the band
  };
  std::optional<Identified> identified;
  /// Hash of the inputs as written (the physical parameters, the design numbers and choices),
  /// not of derived floating-point results, so that every build agrees on it.
  std::uint64_t inputs_hash = 0;
};

/// Loads and validates a design file. For plant: srpar and srpar_rig, `platform` and `patient`
/// are the run's (the runtime checks a gain table against its own run's platform and patient
/// this way); the files the design names are read and checked all the same, and must describe
/// the same physics. Pass nullptr to use the design's own.
///
/// `identification` (plant: srpar_rig only): the rig as measured. The design's platform is
/// identified_platform() of its own (the run's is given already identified), and the
/// delay, the K_s and drive-gain ranges and the force noise come from the identification
/// (design_from_identification() below); its content hash enters the inputs hash, so a gain
/// table names the identification it was designed from.
///
/// `patient_file` (plant: srpar_rig only): the patient the design is for, in place of the
/// design file's own `patient:` (which is read and checked all the same): a design for a
/// patient measured by `seactl identify patient`. Its gain table names it
/// (rrdmjls_gain_table_patient()); the run then gives its own patient file here.
RrDmjlsDesign load_rrdmjls_design(const std::filesystem::path& file,
                                  const SrparPlatform* platform = nullptr,
                                  const Patient* patient = nullptr,
                                  const SrparIdentificationFile* identification = nullptr,
                                  const std::filesystem::path* patient_file = nullptr);

/// The platform a design was made for: its platform file's, with what its identification
/// measured in place of the data sheet's (identified_platform) where it has one.
SrparPlatform design_platform(const RrDmjlsDesign& design);

/// The band over which the drive's measured response is held against the design's model of it
/// (a gain times D samples of delay): the force specification's bandwidth, 10 Hz
/// (design_rrdmjls_rig.yaml), where the force feedback acts.
inline constexpr double kIdentifiedDriveBandHz = 10.0;

/// The relative half-range of the drive's gain that covers the identified drive over the band:
/// max over the measured lines f <= band of |G(j 2 pi f) / M(j 2 pi f) - 1|, M the design's
/// model of the drive as the identification measures it (e^{-j w (D + 1/2) T_s}, times the lag
/// where there is one: unit gain), the complex error, phase included; plus the gain's own 95 %
/// half-width.
/// With `compensation`, the measured lines are those of the drive through its
/// DriveLagCompensator (G C), held against the target's lag.
double identified_drive_gain_range(const SrparIdentificationFile& id, int delay_samples,
                                   const std::optional<SrparDriveLag>& lag,
                                   const std::optional<DriveCompensation>& compensation = {},
                                   double band_hz = kIdentifiedDriveBandHz);

/// How much more the identified drive's lag may delay a slow command than the design file's
/// `drive_compensation.target` (2 zeta / w_n, in samples) before `design rrdmjls --identified`
/// compensates it to the target instead of designing for it: half a sample, the resolution of
/// the design's delay split.
inline constexpr double kCompensatedLagExcess = 0.5;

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
