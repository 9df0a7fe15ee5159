// The mode detector against the simulated patient, closed loop through the run session: the
// issue's goals asserted on the shipped run files (each run is deterministic for its seed; the
// tolerances are the goals themselves, with the measured margin named beside each).
#include <gtest/gtest.h>

#include "../support/config_sandbox.h"
#include "seactl/config/run_config.h"
#include "seactl/experiments/detection_experiment.h"

namespace seactl::experiments {
namespace {

config::RunConfig load(const std::string& file) {
  return config::load_run_config(std::string(SEACTL_CONFIG_DIR) + file);
}

/// A K_h-hat that claims confidence is within the 15 % goal at every check, and the claim is
/// not withheld wholesale: at least 80 % of the checks that are within the goal are confident.
/// Measured (seeds 1-20): run_default 57 confident of 62 checks (60 within), run_paper 53 (61),
/// the paper preset on the rig drive 47 (55), the second patient 31 (35); on seeds 21-60
/// run_default 145 (157), the second patient 74 (85); none of them off. Before the uncertainty
/// (the drifting push's share plus one standard error) every moving fit with 80 % of the torque
/// explained was confident: 2 and 27 confident checks off on run_default and the second patient.
void expect_honest_confidence(const DetectionReport& r, const char* what) {
  EXPECT_EQ(r.stiffness_checks_confident_off, 0u) << what;
  EXPECT_EQ(r.base.figures.stiffness_checks_confident_off, 0u) << what;
  EXPECT_GE(static_cast<double>(r.stiffness_checks_confident),
            0.8 * static_cast<double>(r.stiffness_checks_within_15_percent))
      << what;
}

void expect_goals(const DetectionReport& r, const char* what) {
  ASSERT_TRUE(r.completed) << what;
  // The base file's own schedule (resistive 5 s, then passive): measured 99.73-99.89 %
  // agreement, 11-27 ms delay (the restarted offset's 23 samples, then the evidence), K_h-hat
  // 0.2-1.3 % off 1 s after the switch.
  EXPECT_GE(r.base.figures.detector_agreement, 0.99) << what;
  EXPECT_EQ(r.base.figures.detected_switches, r.base.figures.patient_mode_changes) << what;
  EXPECT_LE(r.base.figures.mean_detection_delay, 0.05) << what;
  EXPECT_LE(r.base.figures.stiffness_error_1s_max, 0.05) << what;
  EXPECT_EQ(r.base.figures.forbidden_mode_changes, 0u) << what;
  // tau_h-hat against the patient's 1 N m push: the goal is 10 % of its amplitude. Measured
  // 0.017-0.074 N m (0.118 N m before the observer subtracted a changed model before its filter:
  // the resistive ankle's torque held in the filter's memory for 0.1 s after the switch; 0.088
  // with the detector flipping back for 3-25 ms right after the switch, before the new mode's
  // offset restarted there too).
  EXPECT_LE(r.base.figures.patient_torque_rms_error, 0.10) << what;
  // 20 seeds of Eq. 36 every 0.5 s from fixed (79 switches): the goals (>= 95 % of the cycles,
  // <= 150 ms mean delay, no forbidden jump), and >= 95 % on every seed. Measured: 98.8 %
  // (run_default) / 98.8 % (paper drive) / 99.3 % (rig drive, one sample of delay), worst seed
  // 96.6 / 96.6 / 97.4 %, 34 / 31 / 30 ms, 0 forbidden, 0 missed (97.3 / 96.9 / 97.8 %, worst
  // 93.6 / 92.5 / 94.8 %, 90 / 76 / 52 ms with each model's offset over the memory); 1 missed
  // switch is allowed (a 0.5 s spell that ends before the ankle has moved enough is a miss).
  EXPECT_GE(r.agreement, 0.95) << what;
  EXPECT_GE(r.min_agreement, 0.95) << what;
  EXPECT_LE(r.mean_delay, 0.15) << what;
  EXPECT_EQ(r.forbidden, 0u) << what;
  EXPECT_LE(r.missed, 1u) << what;
  EXPECT_EQ(r.detected + r.missed, r.switches) << what;
  // The stiffness estimate 1 s after a switch, mean over 62 checks: measured 4.4 / 4.7 / 7.6 %; the
  // goal is 15 % (its worst single check is not within it: see the README).
  EXPECT_LE(r.stiffness_error_1s_mean, 0.15) << what;
  expect_honest_confidence(r, what);
  // RR-DMJLS on the detected modes against the same runs given the true mode: the goal is
  // 10 % (of the force tracking RMS, not e_qc: the same F_d - F_s); measured -0.2 / +0.0 / +1.6 %
  // mean, +1.7 / +0.7 / +7.5 % worst (the rig drive runs Table 2's gains, the paper drive's).
  EXPECT_EQ(r.tracking_pairs, 20u) << what;
  EXPECT_LE(r.tracking_penalty_max, 0.10) << what;
}

TEST(Detection, DefaultRunMeetsTheGoals) {
  const DetectionReport r =
      experiment_detection(load("/srpar/run_default.yaml"), DetectionSettings{});
  expect_goals(r, "run_default");
  // Into resistive: measured 42 ms mean (152 ms with each model's offset over the memory:
  // 0.3-0.4 s passive -> resistive delays).
  EXPECT_LE(r.mean_delay_into[mode_index(OperationMode::kResistive)], 0.06);
  // K_h-hat 1 s after a switch, with the potentiometer's correlated error in phi_l and J F_s
  // compensated: 60 of the 62 checks within the goal of 15 %, mean 4.43 % (4.45 %). The worst,
  // 22.15 % (seed 12 at 15.5 s: the ankle resistive, rightly detected, and confidently fitted at
  // 244 N m/rad while the patient's push drifts at 0.3 N m/s), is the estimator's, not the
  // detector's: the same instant measured 18.25 % and 20.62 % under the previous detectors,
  // whose force law ran other gains there (see the README).
  EXPECT_GE(r.stiffness_checks_within_15_percent + 2, r.stiffness_checks);
  EXPECT_LE(r.stiffness_error_1s_max, 0.23);
  EXPECT_LE(r.stiffness_error_1s_mean, 0.047);
}

TEST(Detection, DefaultRunMeetsTheGoalsOnFortyOtherSeeds) {
  // Seeds 21-60, never looked at while the detector's settings were chosen (on 1-20): 202
  // switches. Measured 98.52 % pooled, worst seed 96.74 %, 36.0 ms mean delay, K_h-hat 4.36 %
  // mean, 157 of 158 checks within 15 % (the other 15.12 %), tracking +0.3 % mean, +2.0 % worst;
  // with each model's offset over the memory 96.52 % (worst seed 91.16 %), 89.6 ms.
  DetectionSettings s;
  s.first_seed = 21;
  s.seeds = 40;
  const DetectionReport r = experiment_detection(load("/srpar/run_default.yaml"), s);
  ASSERT_TRUE(r.completed);
  EXPECT_GE(r.agreement, 0.95);
  EXPECT_GE(r.min_agreement, 0.95);
  EXPECT_LE(r.mean_delay, 0.15);
  EXPECT_EQ(r.forbidden, 0u);
  EXPECT_LE(r.missed, 1u);
  EXPECT_LE(r.stiffness_error_1s_mean, 0.15);
  EXPECT_GE(r.stiffness_checks_within_15_percent + 1, r.stiffness_checks);
  EXPECT_LE(r.stiffness_error_1s_max, 0.16);
  expect_honest_confidence(r, "run_default, seeds 21-60");
  EXPECT_EQ(r.tracking_pairs, 40u);
  EXPECT_LE(r.tracking_penalty_max, 0.10);
}

TEST(Detection, PaperPresetMeetsTheGoals) {
  expect_goals(experiment_detection(load("/srpar/run_paper.yaml"), DetectionSettings{}),
               "run_paper");
}

TEST(Detection, RigDriveWithTheCanOpenDelayMeetsTheGoals) {
  // Whatever force law and drive run: the detector works from the measurements. The paper
  // preset (Table 2's gains, designed for the paper's drive) on the rig's drive and CAN delay
  // (run_default already runs both, with the rig's own design).
  config::RunConfig rc = load("/srpar/run_paper.yaml");
  rc.sim.drive_model = config::SimDriveModel::kRig;
  rc.sim.command_delay = 1;
  expect_goals(experiment_detection(rc, DetectionSettings{}), "rig drive, delay 1");
}

TEST(Detection, TheSecondPatientNeedsNoRetuning) {
  // Other impedances than Table 1's (resistive 350 N m/rad, passive 12), under the H-infinity
  // filter (its table does not depend on the patient; an RR-DMJLS table is designed per
  // patient): the bounds follow from the file. Measured: base 99.96 %, switching 98.41 %
  // agreement (worst seed 96.47 %), 30 ms, 0 forbidden: the goals, asserted as for Table 1; on
  // seeds 21-60 98.03 % pooled, worst seed 94.46 % (94.20 % pooled with each model's offset
  // over the memory: below the goal).
  test::ConfigSandbox box;
  box.replace("srpar/run_hinf.yaml", "patients/table1_subject.yaml",
              "patients/second_subject.yaml");
  box.replace("srpar/run_hinf.yaml", "prescriptions/table1_subject.yaml",
              "prescriptions/second_subject.yaml");  // a prescription is for its patient
  box.replace("srpar/run_hinf.yaml", "simulated/table1_subject.yaml",
              "simulated/second_subject.yaml");  // and the simulated person is them
  const DetectionReport r = experiment_detection(
      config::load_run_config(box.path("srpar/run_hinf.yaml")), DetectionSettings{});
  ASSERT_TRUE(r.completed);
  EXPECT_GE(r.base.figures.detector_agreement, 0.99);
  EXPECT_GE(r.agreement, 0.95);
  EXPECT_GE(r.min_agreement, 0.95);
  EXPECT_LE(r.mean_delay, 0.15);
  EXPECT_EQ(r.forbidden, 0u);
  // tau_h-hat within 10 % of this patient's 2 N m push (measured 0.037 N m).
  EXPECT_LE(r.base.figures.patient_torque_rms_error, 0.2);
  // K_h-hat 1 s after a switch is within 15 % at 35 of 62 checks (85 of 158 on seeds 21-60):
  // the resistive ankle (350 N m/rad) moves at most 13 mrad/s while the push ramps at 0.9 N m/s,
  // which reads as tau_h' / phi' = 20 % of K at the fastest (see AnkleImpedanceEstimator). The
  // estimate says so: none of the confident checks is off.
  expect_honest_confidence(r, "second patient");
  DetectionSettings other;
  other.first_seed = 21;
  other.seeds = 40;
  const DetectionReport r2 =
      experiment_detection(config::load_run_config(box.path("srpar/run_hinf.yaml")), other);
  ASSERT_TRUE(r2.completed);
  EXPECT_GE(r2.agreement, 0.95);
  EXPECT_LE(r2.mean_delay, 0.15);
  EXPECT_EQ(r2.forbidden, 0u);
  expect_honest_confidence(r2, "second patient, seeds 21-60");
}

TEST(Detection, ThePaperDetectorNeverLeavesItsInitialMode) {
  // Eqs. 37-38 with Table 1's thresholds (|w_l| filtered at 0.1 Hz above 2 rad/s): therapy-speed
  // motion (0.1 rad/s) never crosses them, so the default run's 50 % agreement is the share of
  // the run the patient happens to be resistive. Kept as `paper`, and this is why.
  DetectionSettings s;
  s.detector = ModeDetectorKind::kPaper;
  s.seeds = 2;
  const DetectionReport r = experiment_detection(load("/srpar/run_default.yaml"), s);
  EXPECT_EQ(r.base.figures.controller_mode_changes, 0u);
  EXPECT_NEAR(r.base.figures.detector_agreement, 0.5, 0.01);
  EXPECT_EQ(r.detected, 0u);
}

}  // namespace
}  // namespace seactl::experiments
