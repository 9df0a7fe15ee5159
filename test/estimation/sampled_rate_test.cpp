// SampledRate and the estimators built on it: a reading the HAL repeats (its sensor's sample
// counter did not advance: a TPDO late or lost) holds the rate, and the next new sample is
// differenced over every period since the last one. On a ramp that is exactly what the
// estimator would have said had no sample been lost (the one-pole filter over n periods of one
// slope, a_n = 1 - (1 - a)^n), so the tests compare with the all-new run to rounding.
#include "seactl/estimation/sampled_rate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "seactl/config/srpar_platform.h"
#include "seactl/estimation/rotary_joint_estimator.h"
#include "seactl/estimation/srpar_estimator.h"

namespace seactl {
namespace {

constexpr double kTs = 1e-3;

// Cycles whose sample is a repeat: every 7th, and a run of three at 500.
bool repeated(int k) { return (k % 7 == 3) || (k >= 500 && k < 503); }

TEST(SampledRate, AllNewSamplesAreTheOnePoleFilterOfTheBackwardDifference) {
  const double f = 40.0, a = 1.0 - std::exp(-2.0 * std::numbers::pi * f * kTs);
  SampledRate r(kTs, f);
  double y = 0.0, last = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const double x = std::sin(0.013 * k) + 0.001 * ((k * 7919) % 13);
    if (k > 0) y += a * ((x - last) / kTs - y);
    last = x;
    ASSERT_DOUBLE_EQ(r.update(x, true), y) << "cycle " << k;
  }
}

TEST(SampledRate, ARepeatedSampleHoldsTheRateAndTheNextNewOneSpansEveryPeriod) {
  // A ramp of 1.3 rad/s that starts at cycle 100 (a transient for the filter to be in).
  const auto ramp = [](int k) { return k < 100 ? 0.0 : 1.3 * (k - 100) * kTs; };
  SampledRate clean(kTs, 40.0), lossy(kTs, 40.0);
  int last_new = 0;
  for (int k = 0; k < 1000; ++k) {
    const double c = clean.update(ramp(k), true);
    const bool is_new = !repeated(k);
    if (is_new) last_new = k;
    const double held = lossy.rate();
    // The HAL repeats its last reading: the value passed is the last new one.
    const double l = lossy.update(ramp(last_new), is_new);
    if (!is_new) {
      EXPECT_EQ(l, held) << "cycle " << k;
      EXPECT_GE(lossy.periods_waited(), 2);
      continue;
    }
    EXPECT_EQ(lossy.periods_waited(), 1);
    EXPECT_NEAR(l, c, 1e-9) << "cycle " << k;
  }
  EXPECT_NEAR(lossy.rate(), 1.3, 1e-9);  // settled on the slope, whatever was lost
}

TEST(SampledRate, ANaiveDifferenceOfTheRepeatWouldKick) {
  // What the held rate avoids, on the same ramp: the repeat taken as new reads as the motion
  // stopping for one cycle (a drop of a * 1.3 rad/s) and jumping two the next.
  SampledRate held(kTs, 40.0), naive(kTs, 40.0);
  double worst_held = 0.0, worst_naive = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const bool is_new = !(k % 97 == 50);
    const double x = 1.3 * (is_new ? k : k - 1) * kTs;
    const double h = held.update(x, is_new), n = naive.update(x, true);
    if (k > 300) {
      worst_held = std::max(worst_held, std::abs(h - 1.3));
      worst_naive = std::max(worst_naive, std::abs(n - 1.3));
    }
  }
  EXPECT_LT(worst_held, 1e-9);
  const double a = 1.0 - std::exp(-2.0 * std::numbers::pi * 40.0 * kTs);
  EXPECT_NEAR(worst_naive, a * 1.3, 1e-6);  // 0.29 rad/s: the kick the loop would see
}

TEST(SampledRate, TheFilterDecaysOverTheWholeWait) {
  const double f = 40.0, a = 1.0 - std::exp(-2.0 * std::numbers::pi * f * kTs);
  SampledRate r(kTs, f);
  r.update(0.0, true);
  r.update(1e-3, true);  // rate a * 1.0
  const double r0 = r.rate();
  EXPECT_NEAR(r0, a, 1e-12);
  for (int k = 0; k < 4; ++k) r.update(1e-3, false);  // four repeats
  r.update(1e-3, true);  // no motion over 5 periods: the state decayed for all five
  EXPECT_NEAR(r.rate(), r0 * std::pow(1.0 - a, 5), 1e-12);
}

TEST(SampledRate, AnInfiniteCutOffIsThePlainBackwardDifference) {
  SampledRate r(kTs, std::numeric_limits<double>::infinity());
  r.update(0.5, true);
  EXPECT_NEAR(r.update(0.502, true), 2.0, 1e-12);
  r.update(0.502, false);
  EXPECT_NEAR(r.update(0.508, true), 3.0, 1e-12);  // 6 mrad over two periods
}

TEST(SampledRate, BeforeItsFirstNewSampleItIsZeroAndResetStartsAfresh) {
  SampledRate r(kTs, 40.0);
  EXPECT_EQ(r.update(3.0, false), 0.0);
  EXPECT_EQ(r.update(3.0, true), 0.0);  // the first new sample only starts the difference
  EXPECT_GT(r.update(3.001, true), 0.0);
  r.reset();
  EXPECT_EQ(r.rate(), 0.0);
  EXPECT_EQ(r.update(7.0, true), 0.0);  // no difference across the reset
}

