// The closed loops on the simulated plant, through the run session and the supervised rig loop.
// Asserted: what the physics guarantees (integral action removes the steady-state error, the loops
// stay bounded, a run is reproducible); the paper's figures are printed for the record, not
// asserted.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>

#include "../support/fault_injection.h"
#include "seactl/experiments/srpar_experiments.h"

namespace seactl::experiments {
namespace {

config::RunConfig base(const std::string& file) {
  return config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/srpar/" + file);
}

double mean(const std::vector<double>& v, std::size_t b, std::size_t e) {
  return std::accumulate(v.begin() + static_cast<long>(b), v.begin() + static_cast<long>(e), 0.0) /
         static_cast<double>(e - b);
}

class ForceSteps : public ::testing::TestWithParam<OperationMode> {};

TEST_P(ForceSteps, RrDmjlsSettlesOnEveryLevel) {
  const ForceStepReport r = experiment_force_steps(base("run_paper.yaml"), GetParam());
  ASSERT_TRUE(r.completed()) << r.run.stop_reason;
  std::printf("[ measured ] RR-DMJLS %s: e_qc %.2f %%, rise %.3f %.3f %.3f s\n",
              std::string(mode_name(GetParam())).c_str(), r.e_qc, r.rise_times[0], r.rise_times[1],
              r.rise_times[2]);
  // Integral action: over the last 0.5 s of each 2.67 s level the mean force is the reference.
  // 1 N covers the ~0.3 N RMS sensor noise averaged over 500 samples and the tail of the
  // slowest closed-loop pole (~4 rad/s, e^-8 of a 100 N step).
  const double third = 8.0 / 3.0;
  const double levels[3] = {100.0, 0.0, -100.0};
  for (int i = 0; i < 3; ++i) {
    const auto e = static_cast<std::size_t>((i + 1) * third * 1000.0) - 1;
    const std::size_t b = e - 500;
    EXPECT_NEAR(mean(r.trace.force, b, e), levels[i], 1.0) << "level " << i;
    EXPECT_NEAR(mean(r.trace.true_force, b, e), levels[i], 1.5) << "true force, level " << i;
  }
  for (double t : r.rise_times) EXPECT_TRUE(std::isfinite(t));
  EXPECT_EQ(r.trace.command_limited, 0u);
}

INSTANTIATE_TEST_SUITE_P(AllModes, ForceSteps,
                         ::testing::Values(OperationMode::kFixed, OperationMode::kResistive,
                                           OperationMode::kPassive),
                         [](const auto& p) { return std::string(mode_name(p.param)); });

TEST_P(ForceSteps, SynthesizedHinfIsStableAndConverges) {
  const ForceStepReport r = experiment_force_steps(base("run_hinf.yaml"), GetParam());
  ASSERT_TRUE(r.completed()) << r.run.stop_reason;
  std::printf("[ measured ] H-inf (synthesized) %s: e_qc %.2f %%, rise %.3f %.3f %.3f s\n",
              std::string(mode_name(GetParam())).c_str(), r.e_qc, r.rise_times[0], r.rise_times[1],
              r.rise_times[2]);
  // The plant integrates (a held velocity winds the spring up in every mode with K_h > 0), so the
  // loop is type 1: on each level the error decays. Assert that the last 0.5 s of every level is
  // closer to the reference than its first 0.5 s, and within 2 N in the modes where the filter's
  // crossover leaves the loop fast (fixed, resistive).
  const double third = 8.0 / 3.0;
  const double levels[3] = {100.0, 0.0, -100.0};
  for (int i = 0; i < 3; ++i) {
    const auto b0 = static_cast<std::size_t>(i * third * 1000.0) + 2;
    const auto e = static_cast<std::size_t>((i + 1) * third * 1000.0) - 1;
    const double early = std::abs(mean(r.trace.force, b0, b0 + 500) - levels[i]);
    const double late = std::abs(mean(r.trace.force, e - 500, e) - levels[i]);
    EXPECT_LT(late, early) << "level " << i;
    if (GetParam() != OperationMode::kPassive) {
      EXPECT_LT(late, 2.0) << "level " << i;
    }
  }
}

TEST(MarkovSwitch, ForceTrackingHoldsThroughTheResistiveToPassiveJump) {
  const MarkovSwitchReport r = experiment_markov_switch(base("run_paper.yaml"));
  ASSERT_TRUE(r.completed()) << r.run.stop_reason;
  std::printf(
      "[ measured ] RR-DMJLS resistive->passive: e_qc %.2f / %.2f %%, max error %.2f / "
      "%.2f N before / after, detector delay %.3f s\n",
      r.e_qc_resistive, r.e_qc_passive, r.max_error_before_jump, r.max_error_after_jump,
      r.detection_delay);
  // "Holds": the error after the jump stays within 1.5x (+2 N of noise) of the error before.
  EXPECT_LT(r.max_error_after_jump, 1.5 * r.max_error_before_jump + 2.0);
  EXPECT_LT(r.e_qc_passive, 1.5 * r.e_qc_resistive);
}

TEST(MarkovSwitch, RrDmjlsHoldsUnderRandomJumpsOfEq36) {
  // The user jumps at random (Eq. 36, one transition every 0.2 s, seeded): tracking stays
  // within 1.5x the e_qc and 2x (+2 N of noise) the worst error of the scripted single jump.
  const MarkovSwitchReport scripted = experiment_markov_switch(base("run_paper.yaml"));
  const RandomSwitchReport r = experiment_random_switching(base("run_paper.yaml"), 0.2, 1);
  ASSERT_TRUE(r.completed()) << r.run.stop_reason;
  std::printf(
      "[ measured ] RR-DMJLS random switching: %llu jumps, e_qc %.2f %%, max error %.2f N\n",
      static_cast<unsigned long long>(r.jumps), r.e_qc, r.max_abs_error);
  ASSERT_GE(r.jumps, 5u);  // the chain did jump
  EXPECT_LT(r.e_qc, 1.5 * scripted.e_qc_resistive);
  EXPECT_LT(r.max_abs_error, 2.0 * scripted.max_error_before_jump + 2.0);
}

TEST(Impedance, PureStiffnessIsRendered) {
  const ImpedanceReport r = experiment_impedance(base("run_paper.yaml"), 0.0);
  ASSERT_TRUE(r.completed()) << r.run.stop_reason;
  std::printf(
      "[ measured ] RR-DMJLS K_v 15, B_v 0: K_r %.2f (%.2f %%) resistive, %.2f (%.2f %%) "
      "passive\n",
      r.kr[0], r.e_kv[0], r.kr[1], r.e_kv[1]);
  // Below the force loop's bandwidth the platform renders tau = K_v phi_e: at 0.25 Hz against a
  // ~0.7 Hz force loop the phase lag keeps K_r within 10 % of K_v.
  for (int p = 0; p < 2; ++p) EXPECT_NEAR(r.kr[p], 15.0, 1.5) << (p ? "passive" : "resistive");
}

TEST(ClosedLoop, RunsAreBitIdenticalForTheSameSeed) {
  config::RunConfig rc = base("run_paper.yaml");
  prepare_experiment(rc, "bit_identical");
  rc.loop.duration = 2.0;
  const SrparTrace a = record_srpar_run(rc).trace, b = record_srpar_run(rc).trace;
  ASSERT_EQ(a.force.size(), 2000u);
  ASSERT_EQ(a.force.size(), b.force.size());
  EXPECT_EQ(a.force, b.force);
  EXPECT_EQ(a.command, b.command);
  rc.sim.seed = 2;
  EXPECT_NE(record_srpar_run(rc).trace.force, a.force);
}

TEST(ClosedLoop, ExperimentsRunTheSupervisedLoop) {
  // An experiment's run is a run session like `seactl run`'s: the supervisor ends it with the
  // stop requested at the end of its duration, on the simulated clock, with its timing figures.
  const ForceStepReport r =
      experiment_force_steps(base("run_paper.yaml"), OperationMode::kPassive);
  ASSERT_TRUE(r.completed()) << r.run.stop_reason;
  EXPECT_EQ(r.run.supervisor, "stop requested");
  EXPECT_EQ(r.run.clock, config::ClockKind::kSimulated);
  EXPECT_EQ(r.trace.size(), 8000u);  // every controlled cycle of the 8 s
  EXPECT_GT(r.run.cycles, 8000u);    // plus the safe stop's
  EXPECT_TRUE(r.run.figures.has_ground_truth);
  EXPECT_EQ(r.run.figures.controlled_cycles, 8000u);
}

TEST(ClosedLoop, AFaultDuringAnExperimentEndsInTheSafeStop) {
  // The potentiometer freezes 2 s into the force steps: the supervisor latches within 3 cycles,
  // the drive gets zeros from then on and ends disabled, and the experiment reports the fault.
  const config::RunConfig base_rc = base("run_paper.yaml");
  std::unique_ptr<test::FaultInjectingBackend> faulty;
  run::RunHooks hooks;
  hooks.decorate_backend = [&](hal::HardwareBackend& inner) -> hal::HardwareBackend& {
    faulty = std::make_unique<test::FaultInjectingBackend>(inner);
    faulty->pot_fault = test::FaultInjectingBackend::Fault::kFreeze;
    faulty->active_from = 2000;
    return *faulty;
  };
  const ForceStepReport r = experiment_force_steps(base_rc, OperationMode::kResistive, hooks);
  EXPECT_FALSE(r.completed());
  EXPECT_EQ(r.run.outcome, run::RunOutcome::kFault);
  EXPECT_EQ(r.run.supervisor, "potentiometer stale");
  EXPECT_NE(r.run.stop_reason.find("potentiometer stale"), std::string::npos) << r.run.stop_reason;
  EXPECT_GE(r.run.fault_cycle, 2000u);
  EXPECT_LE(r.run.fault_cycle, 2000u + 3u);
  ASSERT_GT(faulty->written.size(), r.run.fault_cycle);
  for (std::size_t i = r.run.fault_cycle; i < faulty->written.size(); ++i) {
    ASSERT_EQ(faulty->written[i], 0.0) << i;
  }
  EXPECT_EQ(faulty->quick_stops, 1);  // the stop ramp, once
  EXPECT_GE(faulty->disables, 1);     // then disabled (the backend is gone after the run)
  EXPECT_LE(r.trace.size(), r.run.fault_cycle);  // nothing recorded after the stop began
}

}  // namespace
}  // namespace seactl::experiments
