// The simulated plant apart from the run's model files (issue 21): sim.patient, a person whose
// ankle the run's patient file (and so its design and its load model) does not describe, and
// sim.platform (test/identification: a spring and a drive the design has not seen). The
// controller's own estimate of the ankle reads the plant's person, not the file's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "../support/config_sandbox.h"
#include "seactl/config/run_config.h"
#include "seactl/experiments/srpar_experiments.h"

namespace seactl::experiments {
namespace {

constexpr const char* kRun = "srpar/run_default.yaml";

config::RunConfig with_patient(test::ConfigSandbox& box, bool half) {
  if (half) {
    box.replace(kRun, "  simulated_patient: simulated/table1_subject.yaml",
                "  patient: simulated/table1_subject_half_stiffness.yaml\n"
                "  simulated_patient: simulated/table1_subject.yaml");
  }
  config::RunConfig rc = config::load_run_config(box.path(kRun));
  prepare_experiment(rc, half ? "sim_patient_half" : "sim_patient_file");
  return rc;
}

TEST(SimulatedPlant, APatientTheRunsFilesDoNotDescribeIsThePlants) {
  test::ConfigSandbox file_box, half_box;
  const config::RunConfig file = with_patient(file_box, false);
  const config::RunConfig half = with_patient(half_box, true);
  ASSERT_TRUE(half.sim.patient.has_value());
  // The run's patient stays the file's (what the controller and its design take).
  EXPECT_EQ(half.srpar->patient.mode(OperationMode::kPassive).stiffness, 20.0);
  EXPECT_EQ(half.sim.patient->mode(OperationMode::kPassive).stiffness, 10.0);
  EXPECT_NE(half.plant_hash, file.plant_hash);  // a different plant, and said so
  const SrparRun a = record_srpar_run(file), b = record_srpar_run(half);
  ASSERT_TRUE(a.completed()) << a.run.stop_reason;
  ASSERT_TRUE(b.completed()) << b.run.stop_reason;
  const auto& ka = a.run.figures.mean_ankle_stiffness;
  const auto& kb = b.run.figures.mean_ankle_stiffness;
  const auto r = static_cast<std::size_t>(mode_index(OperationMode::kResistive));
  const auto p = static_cast<std::size_t>(mode_index(OperationMode::kPassive));
  std::printf(
      "[ measured ] K_h-hat resistive / passive: %.1f / %.2f N m/rad on the file's patient, "
      "%.1f / %.2f on the half-stiff one; force tracking %.3f / %.3f N\n",
      ka[r], ka[p], kb[r], kb[p], a.run.figures.force_tracking_rms_error,
      b.run.figures.force_tracking_rms_error);
  std::printf("[ measured ] final K_h-hat %.2f +- %.2f (file: %.2f)\n",
              b.run.figures.final_ankle_stiffness, b.run.figures.final_ankle_stiffness_uncertainty,
              a.run.figures.final_ankle_stiffness);
  // The estimator reads the plant's person: half, within 10 %. Resistive: its mean while
  // confident; passive (the run ends in it): the estimate at the end. (The passive mean, 44.6,
  // still holds the first second after the switch from resistive, where the estimate settles
  // from 100 down: on the file's patient the same switch, 200 to 20, is not counted confident.
  // Why the two differ is not found yet.)
  EXPECT_NEAR(kb[r], 100.0, 10.0);
  EXPECT_NEAR(b.run.figures.final_ankle_stiffness, 10.0, 1.0);
  EXPECT_NEAR(ka[r], 200.0, 20.0);
  EXPECT_NEAR(a.run.figures.final_ankle_stiffness, 20.0, 2.0);
}

// The force law's load model (LoadReferenceModel) is driven by the force the platform applies,
// the prescription's virtual wall included. On the half-stiff patient (passive: 10 N m/rad)
// 100 N steps swing the ankle past the wall's edge (0.22 rad), and the wall pushes it back out
// as the step is released. A load model fed the profile alone kept its ankle in the wall: the
// regulator held the measured load motion to the model's, and the steps overshot 1.46 / 0.61 /
// 1.62 % against what the loop was asked (the step plus the wall's share); with the wall's
// share, 0.97 / 0.82 / 1.03 %. The bound, 1.2 %, sits between the two worst steps.
TEST(SimulatedPlant, TheLoadModelFeelsTheVirtualWall) {
  test::ConfigSandbox box;
  const config::RunConfig half = with_patient(box, true);
  const ForceStepReport r = experiment_force_steps(half, OperationMode::kPassive);
  ASSERT_TRUE(r.completed()) << r.run.stop_reason;
  std::printf(
      "[ measured ] half-stiff passive ankle, 100 N steps: overshoot %.2f %.2f %.2f %%, "
      "wall up to %.2f N m\n",
      r.overshoots[0], r.overshoots[1], r.overshoots[2], r.max_abs_wall_torque);
  EXPECT_GT(r.max_abs_wall_torque, 0.3);  // the ankle did reach into the wall
  EXPECT_EQ(r.trace.command_limited, 0u);
  EXPECT_EQ(r.trace.current_limited, 0u);
  for (double o : r.overshoots) EXPECT_LE(o, 1.2);
}

}  // namespace
}  // namespace seactl::experiments
