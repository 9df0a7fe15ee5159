// The default SRPAR run (the rig design of RR-DMJLS) on the harsh plant: the rig-like EPOS with
// its current and velocity loops, one sample of CANopen delay, potentiometer noise and
// quantization. Asserted: the figures the design was made for (the force-control issue's
// table), each against its specification, not against a previous run of the same code.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>

#include "seactl/experiments/srpar_experiments.h"

namespace seactl::experiments {
namespace {

config::RunConfig default_run() {
  config::RunConfig rc =
      config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/srpar/run_default.yaml");
  rc.loop.clock = config::ClockKind::kSimulated;
  rc.telemetry.enabled = false;
  return rc;
}

TEST(RigDesign, DefaultRunIsOneAMotorCanRun) {
  const config::RunConfig rc = default_run();
  ASSERT_EQ(rc.sim.drive_model, config::SimDriveModel::kRig);
  ASSERT_EQ(rc.sim.command_delay, 1);
  const SrparRun r = record_srpar_run(rc);
  ASSERT_TRUE(r.completed());
  const loop::RunFigures& f = r.run.figures;
  std::printf(
      "[ measured ] default run: at the current limit %.3f %% of the time, RMS current %.3f A, "
      "peak %.2f A, tracking RMS %.3f N, command change RMS %.3f rad/s, power above 50 Hz "
      "%.2f %%\n",
      100.0 * f.current_limited_time, f.rms_drive_current, f.max_abs_drive_current,
      f.force_tracking_rms_error, f.command_change_rms, 100.0 * f.command_power_above_50hz);
  EXPECT_LE(f.current_limited_time, 0.01);  // <= 1 % of the time at the current limit
  // The motor's rated continuous current (RE 40 148866: 5.77 A) bounds the RMS current.
  EXPECT_LE(f.rms_drive_current, 5.77);
  EXPECT_LE(f.force_tracking_rms_error, 1.5);  // measured force: includes the 0.49 N of noise
  EXPECT_LT(f.max_i2t_load, 1.0);              // never in the I2t fold-back
  // A command that buzzes would put its power above 50 Hz (the paper's design: 24 %); the
  // feedforward's content at 0.25 Hz dominates a quiet one.
  EXPECT_LT(f.command_power_above_50hz, 0.05);
}

class RigForceSteps : public ::testing::TestWithParam<OperationMode> {};

TEST_P(RigForceSteps, EqcIsWithinThePaperHardwareFigure) {
  const ForceStepReport r = experiment_force_steps(default_run(), GetParam());
  ASSERT_TRUE(r.completed());
  ASSERT_EQ(r.transition_time, config::kReferenceStepTransition);
  std::printf("[ measured ] rig design %s: e_qc %.2f %%, rise %.3f %.3f %.3f s\n",
              std::string(mode_name(GetParam())).c_str(), r.e_qc, r.rise_times[0], r.rise_times[1],
              r.rise_times[2]);
  // Sec. 4.1's hardware: 14.24 / 11.97 / 11.9 % (fixed / resistive / passive).
  const double paper = GetParam() == OperationMode::kFixed       ? 14.24
                       : GetParam() == OperationMode::kResistive ? 11.97
                                                                 : 11.9;
  EXPECT_LE(r.e_qc, paper);
  for (double t : r.rise_times) EXPECT_LT(t, 0.1);  // a 10 Hz loop rises in ~35 ms
}

// Issue 21 item 5: the product's steps, blended over kReferenceStepTransition (50 ms) with their
// rate fed forward D samples early, less the load's motion (LoadReferenceModel) and through the
// drive's velocity loop (VelocityLoopInverse), overshoot (true force) at most 3 % and rise
// (10-90 %, from the step time, the blend included) in at most 40 ms, in each mode and at each
// of the three steps; e_qc no worse than the sharp steps'. Measured: overshoot 0.49-0.74 %,
// rise 26-29 ms, e_qc 0.41-0.46 % against the sharp steps' 10.8-14.7 %, 19-31 ms, 1.35-1.41 %
// (and before this feedforward, 10.6-16.8 %, e_qc 1.37-1.82 %). Figures only where no
// limit bound: no sample at the command limit M_u or at the drive's current limit (peak
// 7.6-12.3 A of 25 A), I2t below fold-back.
TEST_P(RigForceSteps, BlendedStepsDoNotOvershoot) {
  const ForceStepReport sharp = experiment_force_steps(default_run(), GetParam(), {0.0});
  const ForceStepReport r = experiment_force_steps(default_run(), GetParam());
  ASSERT_TRUE(sharp.completed() && r.completed());
  const char* m = mode_name(GetParam()).data();
  std::printf(
      "[ measured ] %s sharp: e_qc %.3f %%, overshoot %.2f %.2f %.2f %%, rise %.1f %.1f "
      "%.1f ms\n",
      m, sharp.e_qc, sharp.overshoots[0], sharp.overshoots[1], sharp.overshoots[2],
      1e3 * sharp.rise_times[0], 1e3 * sharp.rise_times[1], 1e3 * sharp.rise_times[2]);
  std::printf(
      "[ measured ] %s blended %.0f ms: e_qc %.3f %%, overshoot %.2f %.2f %.2f %%, rise "
      "%.1f %.1f %.1f ms, peak current %.2f A, I2t %.3f\n",
      m, 1e3 * r.transition_time, r.e_qc, r.overshoots[0], r.overshoots[1], r.overshoots[2],
      1e3 * r.rise_times[0], 1e3 * r.rise_times[1], 1e3 * r.rise_times[2],
      r.run.figures.max_abs_drive_current, r.run.figures.max_i2t_load);
  EXPECT_EQ(r.trace.command_limited, 0u);
  EXPECT_EQ(r.trace.current_limited, 0u);
  EXPECT_LT(r.run.figures.max_i2t_load, 1.0);
  double sharp_worst = 0.0;
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_LE(r.overshoots[k], 3.0) << "step " << k;
    EXPECT_LE(r.rise_times[k], 0.040) << "step " << k;
    sharp_worst = std::max(sharp_worst, sharp.overshoots[k]);
  }
  EXPECT_GT(sharp_worst, 5.0);  // what the blend is for
  EXPECT_LE(r.e_qc, sharp.e_qc);
}

INSTANTIATE_TEST_SUITE_P(AllModes, RigForceSteps,
                         ::testing::Values(OperationMode::kFixed, OperationMode::kResistive,
                                           OperationMode::kPassive),
                         [](const auto& p) { return std::string(mode_name(p.param)); });

TEST(RigDesign, EqcIsEvenAcrossModes) {
  double lo = 1e9, hi = 0.0;
  for (OperationMode m : kAllOperationModes) {
    const double e = experiment_force_steps(default_run(), m).e_qc;
    lo = std::min(lo, e);
    hi = std::max(hi, e);
  }
  EXPECT_LE(hi / lo, 1.5);  // the max/min
}

/// |F_s / F_d| (true force) of a chirp run at frequency fc, by quadrature demodulation over a
/// window of three periods at the chirp's instantaneous frequency.
std::complex<double> chirp_gain(const SrparTrace& tr, double f_end, double sweep, double fc) {
  const double rate = f_end / sweep;  // Hz/s, from 0 Hz
  const double t_c = fc / rate;
  const double half = 1.5 / fc;
  std::complex<double> num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < tr.size(); ++i) {
    const double t = tr.t[i];
    if (t < t_c - half || t > t_c + half) continue;
    const double phase = std::numbers::pi * rate * t * t;  // 2 pi int_0^t rate tau d tau
    const std::complex<double> e = std::polar(1.0, -phase);
    num += tr.true_force[i] * e;
    den += tr.force_reference[i] * e;
  }
  return num / den;
}

