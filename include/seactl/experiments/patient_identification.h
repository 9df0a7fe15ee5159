#pragma once

#include <string>
#include <vector>

#include "seactl/config/run_config.h"
#include "seactl/experiments/small_signal_check.h"
#include "seactl/identification/impedance_fit.h"
#include "seactl/identification/line_response.h"
#include "seactl/identification/multisine.h"
#include "seactl/model/operation_mode.h"
#include "seactl/model/patient.h"
#include "seactl/run/run_session.h"

namespace seactl::experiments {

/// `seactl identify patient` (issue 21: "a new patient is one command that writes what the run
/// needs"): the ankle of the patient strapped to the platform, measured per mode, written as
/// their patient file. The run file's force law in closed loop, its reference a small periodic
/// multisine, the controller held in one mode and the patient asked to hold it (resistive:
/// hold the platform near neutral; passive: let it lead), on the run's backend and supervisor,
/// no limit bound (checked). At each line the ankle's impedance as the spring drives it, from
/// the sensors alone (SrparEstimator: phi_l from the encoder and the potentiometer, no filter):
///   Z(j w) = J F_s / phi_l = K_h - w^2 (J_plat + J_h) + j w (C_plat + C_h)
/// (the load's row of the plant, Eqs. 7-8 times the Jacobian J: (J_plat + J_h) phi_l'' +
/// (C_plat + C_h) phi_l' + K_h phi_l = J F_s - tau_h), each of F_s and phi_l read against the
/// reference (the instrument: the sensors' noise, uncorrelated with it, averages out of both),
/// fitted by fit_impedance; the platform's own J_plat and C_plat (its file's) taken off. The
/// fixed mode (the platform locked) has no ankle motion to measure: it is the patient file's.
struct PatientIdentificationOptions {
  /// 5 N rms of force reference (each line ~1 N) from 0.25 to 30 Hz over 8.192 s periods: low
  /// enough that K_h stands out of the damping (Table 1's passive ankle: K_h / (C_plat + C_h) =
  /// 20 / 4 rad/s, 0.8 Hz; with half of it 0.4 Hz), high enough for the inertia (the passive
  /// ankle's w^2 J_total reaches w C_total at 30 Hz). The motion is small: 0.015 rad rms on a
  /// 10 N m/rad ankle.
  identification::MultisineDesign excitation{8.192, 0.25, 30.0, 24, 5.0, 4, 3};
  double rest_time = 0.5;      ///< [s] before the excitation's fade-in
  double current_share = 0.5;  ///< of the drive's current limit
  double i2t_limit = 0.3;      ///< of the I2t fold-back
  /// The largest rms relative misfit of the mass-damper-spring over the lines: beyond it the
  /// ankle is not the Eq. 4 impedance at this amplitude (it moved on its own, it is not the
  /// mode asked for) and the mode is refused.
  double max_fit_error = 0.1;
  std::vector<OperationMode> modes{OperationMode::kResistive, OperationMode::kPassive};
};

/// One mode's measurement.
struct AnkleModeIdentification {
  OperationMode mode = OperationMode::kResistive;
  run::RunSummary run;
  SmallSignalCheck limits;
  /// J F_s / phi_l at each line [N m/rad]: the platform and the ankle.
  std::vector<identification::LineResponse> impedance;
  /// The mass-damper-spring of those lines: J_plat + J_h, C_plat + C_h, K_h.
  identification::ImpedanceFit load;
  /// The ankle's own, 95 % intervals (the platform file's J_plat and C_plat taken as exact).
  identification::Estimate inertia, damping, stiffness;
  double angle_rms = 0.0;  ///< the ankle's motion over the measured periods [rad rms]
  bool ok = false;
  std::string why;  ///< empty if ok; else why the mode is refused, in words
};

struct PatientIdentification {
  std::vector<AnkleModeIdentification> modes;
  /// The run's patient, with each measured mode's impedance in place of its file's.
  Patient measured;
  bool ok = false;  ///< every mode measured; else nothing is to be written
};

/// The run of one mode: the run file's rig, backend, clock, supervisor and force law; the
/// force reference the multisine; the simulated patient held in `mode`, their own torque off.
config::RunConfig patient_identification_config(config::RunConfig base, OperationMode mode,
                                                const PatientIdentificationOptions& o);

/// Throws std::invalid_argument for a run file that is not an SRPAR's with a force law
/// (RR-DMJLS or H-infinity).
PatientIdentification identify_srpar_patient(const config::RunConfig& base,
                                             const PatientIdentificationOptions& o,
                                             const run::RunHooks& hooks = {});

/// The measured patient as a patient file (config::load_patient reads it): the measured modes'
/// impedances with their intervals and the run that measured them in comments; the fixed mode,
/// the lower limits, the Markov chain, the push rates and the mode detector the run's patient
/// file's, said so. Its first line is kPatientIdentificationMarker.
std::string patient_identification_yaml(const PatientIdentification& id,
                                        const config::RunConfig& base,
                                        const PatientIdentificationOptions& o);
inline constexpr const char* kPatientIdentificationMarker =
    "# A patient file written by `seactl identify patient`";

}  // namespace seactl::experiments
