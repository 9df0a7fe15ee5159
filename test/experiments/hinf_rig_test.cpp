// The H-infinity filter of the rig design (tools/hinf/README.md, "The rig design") on the harsh
// plant: the rig-like EPOS (current and velocity loops, I2t), the CANopen delay, the
// potentiometer's noise and quantization. Asserted: bounds from the drive's ratings and the
// specification of issue 8, each with its reason. The paper's presets on the same plant (the
// Eq. 53 filter, the Table 2 RR-DMJLS) are run for the record, and what they do (a limit cycle
// at the current limit; the current limit most of the time) is asserted so that the README's
// account of them stays true.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <numeric>

#include "seactl/config/discrete_filter_file.h"
#include "seactl/experiments/srpar_experiments.h"

namespace seactl::experiments {
namespace {

// The paper's force steps are sharp (Sec. 4.1); the product's are blended (ForceStepOptions).
const ForceStepOptions kPaperSteps{0.0};

config::RunConfig base(const std::string& file) {
  return config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/srpar/" + file);
}

/// The harsh plant, as run_default.yaml has it; checked so that no edit of the run file can
/// quietly turn these tests into ones on the idealized plant.
void expect_harsh_plant(const config::RunConfig& rc) {
  ASSERT_EQ(rc.sim.drive_model, config::SimDriveModel::kRig);
  ASSERT_EQ(rc.sim.command_delay, 1);
  ASSERT_TRUE(rc.sim.quantize);
  ASSERT_GT(rc.sim.potentiometer_noise, 0.0);
}

/// RMS of F_d - F_s (measured) over the samples with t in [from, to).
double rms_error(const SrparTrace& tr, double from, double to) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < tr.size(); ++i) {
    if (tr.t[i] < from || tr.t[i] >= to) continue;
    const double e = tr.force_reference[i] - tr.force[i];
    sum += e * e;
    ++n;
  }
  return n ? std::sqrt(sum / static_cast<double>(n)) : NAN;
}

double mean(const std::vector<double>& v, std::size_t b, std::size_t e) {
  return std::accumulate(v.begin() + static_cast<long>(b), v.begin() + static_cast<long>(e), 0.0) /
         static_cast<double>(e - b);
}

/// The command delay of the CANopen path: 1 sample as shipped, and 2 (a late RPDO), which the
/// filter's margins cover (tools/hinf README: 3 and 4 samples in all, GM >= 6 dB, PM >= 35 deg).
class HinfRigRun : public ::testing::TestWithParam<int> {};

TEST_P(HinfRigRun, StaysWithinTheDrivesRatingsAndTracks) {
  config::RunConfig rc = base("run_hinf_rig.yaml");
  expect_harsh_plant(rc);
  ASSERT_EQ(rc.controller_type(), ControllerType::kHinf);
  rc.sim.command_delay = GetParam();
  prepare_experiment(rc, "hinf_rig");
  const SrparRun r = record_srpar_run(rc);
  ASSERT_TRUE(r.completed()) << r.run.stop_reason;
  const loop::RunFigures& f = r.run.figures;
  ASSERT_TRUE(f.has_ground_truth);
  std::printf(
      "[ measured ] H-inf rig, run, command delay %d: tracking %.3f N rms, current %.3f A rms / "
      "%.2f A peak, %.3f %% "
      "at the limit, I2t %.4f, command change %.3f rad/s rms, power above 50 Hz %.3f %%\n",
      GetParam(), f.force_tracking_rms_error, f.rms_drive_current, f.max_abs_current,
      100.0 * f.current_limited_time, f.max_i2t_load, f.command_change_rms,
      100.0 * f.command_power_above_50hz);
  // Issue 8's goal: at most 1 % of the time at the current limit.
  EXPECT_LE(f.current_limited_time, 0.01);
  // The motor's rated continuous current (its data sheet, platform.yaml): above it the winding
  // overheats; the drive's I2t state must never reach its fold-back level (1).
  const double rated = rc.srpar->platform.winding.rated_current;
  EXPECT_LT(f.rms_drive_current, rated);
  EXPECT_LT(f.max_i2t_load, 1.0);
  EXPECT_EQ(f.law_limited_cycles, 0u);  // M_u never binds
  // Command noise: the design study reaches 0.1-0.7 rad/s rms of sample-to-sample
  // change under this sensor noise; the filter's own share is 0.42 (rad/s)/N x 0.49 N = 0.21
  // rad/s (tools/hinf README). The upper end of the study's range is the bound.
  EXPECT_LT(f.command_change_rms, 0.7);
  // Above 50 Hz the filter rolls off (|K| = 1.2 (rad/s)/N at 100 Hz, 0.6 at 150 Hz): the model
  // puts the sensor noise it passes there at 0.09 (rad/s)^2, ~1e-4 of a command of ~30 rad/s
  // rms. 1 % leaves two orders of magnitude for what the model omits: the summary's
  // second-order high-pass also lets through some of the command below 50 Hz, and the mode
  // switch's transient.
  EXPECT_LT(f.command_power_above_50hz, 0.01);
  // Tracking away from the patient's resistive -> passive switch at 5 s (a step in the load
  // the filter has no model of; its transient is reported, not bounded, see the README): the
  // 1-DOF loop tracks through S only. |S| at the 0.25 Hz reference is at most 0.013 (passive,
  // tools/hinf README) on a force amplitude of ~93 N: 0.86 N rms; the potentiometer's 0.49 N rms
  // enters F_s (measured) through |S| ~ 1: together sqrt(0.86^2 + 0.49^2) = 0.99 N. Bound 1.2 N:
  // 20 % for the model's idealized drive (0.95-1.03 gain, 3.2 ms vs 3.5 ms of delay).
  const double before = rms_error(r.trace, 1.0, 5.0), after = rms_error(r.trace, 5.5, 10.0);
  std::printf("[ measured ] tracking 1-5 s %.3f N rms, 5.5-10 s %.3f N rms\n", before, after);
  EXPECT_LT(before, 1.2);
  EXPECT_LT(after, 1.2);
}

