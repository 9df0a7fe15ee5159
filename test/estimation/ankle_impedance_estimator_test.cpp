// The ankle-impedance estimate, the tau_h observer and the impedance detector on synthetic
// ankles whose true parameters are known exactly: the regressions are checked against them.
#include "seactl/estimation/ankle_impedance_estimator.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <random>

#include "seactl/control/impedance_mode_detector.h"
#include "seactl/estimation/patient_torque_observer.h"

namespace seactl {
namespace {

constexpr double kTs = 1e-3, kJac = 0.03, kJplat = 0.0013, kCplat = 3.5;
constexpr double kPi = std::numbers::pi;

AnkleImpedanceEstimatorParams params() {
  AnkleImpedanceEstimatorParams p;
  p.sample_time = kTs;
  p.jacobian = kJac;
  p.platform_inertia = kJplat;
  p.platform_damping = kCplat;
  p.filter_cutoff = 10.0;
  p.memory = 0.07;
  p.excitation_angle = 2e-4;
  p.angle_noise = 2e-5;
  p.load_torque = 0.1;
  p.locked_stiffness = 8944.0;
  p.min_fit = 0.8;
  p.initial_stiffness = 200.0;
  p.initial_damping = 5.0;
  p.initial_inertia = 0.08;
  return p;
}

/// The spring force that makes an ankle (K, C, J_h) with the patient's own torque b follow
/// phi(t) = a sin(2 pi f t) on the platform (load side of Eqs. 7-8).
struct SyntheticAnkle {
  double k, c, jh, a, f, b;
  double b_rate = 0.0;  ///< the patient's torque ramps at this [N m/s]: b + b_rate t
  double angle(double t) const { return a * std::sin(2 * kPi * f * t); }
  double force(double t) const {
    const double w = 2 * kPi * f;
    const double phi = angle(t), dphi = a * w * std::cos(w * t), ddphi = -w * w * phi;
    return ((kJplat + jh) * ddphi + (kCplat + c) * dphi + k * phi + b + b_rate * t) / kJac;
  }
};

/// Mean |K_h-hat - K| / K over 1-6 s of the resistive ankle at therapy motion, with a white
/// error on the potentiometer's deflection that enters phi_l as -e / J and J F_s as J K_s e (the
/// rig's errors in the variables), fitted with the error's covariance subtracted or not.
double stiffness_error_with_deflection_error(double angle_error_assumed, std::uint64_t seed) {
  constexpr double kKs = 320000.0, kError = 5e-5;  // [N/m]; [rad] of phi_l per sample
  const SyntheticAnkle ankle{200.0, 5.0, 0.08, 0.014, 0.25, 1.0};
  AnkleImpedanceEstimatorParams p = params();
  p.spring_stiffness = kKs;
  p.angle_error = angle_error_assumed;
  AnkleImpedanceEstimator est(p);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, kError * kJac);  // [m] of deflection
  double sum = 0.0;
  int count = 0;
  for (int k = 0; k < 6000; ++k) {
    const double t = k * kTs, e = n(rng);
    const AnkleImpedanceEstimate& a =
        est.update(ankle.force(t) + kKs * e, ankle.angle(t) - e / kJac);
    if (k >= 1000 && a.excitation == AnkleExcitation::kMoving) {
      sum += std::abs(a.stiffness - ankle.k) / ankle.k;
      ++count;
    }
  }
  EXPECT_GT(count, 4000);
  return sum / count;
}

TEST(AnkleImpedanceEstimator, SubtractsThePotentiometersSharedError) {
  // Measured over seeds 1-4: plain least squares 3.2-3.6 % off on average, compensated 2.3-2.8 %
  // (0.70-0.78 of it; what is left is the error's variance through the 0.07 s memory and the
  // cap at half the filtered second derivative's measured variance).
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const double plain = stiffness_error_with_deflection_error(0.0, seed);
    const double compensated = stiffness_error_with_deflection_error(5e-5, seed);
    EXPECT_LT(compensated, 0.85 * plain) << seed;
    EXPECT_LT(compensated, 0.03) << seed;
  }
}

