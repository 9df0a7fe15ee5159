// The closed loops on the simulated plant, through the run session and the supervised rig loop.
// Asserted: what the physics guarantees (integral action removes the steady-state error, the loops
// stay bounded, a run is reproducible); the paper's figures are printed for the record, not
// asserted.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "../support/fault_injection.h"
#include "seactl/experiments/srpar_experiments.h"
#include "seactl/experiments/trapezoid_experiment.h"
#include "seactl/hal/backends.h"
#include "seactl/model/srpar_transfer_function.h"
#include "seactl/model/state_space.h"

namespace seactl::experiments {
namespace {

// The paper's force steps are sharp (Sec. 4.1); the product's are blended (ForceStepOptions).
const ForceStepOptions kPaperSteps{0.0};

config::RunConfig base(const std::string& file) {
  return config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/srpar/" + file);
}

double mean(const std::vector<double>& v, std::size_t b, std::size_t e) {
  return std::accumulate(v.begin() + static_cast<long>(b), v.begin() + static_cast<long>(e), 0.0) /
         static_cast<double>(e - b);
}

class ForceSteps : public ::testing::TestWithParam<OperationMode> {};

TEST_P(ForceSteps, RrDmjlsSettlesOnEveryLevel) {
  const ForceStepReport r = experiment_force_steps(base("run_paper.yaml"), GetParam(), kPaperSteps);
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

/// The sampled closed loop of the H-infinity filter K (force error -> w_m^d, same-sample
/// feedback, no delay: run_hinf.yaml has command_delay 0 and measurement_delay 0) around the
/// plant P (w_m^d -> F_s, Eq. 13 as derived in srpar_transfer_function.h, exact ZOH):
///   x = [x_p; x_k],  A = [[A_p - B_p D_k C_p, B_p C_k], [-B_k C_p, A_k]],  B = [B_p D_k; B_k],
///   e = F_d - F_s = -C_p x_p + F_d.
struct SampledLoop {
  Eigen::MatrixXd a;
  Eigen::VectorXd b;
  Eigen::RowVectorXd c;  // the force error, less the reference's feedthrough (e = c x + F_d)
};

SampledLoop hinf_closed_loop(const config::RunConfig& rc, OperationMode mode) {
  const SrparPlatform& pf = rc.srpar->platform;
  const StateSpace p = c2d_zoh(realize(srpar_force_per_velocity_command(
                                   srpar_lumped_model(pf, rc.srpar->patient.mode(mode)))),
                               pf.sample_time);
  const StateSpace& k = rc.controller.srpar.hinf_filter;
  const Eigen::Index np = p.a.rows(), nk = k.a.rows();
  SampledLoop l;
  l.a.setZero(np + nk, np + nk);
  l.a.topLeftCorner(np, np) = p.a - k.d * p.b * p.c;
  l.a.topRightCorner(np, nk) = p.b * k.c;
  l.a.bottomLeftCorner(nk, np) = -k.b * p.c;
  l.a.bottomRightCorner(nk, nk) = k.a;
  l.b.resize(np + nk);
  l.b << k.d * p.b, k.b;
  l.c = Eigen::RowVectorXd::Zero(np + nk);
  l.c.head(np) = -p.c;
  return l;
}

TEST_P(ForceSteps, SynthesizedHinfIsStableAndConverges) {
  const config::RunConfig rc = base("run_hinf.yaml");
  const OperationMode mode = GetParam();
  const SampledLoop loop = hinf_closed_loop(rc, mode);
  // Stability. The synthesized filter is a PI in z: its one pole is the integrator at z = 1,
  // with an integral gain so small that the closed loop moves it only to 1 - 3e-8; the loop is
  // type 1 through the plant's own integrator (a held w_m winds the spring up: a pole at s = 0
  // whenever K_h > 0). So asserted: (1) every closed-loop eigenvalue strictly inside the unit
  // circle; (2) all but that one within |z| <= 0.999, i.e. a time constant below
  // -T_s / ln 0.999 = 1.0 s, so that each 2.67 s level of the test sees its transient decay by
  // at least e^-2.67; (3) the slow one is the filter's integrator (within 1e-6 of z = 1) and is
  // all but invisible in the force error: after a 100 N reference step the linear loop's error
  // stays below 0.05 N from 8 s to 300 s (if the slow mode carried weight, it would still be at
  // e^-0.01 of it there).
  const Eigen::VectorXcd eig = Eigen::EigenSolver<Eigen::MatrixXd>(loop.a).eigenvalues();
  const double ts = rc.srpar->platform.sample_time;
  Eigen::Index slow = 0;
  (eig.array() - 1.0).abs().minCoeff(&slow);
  double others = 0.0;
  for (Eigen::Index i = 0; i < eig.size(); ++i) {
    EXPECT_LT(std::abs(eig(i)), 1.0) << "eigenvalue " << eig(i);
    if (i != slow) others = std::max(others, std::abs(eig(i)));
  }
  std::printf(
      "[ measured ] H-inf closed loop, %s mode: |z| %.6f (time constant %.3f s) and the "
      "filter's integrator at 1 - %.2g\n",
      std::string(mode_name(mode)).c_str(), others, -ts / std::log(others),
      1.0 - std::abs(eig(slow)));
  EXPECT_LE(others, 0.999);
  EXPECT_LT(std::abs(eig(slow) - 1.0), 1e-6);
  {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(loop.a.rows()), next = x;
    double worst_tail = 0.0;
    for (int k = 0; k < 300000; ++k) {
      if (k >= 8000) worst_tail = std::max(worst_tail, std::abs(loop.c.dot(x) + 100.0));
      next.noalias() = loop.a * x;
      next += loop.b * 100.0;
      x.swap(next);
    }
    EXPECT_LT(worst_tail, 0.05) << "linear loop error after a 100 N step, 8 s to 300 s";
  }

  // Bounded error: the run on the simulated plant (potentiometer quantization and noise, the
  // current limit, the patient's nonlinear-free impedance) against the linear loop above driven
  // by the same 100/0/-100 N reference. On each level's last 0.5 s the mean measured error is
  // the linear prediction to within 1.5 N: the 0.3 N RMS sensor noise averages to ~0.02 N over
  // 500 samples, the 12-bit log-taper potentiometer steps about 1 N (the noise dithers it, so
  // its mean bias is below half a step), and the current limit, which the linear loop lacks,
  // is met only during the steps' first milliseconds (measured: the two agree within 0.04 N).
  const ForceStepReport r = experiment_force_steps(rc, mode, kPaperSteps);
  ASSERT_TRUE(r.completed()) << r.run.stop_reason;
  std::printf("[ measured ] H-inf (synthesized) %s: e_qc %.2f %%, rise %.3f %.3f %.3f s\n",
              std::string(mode_name(mode)).c_str(), r.e_qc, r.rise_times[0], r.rise_times[1],
              r.rise_times[2]);
  const std::size_t n = r.trace.size();
  ASSERT_EQ(n, 8000u);
  std::vector<double> predicted(n);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(loop.a.rows()), next = x;
  for (std::size_t i = 0; i < n; ++i) {
    const double fd = r.trace.force_reference[i];
    predicted[i] = loop.c.dot(x) + fd;
    next.noalias() = loop.a * x;
    next += loop.b * fd;
    x.swap(next);
  }
  const double third = 8.0 / 3.0;
  const double levels[3] = {100.0, 0.0, -100.0};
  for (int i = 0; i < 3; ++i) {
    const auto e = static_cast<std::size_t>((i + 1) * third * 1000.0) - 1;
    const double measured = levels[i] - mean(r.trace.force, e - 500, e);
    const double linear = mean(predicted, e - 500, e);
    std::printf("[ measured ]   level %d: mean error %.3f N, linear loop %.3f N\n", i, measured,
                linear);
    EXPECT_NEAR(measured, linear, 1.5) << "level " << i;
    // And the loop has converged: what remains is below 2 N (2 % of the step) in the fast
    // modes; in the passive mode the linear loop's own residue plus the same 1.5 N.
    EXPECT_LT(std::abs(measured), (mode == OperationMode::kPassive ? std::abs(linear) : 0.5) + 1.5)
        << "level " << i;
  }
}

// Absolute bounds of the force tracking under mode jumps, from the specification the paper
// sets itself (Sec. 4.1, Fig. 6): RR-DMJLS tracks "appropriately" with a normalized mean error
// e_qc (Eq. 55) of at most 14.24 % (its worst mode, on the rig, with friction the simulation
// does not have). For the 50 N sine of these tests that e_qc is a mean |error| of 7.12 N, i.e. a
// sinusoidal error of amplitude (pi/2) 7.12 = 11.2 N. The max |error| then has an absolute
// bound: in one mode, that amplitude plus 2 N of sensor (0.3 N RMS noise at 4 sigma, 1.2 N, and
// half of the ~1 N step of the 12-bit log-taper potentiometer); across a jump, the error moves
// from one mode's steady-state trajectory to the other's, so it is bounded by the sum of the two
// amplitudes (triangle inequality), 22.4 N, plus the same 2 N.
constexpr double kSpecEqc = 14.24;  // [%], Sec. 4.1
constexpr double kSpecErrorAmplitude = 0.5 * 3.14159265358979 * kSpecEqc / 100.0 * 50.0;  // [N]
constexpr double kSensorPeak = 2.0;                                                       // [N]

TEST(MarkovSwitch, ForceTrackingHoldsThroughTheResistiveToPassiveJump) {
  const MarkovSwitchReport r = experiment_markov_switch(base("run_paper.yaml"));
  ASSERT_TRUE(r.completed()) << r.run.stop_reason;
  std::printf(
      "[ measured ] RR-DMJLS resistive->passive: e_qc %.2f / %.2f %%, max error %.2f / "
      "%.2f N before / after, detector delay %.3f s\n",
      r.e_qc_resistive, r.e_qc_passive, r.max_error_before_jump, r.max_error_after_jump,
      r.detection_delay);
  EXPECT_LT(r.e_qc_resistive, kSpecEqc);
  EXPECT_LT(r.e_qc_passive, kSpecEqc);
  EXPECT_LT(r.max_error_before_jump, kSpecErrorAmplitude + kSensorPeak);
  EXPECT_LT(r.max_error_after_jump, 2.0 * kSpecErrorAmplitude + kSensorPeak);
  // "Holds": and relative to itself, the error after the jump stays within 1.5x (+2 N of
  // noise) of the error before.
  EXPECT_LT(r.max_error_after_jump, 1.5 * r.max_error_before_jump + 2.0);
  EXPECT_LT(r.e_qc_passive, 1.5 * r.e_qc_resistive);
}

TEST(MarkovSwitch, RrDmjlsHoldsUnderRandomJumpsOfEq36) {
  // The user jumps at random (Eq. 36, one transition every 0.2 s, seeded): the same absolute
  // bounds as the single jump, over the whole run.
  const RandomSwitchReport r = experiment_random_switching(base("run_paper.yaml"), 0.2, 1);
  ASSERT_TRUE(r.completed()) << r.run.stop_reason;
  std::printf(
      "[ measured ] RR-DMJLS random switching: %llu jumps, e_qc %.2f %%, max error %.2f N\n",
      static_cast<unsigned long long>(r.jumps), r.e_qc, r.max_abs_error);
  ASSERT_GE(r.jumps, 5u);  // the chain did jump
  EXPECT_LT(r.e_qc, kSpecEqc);
  EXPECT_LT(r.max_abs_error, 2.0 * kSpecErrorAmplitude + kSensorPeak);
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

TEST(PaperDrive, MostCyclesTouchTheCurrentLimitWhichTrackingDoesNotSee) {
  // README, Models, "Current limit": with Table 1's K_p = 30.42 A/(rad/s) a command step above
  // 25 / 30.42 = 0.8 rad/s per sample saturates the current for part of a millisecond, and the
  // potentiometer's noise and quantization through the gain row make such steps in most cycles
  // of the paper preset's closed loop (measured: 87.4 % of the cycles, 53 % of the time; 92.8 %
  // and 49 % with the quantization off, the noise kept). The force tracking does not see it:
  // quantization on and off differ by 0.04 % (asserted < 0.1 %), deterministic runs.
  config::RunConfig rc = base("run_paper.yaml");
  rc.sim.quantize = true;
  const run::RunSummary q = hal::run_rig(rc);
  rc.sim.quantize = false;
  const run::RunSummary e = hal::run_rig(rc);
  ASSERT_EQ(q.outcome, run::RunOutcome::kCompleted) << q.stop_reason;
  ASSERT_EQ(e.outcome, run::RunOutcome::kCompleted) << e.stop_reason;
  const loop::RunFigures& fq = q.figures;
  const loop::RunFigures& fe = e.figures;
  const auto share = [](const loop::RunFigures& f) {
    return static_cast<double>(f.current_limited_cycles) / static_cast<double>(f.cycles);
  };
  std::printf(
      "[ measured ] paper preset: at the current limit in %.1f %% of the cycles, %.2f %% of the "
      "time (quantized), %.1f %% / %.2f %% (exact); tracking %.4f vs %.4f N (%+.3f %%)\n",
      100.0 * share(fq), 100.0 * fq.current_limited_time, 100.0 * share(fe),
      100.0 * fe.current_limited_time, fq.force_tracking_rms_error, fe.force_tracking_rms_error,
      100.0 * (fq.force_tracking_rms_error / fe.force_tracking_rms_error - 1.0));
  EXPECT_GT(share(fq), 0.5);  // "most cycles"
  EXPECT_GT(share(fe), 0.5);
  EXPECT_NEAR(fq.force_tracking_rms_error / fe.force_tracking_rms_error, 1.0, 1e-3);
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

TEST(ClosedLoop, AnExperimentOnADriveKeepsTheRunFilesClock) {
  // On the simulated plant an experiment runs on the simulated clock; on a drive it keeps the
  // run file's real time (a lock-step loop on a rig would run at the bus's pace while the
  // drive's loops keep theirs: identify and the trapezoid on the rig are real-time runs).
  for (const char* file : {"run_epos_rig.yaml", "run_default.yaml"}) {
    config::RunConfig rc = base(file);
    rc.loop.clock = config::ClockKind::kRealtime;
    prepare_experiment(rc, "clock");
    EXPECT_EQ(rc.loop.clock, rc.backend == config::BackendKind::kEpos
                                 ? config::ClockKind::kRealtime
                                 : config::ClockKind::kSimulated)
        << file;
  }
  config::RunConfig rotary =
      config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/fourbythree/run_epos_rig.yaml");
  ASSERT_EQ(rotary.backend, config::BackendKind::kEpos);
  EXPECT_EQ(trapezoid_config(rotary, std::nullopt, false).loop.clock, config::ClockKind::kRealtime);
}

TEST(ClosedLoop, ExperimentsRunTheSupervisedLoop) {
  // An experiment's run is a run session like `seactl run`'s: the supervisor ends it with the
  // stop requested at the end of its duration, on the simulated clock, with its timing figures.
  const ForceStepReport r =
      experiment_force_steps(base("run_paper.yaml"), OperationMode::kPassive, kPaperSteps);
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
  const ForceStepReport r =
      experiment_force_steps(base_rc, OperationMode::kResistive, kPaperSteps, hooks);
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