INSTANTIATE_TEST_SUITE_P(CommandDelay, HinfRigRun, ::testing::Values(1, 2),
                         [](const auto& p) { return "delay_" + std::to_string(p.param); });

class HinfRigForceSteps : public ::testing::TestWithParam<OperationMode> {};

TEST_P(HinfRigForceSteps, MeetTheHardwareFiguresAndSettle) {
  config::RunConfig rc = base("run_hinf_rig.yaml");
  expect_harsh_plant(rc);
  const ForceStepReport r = experiment_force_steps(rc, GetParam(), kPaperSteps);
  ASSERT_TRUE(r.completed()) << r.run.stop_reason;
  const loop::RunFigures& f = r.run.figures;
  std::printf(
      "[ measured ] H-inf rig %s steps: e_qc %.2f %%, rise %.3f %.3f %.3f s, max |F| %.1f N, "
      "current %.2f A rms, %.3f %% at the limit, command change %.3f rad/s rms\n",
      std::string(mode_name(GetParam())).c_str(), r.e_qc, r.rise_times[0], r.rise_times[1],
      r.rise_times[2], r.max_abs_force, f.rms_drive_current, 100.0 * f.current_limited_time,
      f.command_change_rms);
  // Issue 8: e_qc within the paper's hardware figure of the mode (Sec. 4.1).
  const double hardware[3] = {14.24, 11.97, 11.9};
  EXPECT_LE(r.e_qc, hardware[static_cast<int>(GetParam()) - 1]);  // modes are numbered from 1
  // A 100 N step asks 100 N x |K| ~ 160 rad/s of the drive at once: the current limit binds for
  // a few ms per step (3 steps of 8 s); 1 % of the time is the bound for a whole run.
  EXPECT_LE(f.current_limited_time, 0.01);
  EXPECT_LT(f.rms_drive_current, rc.srpar->platform.winding.rated_current);
  EXPECT_LT(f.max_i2t_load, 1.0);
  // The rise within a -3 dB bandwidth of >= 10 Hz: a first-order loop of 10 Hz rises (10-90 %)
  // in 0.35 / 10 Hz = 35 ms; the passive mode's |F_s/F_d| sags to ~0.75 at 10 Hz and the rest
  // comes with the filter's integral action (its zero at 35 rad/s, ~30 ms), so 0.1 s.
  for (double t : r.rise_times) {
    EXPECT_TRUE(std::isfinite(t));
    EXPECT_LT(t, 0.1);
  }
  // Type 1 (the plant integrates in every mode with K_h > 0): over the last 0.5 s of each level
  // the mean force is the reference. 1 N, as the RR-DMJLS test: the sensor's 0.49 N rms averaged
  // over 500 samples is 0.02 N; the rest is the filter's slow poles (~0.7 rad/s) cancelling.
  const double third = 8.0 / 3.0;
  const double levels[3] = {100.0, 0.0, -100.0};
  for (int i = 0; i < 3; ++i) {
    const auto e = static_cast<std::size_t>((i + 1) * third * 1000.0) - 1;
    EXPECT_NEAR(mean(r.trace.force, e - 500, e), levels[i], 1.0) << "level " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(AllModes, HinfRigForceSteps,
                         ::testing::Values(OperationMode::kFixed, OperationMode::kResistive,
                                           OperationMode::kPassive),
                         [](const auto& p) { return std::string(mode_name(p.param)); });

class HinfRigBandwidth : public ::testing::TestWithParam<OperationMode> {};

TEST_P(HinfRigBandwidth, ForceFollowsA20NSineWithin3dBUpTo10Hz) {
  // Issue 8: a closed-loop force bandwidth (F_s/F_d, -3 dB) of >= 10 Hz in the resistive and
  // passive modes. Measured as the chirp would, with stepped 20 N sines: the fundamental
  // of the measured F_s over that of F_d, over the whole periods of [1, 3) s (the first second
  // for the transient). Every frequency up to 10 Hz must pass: the soft modes' |F_s/F_d| sags
  // between 5 and 15 Hz (0.746 at the bottom in the model, tools/hinf README), so the test
  // checks the sag, not only 10 Hz. The bound is the specification itself, 1/sqrt(2); the
  // potentiometer noise in the fundamental over 2000 samples is ~0.49 N / sqrt(1000) / 20 N ~
  // 0.1 %, far below the 4 % between the model's sag and the bound.
  config::RunConfig rc = base("run_hinf_rig.yaml");
  expect_harsh_plant(rc);
  prepare_experiment(rc, "hinf_rig_bandwidth");
  rc.loop.duration = 3.0;
  SrparControllerParams& p = rc.controller.srpar;
  p.reference = ReferenceType::kForce;
  p.mode_source = ModeSource::kConstant;
  p.initial_mode = GetParam();
  rc.sim.mode_switching.type = config::ModeSwitching::Type::kSchedule;
  rc.sim.mode_switching.times = {0.0};
  rc.sim.mode_switching.modes = {GetParam()};
  for (double f : {1.0, 2.0, 5.0, 7.0, 10.0}) {
    p.force_reference = SignalProfile{};
    p.force_reference.type = SignalProfile::Type::kSine;
    p.force_reference.amplitude = 20.0;
    p.force_reference.frequency = f;
    const SrparRun r = record_srpar_run(rc);
    ASSERT_TRUE(r.completed()) << r.run.stop_reason;
    std::complex<double> num, den;
    for (std::size_t i = 0; i < r.trace.size(); ++i) {
      if (r.trace.t[i] < 1.0) continue;
      const std::complex<double> e = std::polar(1.0, -2.0 * std::numbers::pi * f * r.trace.t[i]);
      num += r.trace.force[i] * e;
      den += r.trace.force_reference[i] * e;
    }
    const double gain = std::abs(num / den);
    std::printf("[ measured ] H-inf rig %s: |F_s/F_d| at %.0f Hz = %.3f\n",
                std::string(mode_name(GetParam())).c_str(), f, gain);
    EXPECT_GE(gain, 1.0 / std::sqrt(2.0)) << f << " Hz";
  }
}

INSTANTIATE_TEST_SUITE_P(SoftModes, HinfRigBandwidth,
                         ::testing::Values(OperationMode::kResistive, OperationMode::kPassive),
                         [](const auto& p) { return std::string(mode_name(p.param)); });

TEST(HinfRig, EveryModeHasMaxOverMinEqcWithinOneAndAHalf) {
  // Issue 8: the three modes' e_qc within a factor 1.5 of each other (one filter, three loads).
  double lo = INFINITY, hi = 0.0;
  for (OperationMode m :
       {OperationMode::kFixed, OperationMode::kResistive, OperationMode::kPassive}) {
    const double e = experiment_force_steps(base("run_hinf_rig.yaml"), m, kPaperSteps).e_qc;
    lo = std::min(lo, e);
    hi = std::max(hi, e);
  }
  EXPECT_LE(hi / lo, 1.5) << hi << " / " << lo;
}

TEST(HinfRig, PaperEq53OnTheHarshPlantChattersAtTheCurrentLimit) {
  // For the record (issue 8: report what the paper's design does on the harsh plant). Eq. 53 is
  // linearly unstable with the rig's 3 samples of delay (|z| = 1.018-1.025 in the three modes,
  // tools/hinf README): its crossover (~400 rad/s) loses 80 deg to the delay. The current limit
  // bounds the growth, so the run completes, in a limit cycle: the command changes by > 10
  // rad/s per sample, the current sits at its limit for > 5 % of the time and the RMS current
  // exceeds the motor's rating, the I2t state reaching fold-back. If a change to the simulated
  // drive ever makes this run look healthy, the README's account of Eq. 53 must be re-measured.
  config::RunConfig rc = base("run_hinf_rig.yaml");
  expect_harsh_plant(rc);
  rc.controller.hinf_filter = std::string(SEACTL_CONFIG_DIR) + "/srpar/hinf_paper_1khz.yaml";
  rc.controller.srpar.hinf_filter =
      config::load_discrete_filter(rc.controller.hinf_filter, rc.srpar->platform.sample_time).model;
  prepare_experiment(rc, "hinf_paper_rig");
  // The record of what the watchdogs stop (Watchdogs.* in test/loop): here they only report, so
  // that the limit cycle runs its 10 s.
  rc.supervisor.watchdogs.stop = false;
  const SrparRun r = record_srpar_run(rc);
  const loop::RunFigures& f = r.run.figures;
  std::printf(
      "[ measured ] H-inf Eq. 53 on the rig: tracking %.3f N rms, current %.3f A rms, %.2f %% at "
      "the limit, I2t %.3f, command change %.2f rad/s rms, power above 50 Hz %.1f %%\n",
      f.force_tracking_rms_error, f.rms_drive_current, 100.0 * f.current_limited_time,
      f.max_i2t_load, f.command_change_rms, 100.0 * f.command_power_above_50hz);
  EXPECT_GT(f.command_change_rms, 10.0);
  EXPECT_GT(f.current_limited_time, 0.05);
  EXPECT_GT(f.rms_drive_current, rc.srpar->platform.winding.rated_current);
  EXPECT_GE(f.max_i2t_load, 1.0 - 1e-3);
}

TEST(PaperPresets, RrDmjlsTable2OnTheHarshPlantSitsAtTheCurrentLimit) {
  // The comparison's third column (tools/hinf README): the paper's RR-DMJLS (Table 2 gains,
  // run_paper.yaml) on the same harsh plant. Table 2's K_2 of -11 to -17 (rad/s)/N puts the
  // potentiometer's ~1 N quantum and 0.4 N of noise straight into the command, and the CANopen
  // sample of delay destabilizes the passive row (issue 8): the current sits at its limit for
  // more than a third of the run, the RMS current is above the motor's rating and the I2t
  // reaches fold-back. Recorded like Eq. 53 above, so that the README's account stays true.
  config::RunConfig rc = base("run_paper.yaml");
  rc.sim.drive_model = config::SimDriveModel::kRig;
  rc.sim.command_delay = 1;
  expect_harsh_plant(rc);
  prepare_experiment(rc, "paper_rrdmjls_rig");
  const SrparRun r = record_srpar_run(rc);
  const loop::RunFigures& f = r.run.figures;
  std::printf(
      "[ measured ] RR-DMJLS Table 2 on the rig: tracking %.3f N rms, current %.3f A rms, %.2f %% "
      "at the limit, I2t %.3f, command change %.2f rad/s rms, power above 50 Hz %.1f %%\n",
      f.force_tracking_rms_error, f.rms_drive_current, 100.0 * f.current_limited_time,
      f.max_i2t_load, f.command_change_rms, 100.0 * f.command_power_above_50hz);
  EXPECT_GT(f.current_limited_time, 1.0 / 3.0);
  EXPECT_GT(f.rms_drive_current, rc.srpar->platform.winding.rated_current);
  EXPECT_GE(f.max_i2t_load, 1.0 - 1e-3);
}

}  // namespace
}  // namespace seactl::experiments