TEST(AnkleImpedanceEstimator, FindsStiffnessAndOffsetOfAMovingAnkle) {
  // Table 1's resistive ankle at the default run's motion (0.014 rad at 0.25 Hz) pushing with
  // 1 N m of its own. Noise-free data through the same filter: what is left is the filter's
  // semi-implicit Euler (the same for both sides) and the start: 1 % on K, 0.02 N m on b.
  const SyntheticAnkle ankle{200.0, 5.0, 0.08, 0.014, 0.25, 1.0};
  AnkleImpedanceEstimator est(params());
  for (int k = 0; k < 6000; ++k) {
    const double t = k * kTs;
    est.update(ankle.force(t), ankle.angle(t));
  }
  const AnkleImpedanceEstimate& e = est.estimate();
  EXPECT_EQ(e.excitation, AnkleExcitation::kMoving);
  EXPECT_TRUE(e.confident);
  EXPECT_NEAR(e.stiffness, 200.0, 2.0);
  EXPECT_NEAR(e.torque_offset, 1.0, 0.02);
  EXPECT_GT(e.fit, 0.99);
}

TEST(AnkleImpedanceEstimator, StatesHowFarADriftingPushMovesTheStiffness) {
  // The second patient's resistive ankle (350 N m/rad) at its motion under the default
  // impedance (8.2 mrad at 0.25 Hz) while its push ramps at 0.9 N m/s, the rate 1 s after it
  // enters the mode. The same ankle without the ramp is fitted alongside: the difference
  // between the two fits is what the ramp did, and drift_sensitivity must say it beforehand
  // (the fit is linear in y; what is left is the filter's start on the ramp: measured within
  // 0.85 % of the shift, 3 % allowed; the sensitivity without the regularization's carried
  // share was 10x off). The shift itself is tau_h' / phi', up to 21 % of K here: why K_h-hat
  // of a pushing, stiff ankle needs the uncertainty.
  const SyntheticAnkle still{350.0, 8.0, 0.06, 0.0082, 0.25, 0.5};
  SyntheticAnkle pushing = still;
  pushing.b_rate = 0.9;
  AnkleImpedanceEstimator a(params()), b(params());
  int compared = 0;
  double largest_shift = 0.0, worst = 0.0;
  for (int k = 0; k < 8000; ++k) {
    const double t = k * kTs;
    const AnkleImpedanceEstimate& ea = a.update(still.force(t), still.angle(t));
    const AnkleImpedanceEstimate& eb = b.update(pushing.force(t), pushing.angle(t));
    if (k < 1000 || eb.excitation != AnkleExcitation::kMoving) continue;
    const double shift = eb.stiffness - ea.stiffness;
    const double said = pushing.b_rate * eb.drift_sensitivity;
    // Only where the shift is worth stating (beyond 1 % of K; near a turning point the
    // sensitivity grows as 1 / phi' and the motion leaves the excitation rule).
    if (std::abs(shift) < 3.5) continue;
    ++compared;
    largest_shift = std::max(largest_shift, std::abs(shift));
    worst = std::max(worst, std::abs(said - shift) / std::abs(shift));
  }
  std::printf(
      "drift: %d samples compared, largest shift %.1f N m/rad, sensitivity off by %.3f %%\n",
      compared, largest_shift, 100.0 * worst);
  EXPECT_GT(compared, 5000);
  EXPECT_GT(largest_shift, 0.2 * 350.0);
  EXPECT_LT(worst, 0.03);
  // Without the push the fit is right, and says so (noise-free data: no standard error to
  // speak of).
  EXPECT_NEAR(a.estimate().stiffness, 350.0, 3.5);
}

