#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <vector>

#include "seactl/config/identification_file.h"
#include "seactl/config/prescription.h"
#include "seactl/config/rotary_prescription.h"
#include "seactl/model/operation_mode.h"
#include "seactl/model/patient.h"
#include "seactl/model/rotary_joint.h"
#include "seactl/model/signal_profile.h"
#include "seactl/model/srpar_platform.h"
#include "seactl/model/urdf_joint.h"

namespace seactl::config {

/// Which rig a run file is for.
enum class RigKind : std::uint8_t { kSrpar, kRotaryJoint };

/// The SRPAR rig: platform, its URDF ankle joint, and the patient strapped to it.
struct SrparRig {
  /// The platform file's, with what `identification` measured in place of the data sheet's
  /// (identified_platform: K_s).
  SrparPlatform platform;
  /// The run file's `identification:` (seactl identify --out): the rig as measured. Its gain
  /// table must have been designed from the same identification (design rrdmjls --identified).
  std::optional<SrparIdentificationFile> identification;
  UrdfJoint ankle;
  Patient patient;
  std::filesystem::path patient_file;  ///< the run file's `patient:`
  Prescription prescription;           ///< the therapist's limits and impedance for this patient
};

/// The FourByThree joint with its payload; link_inertia = URDF link axis inertia + payload.
struct RotaryRig {
  RotaryJoint joint;
  UrdfJoint urdf_joint;
  /// The task's prescription: its payloads (the one at the start is `payload`) and its limits.
  RotaryPrescription prescription;
  Payload payload;
  double link_inertia = 0.0;  ///< J_l [kg m^2] at t = 0
  /// Payload changes the run announces (controller.cascade.payload_schedule): the simulated
  /// plant takes them too, as a payload mounted at that instant.
  std::vector<PayloadChange> payload_changes;
  std::vector<std::filesystem::path> payload_change_files;
};

/// How the simulated patient switches between operation modes.
struct ModeSwitching {
  enum class Type { kSchedule, kMarkov };
  Type type = Type::kSchedule;
  /// kSchedule: mode i from times[i] on; times strictly increasing, times[0] == 0.
  std::vector<double> times;
  std::vector<OperationMode> modes;
  /// kMarkov: the patient's transition matrix is applied once every `markov_period` seconds.
  OperationMode initial_mode = OperationMode::kPassive;
  double markov_period = 0.0;
};

/// Which drive the simulated SRPAR has.
enum class SimDriveModel : std::uint8_t {
  kPaper,  ///< Table 1's velocity PI in SI, continuous, no current loop (Eq. 3): the paper's
  kRig,    ///< a real EPOS: winding, current and velocity loops at their rates, I2t, supply
};

/// `sim.emergency_stop`: the simulated rig has an operator's emergency-stop switch on a
/// normally-closed circuit (docs/safety.md). Times from the loop's start (the drive's first
/// enabled sample on a virtual EPOS) [s]; unset: never.
struct SimEmergencyStopOptions {
  bool wired = false;  ///< the section is present: the rig has the switch
  double press_at = std::numeric_limits<double>::infinity();  ///< the operator presses it
  /// The input's samples stop (its data lost, e.g. a PDO that stops coming): the stale check's
  /// case. A broken wire reads as a press on a normally-closed circuit: that is `press_at`.
  double lost_at = std::numeric_limits<double>::infinity();
};

/// Options of the simulated-plant backend.
struct SimOptions {
  SimDriveModel drive_model = SimDriveModel::kPaper;  ///< SRPAR only
  /// Samples between a command's write and the drive applying it: 1 on CANopen (the drive
  /// samples at SYNC k and applies the RPDO at SYNC k+1); 0 is the paper's idealization.
  int command_delay = 0;
  std::uint64_t seed = 0;
  int substeps = 0;                  ///< integration sub-steps per sample
  ModeSwitching mode_switching;      ///< SRPAR only
  SignalProfile disturbance_torque;  ///< tau_h (SRPAR) or external link torque (rotary) [N m]
  /// SRPAR: the simulated patient's own torque per mode (the file sim.simulated_patient names),
  /// as a function of the time since the mode was entered [N m], applied when
  /// `patient_voluntary_torque` (sim.voluntary_torque: patient); `none` leaves tau_h to
  /// patient_torque alone, as the paper's experiments have it.
  bool patient_voluntary_torque = false;
  std::filesystem::path simulated_patient_file;  ///< SRPAR: sim.simulated_patient
  /// SRPAR: sim.platform, the simulated plant's mechanics and drive loops where they differ from
  /// what the run (its controller, its design) takes the platform to be: the plant a design has
  /// never seen, for identification and verification. The sensors' calibrations stay the run's.
  std::optional<SrparPlatform> platform;
  std::filesystem::path platform_file;
  /// SRPAR: sim.patient, the simulated person's ankle (impedances per mode, Markov chain) where
  /// it differs from the patient file the run's controller and design take: a patient the
  /// design has never seen. Their own torque stays sim.simulated_patient's.
  std::optional<Patient> patient;
  std::filesystem::path patient_file;
  /// Rotary joint: sim.payload, the payload the simulated joint carries from the start where it
  /// differs from the run file's (a lab's payload file that is not what is mounted): its link
  /// inertia J_l (the URDF link's and the payload's). Later payload changes the run announces
  /// are mounted as announced.
  std::optional<double> link_inertia;
  std::filesystem::path payload_file;
  std::array<SignalProfile, kNumOperationModes> voluntary_torque{};
  /// The muscles' activation time constant: the voluntary torque follows its profile through a
  /// first-order lag of this much, so it never steps at a mode change [s] (0: no lag).
  double activation_time_constant = 0.0;
  bool quantize = true;              ///< encoder counts and ADC quantization
  double potentiometer_noise = 0.0;  ///< ADC input noise, standard deviation [V]
  int measurement_delay = 0;         ///< 0 or 1 sample of sensor delay
  bool coulomb_friction = true;      ///< rotary joint: C_m on/off
  bool backlash = true;              ///< rotary joint: backlash on/off
  SimEmergencyStopOptions emergency_stop;
};

}  // namespace seactl::config