TEST(RigDesign, ForceBandwidthIsAtLeast10HzInEveryMode) {
  // Fig. 9's closed-loop chirp, extended to 20 Hz. 20 N rather than 100 N: at 100 N the
  // motor's viscous load alone (C_m w / K_t with w = 2 pi f F / a) reaches the 25 A limit near
  // 13 Hz, and the bandwidth of a linear loop is what is asked.
  for (OperationMode m : kAllOperationModes) {
    config::RunConfig rc = force_steps_config(default_run(), m);
    const double f_end = 20.0, sweep = 20.0;
    rc.loop.duration = sweep;
    SignalProfile chirp;
    chirp.type = SignalProfile::Type::kChirp;
    chirp.amplitude = 20.0;
    chirp.f_start = 0.0;
    chirp.f_end = f_end;
    chirp.sweep_time = sweep;
    rc.controller.srpar.force_reference = chirp;
    const SrparRun r = record_srpar_run(rc);
    ASSERT_TRUE(r.completed());
    double worst = 1e9, peak = 0.0;
    for (double fc = 1.0; fc <= 10.0; fc += 0.5) {
      const double g = std::abs(chirp_gain(r.trace, f_end, sweep, fc));
      worst = std::min(worst, g);
      peak = std::max(peak, g);
    }
    std::printf("[ measured ] %s: |F_s/F_d| from 1 to 10 Hz within %.3f .. %.3f\n",
                std::string(mode_name(m)).c_str(), worst, peak);
    EXPECT_GT(worst, std::pow(10.0, -3.0 / 20.0)) << mode_name(m);  // above -3 dB to 10 Hz
    EXPECT_LT(peak, std::pow(10.0, 6.0 / 20.0)) << mode_name(m);    // and no resonance (+6 dB)
  }
}

TEST(RigDesign, TwoSamplesOfCanDelayStayStable) {
  // The design holds one more sample than it was made for (the mean-square radius is in the
  // table); on the plant: a CANopen path with two samples of delay still tracks.
  config::RunConfig rc = default_run();
  rc.sim.command_delay = 2;
  const SrparRun r = record_srpar_run(rc);
  ASSERT_TRUE(r.completed());
  std::printf("[ measured ] two samples of delay: tracking %.3f N, RMS current %.3f A\n",
              r.run.figures.force_tracking_rms_error, r.run.figures.rms_drive_current);
  EXPECT_LE(r.run.figures.force_tracking_rms_error, 3.0);  // twice the one-delay spec
  EXPECT_LE(r.run.figures.current_limited_time, 0.01);
}

}  // namespace
}  // namespace seactl::experiments