TEST(AnkleImpedanceEstimator, ItsStandardErrorMatchesTheScatterOverNoiseSeeds) {
  // The resistive ankle of Table 1 with the rig's potentiometer error (as in
  // SubtractsThePotentiometersSharedError) over 200 noise seeds: the spread of K_h-hat at one
  // instant across the seeds against the standard error the fit reports there, on the fast
  // stretch of the motion and nearer its turning point.
  constexpr double kKs = 320000.0, kError = 5e-5;
  const SyntheticAnkle ankle{200.0, 5.0, 0.08, 0.014, 0.25, 1.0};
  AnkleImpedanceEstimatorParams p = params();
  p.spring_stiffness = kKs;
  p.angle_error = kError;
  constexpr int kSeeds = 200;
  // Samples: phi' at its largest (t = 4 s) and at a third of it (t = 4.8 s, 0.8 of a quarter
  // period after the zero crossing: cos(0.4 pi) = 0.31).
  const std::array<int, 2> at = {4000, 4800};
  std::array<double, 2> sum{}, sum_sq{}, se_sum{};
  for (int seed = 1; seed <= kSeeds; ++seed) {
    AnkleImpedanceEstimator est(p);
    std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
    std::normal_distribution<double> n(0.0, kError * kJac);
    for (int k = 0; k <= at[1]; ++k) {
      const double t = k * kTs, e = n(rng);
      const AnkleImpedanceEstimate& a =
          est.update(ankle.force(t) + kKs * e, ankle.angle(t) - e / kJac);
      for (std::size_t i = 0; i < at.size(); ++i) {
        if (k != at[i]) continue;
        ASSERT_EQ(a.excitation, AnkleExcitation::kMoving);
        sum[i] += a.stiffness;
        sum_sq[i] += a.stiffness * a.stiffness;
        se_sum[i] += a.stiffness_standard_error;
      }
    }
  }
  std::array<double, 2> ratio{};
  for (std::size_t i = 0; i < at.size(); ++i) {
    const double mean = sum[i] / kSeeds;
    const double scatter = std::sqrt(std::max(sum_sq[i] / kSeeds - mean * mean, 0.0));
    ratio[i] = (se_sum[i] / kSeeds) / scatter;
    std::printf("t %.1f s: K_h-hat %.1f, scatter %.2f, standard error %.2f N m/rad (ratio %.2f)\n",
                at[i] * kTs, mean, scatter, se_sum[i] / kSeeds, ratio[i]);
    // Within a factor 2 either way: the independent-sample count is the filter's correlation
    // time, a round figure, and the residual also holds the filter's own start.
    EXPECT_GT(ratio[i], 0.5) << at[i];
    EXPECT_LT(ratio[i], 2.0) << at[i];
  }
  // Where phi' is smaller the error is larger, and the fit says so.
  EXPECT_GT(se_sum[1], 1.5 * se_sum[0]);
}

TEST(AnkleImpedanceEstimator, FollowsAPassiveAnkleWithinTheGoal) {
  // Passive after resistive: within 15 % of the new K_h 1 s after the change (the goal).
  AnkleImpedanceEstimator est(params());
  const SyntheticAnkle res{200.0, 5.0, 0.08, 0.014, 0.25, 0.0};
  const SyntheticAnkle pas{20.0, 0.5, 0.02, 0.086, 0.25, 0.0};
  for (int k = 0; k < 3000; ++k) est.update(res.force(k * kTs), res.angle(k * kTs));
  for (int k = 3000; k < 4000; ++k) est.update(pas.force(k * kTs), pas.angle(k * kTs));
  EXPECT_NEAR(est.estimate().stiffness, 20.0, 3.0);
}

TEST(AnkleImpedanceEstimator, AnAnkleAtRestTeachesNothing) {
  // The explicit excitation rule: no motion and no load -> none, the estimate held, not
  // confident.
  AnkleImpedanceEstimator est(params());
  for (int k = 0; k < 2000; ++k) est.update(10.0, 0.01);
  const AnkleImpedanceEstimate& e = est.estimate();
  EXPECT_EQ(e.excitation, AnkleExcitation::kNone);
  EXPECT_FALSE(e.confident);
  EXPECT_EQ(e.stiffness, 200.0);
  EXPECT_EQ(e.damping, 5.0);
}

TEST(AnkleImpedanceEstimator, ALoadedAnkleThatDoesNotMoveIsLocked) {
  // The fixed mode: the foot torque swings by +-3 N m and the angle stays within the sensor
  // floor (+-5e-6 rad of noise-like dither): locked, a stiffness bound, no number claimed.
  AnkleImpedanceEstimator est(params());
  for (int k = 0; k < 3000; ++k) {
    const double t = k * kTs;
    const double torque = 3.0 * std::sin(2 * kPi * 0.25 * t + 1.0);
    est.update(torque / kJac, 5e-6 * ((k % 2) ? 1.0 : -1.0));
  }
  const AnkleImpedanceEstimate& e = est.estimate();
  EXPECT_EQ(e.excitation, AnkleExcitation::kLocked);
  EXPECT_TRUE(e.confident);
  EXPECT_GT(e.stiffness_bound, 8944.0);
  EXPECT_EQ(e.stiffness, 200.0);  // held: a locked ankle's stiffness is not estimated
}

