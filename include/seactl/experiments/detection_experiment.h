#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "seactl/config/run_config.h"
#include "seactl/control/impedance_mode_detector.h"
#include "seactl/loop/run_metrics.h"
#include "seactl/run/run_session.h"

namespace seactl::experiments {

/// The mode detector against the simulated patient (issue: mode detection that detects). One
/// run of the base file as it is (its own schedule), then `seeds` runs of `duration` seconds in
/// which the patient jumps by the Markov chain of Eq. 36, one transition every `period`
/// seconds, from `initial` (the controller starts there too). Everything else (platform,
/// patient, controller, reference, sensors, drive) is the base file's, so the detector sees
/// whatever force law the file runs; the patient pushes as its file says (voluntary_torque).
struct DetectionSettings {
  ModeDetectorKind detector = ModeDetectorKind::kImpedance;
  double period = 0.5;     ///< [s] between two transitions of the chain
  double duration = 30.0;  ///< [s] of each switching run
  std::uint64_t seeds = 20;
  std::uint64_t first_seed = 1;
  OperationMode initial = OperationMode::kFixed;
  /// The patient file's voluntary torque per mode on (the patient behaves like one), whatever
  /// the base file's sim.voluntary_torque says.
  bool voluntary_torque = true;
};

/// One run's detection figures (RunFigures' detection block) and its outcome.
struct DetectionRun {
  std::uint64_t seed = 0;  ///< 0: the base file's own run
  loop::RunFigures figures;
  bool completed = false;
};

struct DetectionReport {
  DetectionSettings settings;
  DetectionRun base;                    ///< the base file as it is
  std::vector<DetectionRun> switching;  ///< one per seed
  // Over the switching runs: agreement weighted by cycles, delay by detected switch.
  double agreement = 0.0;
  double min_agreement = 1.0;
  double mean_delay = 0.0, max_delay = 0.0;
  std::uint64_t switches = 0, detected = 0, missed = 0, forbidden = 0;
  std::array<double, kNumOperationModes> mean_delay_into{};  ///< per mode switched into [s]
  std::array<std::uint64_t, kNumOperationModes> detected_into{};
  double stiffness_error_1s_mean = 0.0, stiffness_error_1s_max = 0.0;
  std::uint64_t stiffness_checks = 0;
  double patient_torque_rms_error = 0.0;  ///< RMS over all non-fixed cycles of all runs [N m]
  double max_abs_true_patient_torque = 0.0;
  bool completed = true;     ///< every run completed
  run::RunSummary last_run;  ///< the last switching run's summary (for --json "run")
};

config::RunConfig detection_config(config::RunConfig base, const DetectionSettings& s,
                                   std::uint64_t seed);
DetectionReport experiment_detection(const config::RunConfig& base, const DetectionSettings& s);

}  // namespace seactl::experiments