TEST(SampledRate, RejectsANonPositiveSampleTimeOrCutOff) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(SampledRate(0.0, 40.0), std::invalid_argument);
  EXPECT_THROW(SampledRate(kTs, 0.0), std::invalid_argument);
  EXPECT_THROW(SampledRate(kTs, -1.0), std::invalid_argument);
  EXPECT_THROW(SampledRate(nan, 40.0), std::invalid_argument);
  EXPECT_THROW(SampledRate(kTs, nan), std::invalid_argument);
}

TEST(SrparEstimator, TheAnkleVelocityWaitsForBothSensorsAndTheForceRateForThePotentiometer) {
  const SrparPlatform p =
      config::load_srpar_platform(std::string(SEACTL_CONFIG_DIR) + "/srpar/platform.yaml");
  SrparEstimator clean(p, 40.0), lossy(p, 40.0);
  // The motor turns at 60 rad/s and the spring deflects at 2 mm/s: the ankle and the force move.
  const auto motor = [](int k) { return 60.0 * k * kTs; };
  const auto deflection = [](int k) { return 2e-3 * k * kTs; };
  int last_motor = 0, last_pot = 0;
  for (int k = 0; k < 800; ++k) {
    const bool motor_new = k % 11 != 5, pot_new = k % 13 != 8;
    if (motor_new) last_motor = k;
    if (pot_new) last_pot = k;
    const SrparEstimate held_before = lossy.last();
    const SrparEstimate& c = clean.update(motor(k), deflection(k));
    const SrparEstimate& l =
        lossy.update(motor(last_motor), deflection(last_pot), motor_new, pot_new);
    if (k < 200) continue;  // the filters' start-up
    if (pot_new) {
      EXPECT_NEAR(l.spring_force_rate, c.spring_force_rate, 1e-6 * std::abs(c.spring_force_rate));
    } else {
      EXPECT_EQ(l.spring_force_rate, held_before.spring_force_rate) << "cycle " << k;
    }
    if (motor_new && pot_new) {
      EXPECT_NEAR(l.ankle_velocity, c.ankle_velocity, 1e-6 * std::abs(c.ankle_velocity));
    } else {
      EXPECT_EQ(l.ankle_velocity, held_before.ankle_velocity) << "cycle " << k;
    }
  }
}

TEST(RotaryJointEstimator, EachEncodersVelocityHoldsOverItsOwnRepeats) {
  RotaryJoint j;
  j.sample_time = kTs;
  j.spring_stiffness = 100.0;
  RotaryJointEstimator clean(j, 40.0), lossy(j, 40.0);
  int last_q = 0;
  for (int k = 0; k < 600; ++k) {
    const bool link_new = !repeated(k);
    if (link_new) last_q = k;
    const double held = lossy.last().link_velocity;
    const RotaryJointEstimate& c = clean.update(1.1 * k * kTs, 1.0 * k * kTs);
    const RotaryJointEstimate& l = lossy.update(1.1 * k * kTs, 1.0 * last_q * kTs, true, link_new);
    EXPECT_EQ(l.motor_velocity, c.motor_velocity);  // the motor encoder lost nothing
    if (k < 200) continue;
    if (link_new) {
      EXPECT_NEAR(l.link_velocity, c.link_velocity, 1e-9);
    } else {
      EXPECT_EQ(l.link_velocity, held);
    }
  }
}

// Issue 24: the geometry of the estimate, on numbers worked by hand (the platform's J = 0.03
// m/rad, K_s = 320 kN/m): with the nut held at zero a spring deflection of +1 mm puts the
// ankle at -1 mm / J = -33.3 mrad (the deflection is nut minus load side), and 100 rad of motor
// with no deflection put it at nut / J; the force is K_s times the deflection, either sign.
TEST(SrparEstimator, TheAnkleIsTheNutLessTheSpringsDeflectionOverTheJacobian) {
  const SrparPlatform p =
      config::load_srpar_platform(std::string(SEACTL_CONFIG_DIR) + "/srpar/platform.yaml");
  const SrparEstimator est(p, 40.0);
  const double nut_per_rad = 1.0 / p.motor_to_nut();
  for (const double deflection : {1e-3, -1e-3}) {
    const SrparEstimate e = est.estimate(0.0, deflection);
    EXPECT_NEAR(e.ankle_angle, -deflection / 0.03, 1e-12) << deflection;
    EXPECT_NEAR(e.spring_force, 320.0 * deflection * 1000.0, 1e-9) << deflection;
  }
  const SrparEstimate moved = est.estimate(100.0, 0.0);
  EXPECT_NEAR(moved.nut_position, 100.0 * nut_per_rad, 1e-15);
  EXPECT_NEAR(moved.ankle_angle, 100.0 * nut_per_rad / 0.03, 1e-12);
  const SrparEstimate both = est.estimate(100.0, 2e-4);
  EXPECT_NEAR(both.ankle_angle, (100.0 * nut_per_rad - 2e-4) / 0.03, 1e-12);
}

}  // namespace
}  // namespace seactl
