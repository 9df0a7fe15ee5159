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
/// seconds, from `initial` (the controller starts there too). The chain's path is drawn here
/// (its own generator, seeded) and given to the simulator as a schedule, so that each run is
/// repeated with the controller given the true mode (ModeSource::kSchedule): the reference for
/// the force law's figures under the detected modes. Everything else (platform,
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

/// One run's detection figures (RunFigures' detection block) and its outcome, and the same
/// patient with the controller given the true mode (the reference of the force law's figures).
struct DetectionRun {
  std::uint64_t seed = 0;  ///< 0: the base file's own run
  loop::RunFigures figures;
  bool completed = false;
  bool has_true_mode_run = false;       ///< the schedule fitted the controller's (32 steps)
  double true_mode_tracking_rms = 0.0;  ///< F_d - F_s RMS with the true mode given [N]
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
  std::uint64_t stiffness_checks = 0, stiffness_checks_within_15_percent = 0;
  std::uint64_t stiffness_checks_confident = 0, stiffness_checks_confident_off = 0;
  double stiffness_tolerance = 0.0;       ///< the run file's (the confidence's bound on the drift)
  double patient_torque_rms_error = 0.0;  ///< RMS over all non-fixed cycles of all runs [N m]
  double max_abs_true_patient_torque = 0.0;
  /// Force tracking (F_d - F_s RMS) with the detected mode over the same with the true mode,
  /// minus 1, mean and max over the runs that have both (the goal: within 10 %).
  double tracking_penalty_mean = 0.0, tracking_penalty_max = 0.0;
  std::uint64_t tracking_pairs = 0;
  bool completed = true;     ///< every run completed
  run::RunSummary last_run;  ///< the last switching run's summary (for --json "run")
};

config::RunConfig detection_config(config::RunConfig base, const DetectionSettings& s,
                                   std::uint64_t seed);
/// The chain's path of one seed as a schedule: times from 0, a mode from each.
config::ModeSwitching draw_markov_path(const Eigen::Matrix3d& p, const DetectionSettings& s,
                                       std::uint64_t seed);
DetectionReport experiment_detection(const config::RunConfig& base, const DetectionSettings& s);

}  // namespace seactl::experiments