TEST(AnkleImpedanceEstimator, RefusesBadSettingsApartFromUpdate) {
  AnkleImpedanceEstimatorParams p = params();
  EXPECT_EQ(AnkleImpedanceEstimator::check(p), nullptr);
  p.excitation_angle = p.angle_noise;
  EXPECT_NE(AnkleImpedanceEstimator::check(p), nullptr);
  EXPECT_THROW(AnkleImpedanceEstimator{p}, std::invalid_argument);
  p = params();
  p.filter_cutoff = 100.0;  // 2 pi f T_s = 0.63: beyond the filter's discretization
  EXPECT_NE(AnkleImpedanceEstimator::check(p), nullptr);
  p = params();
  p.memory = std::nan("");
  EXPECT_NE(AnkleImpedanceEstimator::check(p), nullptr);
}

TEST(PatientTorqueObserver, RecoversTheVoluntaryTorqueGivenTheAnkle) {
  // A 0.05 Hz, 1 N m push on Table 1's resistive ankle moving as in the default run. With the
  // ankle's model exact, what is left is the 5 Hz filter's lag of a 0.05 Hz signal (1.6 % of
  // its amplitude in phase) and the start: 0.03 N m after 1 s.
  PatientTorqueObserverParams p{kTs, kJac, kJplat, kCplat, 5.0};
  PatientTorqueObserver obs(p);
  const ObserverAnkleModel m{0.08, 5.0, 200.0};
  double max_err = 0.0;
  for (int k = 0; k < 10000; ++k) {
    const double t = k * kTs;
    const double b = std::sin(2 * kPi * 0.05 * t);
    const SyntheticAnkle ankle{200.0, 5.0, 0.08, 0.014, 0.25, b};
    const double tau = obs.update(ankle.force(t), ankle.angle(t), m);
    if (t > 1.0) max_err = std::max(max_err, std::abs(tau - b));
  }
  EXPECT_LT(max_err, 0.03);
}

TEST(PatientTorqueObserver, AModelChangeDoesNotLeaveThePreviousAnkleInTheFilter) {
  // The ankle goes from Table 1's resistive to its passive model at t_s = 1 s, where the
  // motion is at its 0.014 rad peak; the patient holds 0.5 N m throughout, and the observer is
  // given the right model each sample. Subtracting the passive model from the filtered signals
  // alone would read the resistive stiffness torque still in Q's memory, (200 - 20) 0.014 =
  // 2.5 N m at the switch, as the patient's; the switched model's own filter leaves the
  // discretization of Q's derivative states (measured: 1.5e-4 N m; 2.5 N m without it).
  PatientTorqueObserverParams p{kTs, kJac, kJplat, kCplat, 5.0};
  PatientTorqueObserver obs(p);
  const ObserverAnkleModel resistive{0.08, 5.0, 200.0}, passive{0.02, 0.5, 20.0};
  double max_err = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * kTs;
    const bool after = t >= 1.0;
    const SyntheticAnkle ankle = after ? SyntheticAnkle{20.0, 0.5, 0.02, 0.014, 0.25, 0.5}
                                       : SyntheticAnkle{200.0, 5.0, 0.08, 0.014, 0.25, 0.5};
    const double tau = obs.update(ankle.force(t), ankle.angle(t), after ? passive : resistive);
    if (t > 0.5) max_err = std::max(max_err, std::abs(tau - 0.5));
  }
  EXPECT_LT(max_err, 0.01);
}

ImpedanceModeDetectorParams detector_params() {
  ImpedanceModeDetectorParams d;
  d.stiffness = {4e5, 200.0, 20.0};
  d.damping = {1e5, 5.0, 0.5};
  d.inertia = {50.0, 0.08, 0.02};
  d.transition << 0.95, 0.05, 0.0, 0.0, 0.9, 0.1, 0.0, 0.1, 0.9;
  d.dwell_time = 0.0;
  d.sample_time = kTs;
  d.residual_noise = 0.05;
  d.threshold = 10.0;
  d.offset_memory = 0.07;
  d.min_offset_samples = 23;
  d.evidence_gate = 4.0;
  return d;
}

TEST(ImpedanceModeDetector, TakesAllowedJumpsOnly) {
  // Resistive, then passive, then a locked ankle: the detector follows the change within 150 ms
  // (the goal) and stays, but never re-enters fixed (p_21 = p_31 = 0 in Eq. 36).
  AnkleImpedanceEstimator est(params());
  ImpedanceModeDetector det(detector_params(), OperationMode::kResistive);
  const SyntheticAnkle res{200.0, 5.0, 0.08, 0.014, 0.25, 0.0};
  const SyntheticAnkle pas{20.0, 0.5, 0.02, 0.086, 0.25, 0.0};
  for (int k = 0; k < 2000; ++k) {
    est.update(res.force(k * kTs), res.angle(k * kTs));
    ASSERT_EQ(det.step(est), OperationMode::kResistive) << k;
  }
  int detected = -1;
  for (int k = 2000; k < 5000; ++k) {
    // The passive ankle from the zero crossing at 2 s on (angle continuous, its rate jumps).
    est.update(pas.force(k * kTs), pas.angle(k * kTs));
    if (det.step(est) == OperationMode::kPassive && detected < 0) detected = k;
    if (detected >= 0) {
      ASSERT_EQ(det.mode(), OperationMode::kPassive) << k;
    }
  }
  ASSERT_GE(detected, 0);
  EXPECT_LE((detected - 2000) * kTs, 0.15);
  // The ankle stops at the passive peak (5 s) and the torque swings by 3 N m about what held
  // it there: locked. Fixed is not re-entered (a stiffer ankle may read resistive: allowed).
  const double held = pas.angle(5.0);
  for (int k = 0; k < 2000; ++k) {
    est.update((20.0 * held + 3.0 * std::sin(2 * kPi * 0.25 * k * kTs)) / kJac, held);
    EXPECT_NE(det.step(est), OperationMode::kFixed) << k;
  }
  EXPECT_EQ(est.estimate().excitation, AnkleExcitation::kLocked);
}

TEST(ImpedanceModeDetector, TakesTheResistiveAnkleAtOnceWhenItStiffensOutOfNeutral) {
  // A passive ankle 0.077 rad out stiffens to the resistive one and returns towards it within
  // 30 ms (what the impedance loop does at such a switch): (K_r - K_p) phi = 13.9 N m appears at
  // once. The resistive model's offset, restarted at its CUSUM's last zero, counts after the
  // filter's correlation time (23 samples) and the evidence is there a few samples later
  // (measured 35 ms). Tracked over the memory instead, that offset held the 13.9 N m the model
  // had failed to explain before the switch, and the detector took 0.3-0.4 s (the README's
  // passive -> resistive delays before; this test fails so).
  AnkleImpedanceEstimator est(params());
  ImpedanceModeDetector det(detector_params(), OperationMode::kPassive);
  const SyntheticAnkle pas{20.0, 0.5, 0.02, 0.086, 0.25, 0.0};
  const SyntheticAnkle res{200.0, 5.0, 0.08, 0.014, 0.25, 0.0};
  constexpr double kSwitch = 2.7, kTau = 0.03;
  const double w = 2 * kPi * 0.25;
  const double gap = pas.angle(kSwitch) - res.angle(kSwitch);
  ASSERT_LT(pas.angle(kSwitch), -0.07);
  int detected = -1;
  for (int k = 0; k < 4000; ++k) {
    const double t = k * kTs;
    if (t < kSwitch) {
      // (The filter's start from rest on a moving ankle may read resistive for a moment.)
      est.update(pas.force(t), pas.angle(t));
      const OperationMode m = det.step(est);
      if (t >= 0.5) {
        ASSERT_EQ(m, OperationMode::kPassive) << k;
      }
      continue;
    }
    const double x = gap * std::exp(-(t - kSwitch) / kTau);
    const double phi = res.angle(t) + x;
    const double dphi = res.a * w * std::cos(w * t) - x / kTau;
    const double ddphi = -w * w * res.angle(t) + x / (kTau * kTau);
    const double force = ((kJplat + res.jh) * ddphi + (kCplat + res.c) * dphi + res.k * phi) / kJac;
    est.update(force, phi);
    if (det.step(est) == OperationMode::kResistive && detected < 0) detected = k;
    if (detected >= 0 && t > kSwitch + 0.2) {
      ASSERT_EQ(det.mode(), OperationMode::kResistive) << k;
    }
  }
  ASSERT_GE(detected, 0);
  EXPECT_LE(detected * kTs - kSwitch, 0.05);
}

TEST(ImpedanceModeDetector, TakesBackAResistiveAnkleThatBarelyMoves) {
  // The detector (falsely) passive from 2.8 s on, the ankle resistive at the default run's
  // 0.014 rad and near its turning point at 3 s: the two models' predictions differ there by
  // less than the evidence gate, but the gate holds back only the evidence for a softer ankle,
  // so the resistive one is taken back before the ankle is mid-stroke again (measured at
  // 2.904 s, 104 ms). Gated both ways, the detector waited for the motion to open the gate
  // (3.592 s).
  AnkleImpedanceEstimator est(params());
  const SyntheticAnkle res{200.0, 5.0, 0.08, 0.014, 0.25, 0.0};
  constexpr int kStart = 2800;
  for (int k = 0; k < kStart; ++k) est.update(res.force(k * kTs), res.angle(k * kTs));
  ImpedanceModeDetector det(detector_params(), OperationMode::kPassive);
  int taken = -1;
  for (int k = kStart; k < 6000; ++k) {
    est.update(res.force(k * kTs), res.angle(k * kTs));
    const OperationMode m = det.step(est);
    if (taken < 0 && m == OperationMode::kResistive) taken = k;
    if (taken >= 0) {
      ASSERT_EQ(m, OperationMode::kResistive) << k;
    }
  }
  ASSERT_GE(taken, 0);
  EXPECT_LE((taken - kStart) * kTs, 0.3) << "taken at " << taken * kTs << " s";
}

TEST(ImpedanceModeDetector, LeavesTheLockedAnkleWhenItMoves) {
  AnkleImpedanceEstimator est(params());
  ImpedanceModeDetector det(detector_params(), OperationMode::kFixed);
  for (int k = 0; k < 1000; ++k) {
    est.update(3.0 * std::sin(2 * kPi * 0.25 * k * kTs + 1.0) / kJac, 0.0);
    EXPECT_EQ(det.step(est), OperationMode::kFixed);
  }
  const SyntheticAnkle res{200.0, 5.0, 0.08, 0.014, 0.25, 0.0};
  int k = 1000;
  for (; k < 3000 && det.step(est) != OperationMode::kResistive; ++k) {
    est.update(res.force(k * kTs), res.angle(k * kTs));
  }
  EXPECT_LT(k, 3000);
}

TEST(ImpedanceModeDetector, RefusesPatientsItCannotTellApart) {
  ImpedanceModeDetectorParams d = detector_params();
  EXPECT_EQ(ImpedanceModeDetector::check(d), nullptr);
  d.stiffness[2] = 150.0;  // passive within a factor 1.5 of resistive
  EXPECT_NE(ImpedanceModeDetector::check(d), nullptr);
  d = detector_params();
  d.residual_noise = 0.0;
  EXPECT_NE(ImpedanceModeDetector::check(d), nullptr);
  d = detector_params();
  d.offset_memory = 0.0;
  EXPECT_NE(ImpedanceModeDetector::check(d), nullptr);
  d = detector_params();
  d.min_offset_samples = 0;
  EXPECT_NE(ImpedanceModeDetector::check(d), nullptr);
  d = detector_params();
  d.evidence_gate = -1.0;
  EXPECT_NE(ImpedanceModeDetector::check(d), nullptr);
}

// Issue 24: the parameter check's boundary: a platform without inertia or damping (0, the
// ideal the papers' model allows) is accepted, the least negative value refused.
TEST(PatientTorqueObserver, AcceptsAZeroPlatformInertiaAndDampingAndRefusesNegativeOnes) {
  const PatientTorqueObserverParams zero{kTs, kJac, 0.0, 0.0, 5.0};
  EXPECT_EQ(PatientTorqueObserver::check(zero), nullptr);
  EXPECT_NO_THROW(PatientTorqueObserver{zero});
  PatientTorqueObserverParams neg = zero;
  neg.platform_inertia = -1e-12;
  EXPECT_NE(PatientTorqueObserver::check(neg), nullptr);
  neg = zero;
  neg.platform_damping = -1e-12;
  EXPECT_NE(PatientTorqueObserver::check(neg), nullptr);
}

}  // namespace
}  // namespace seactl
