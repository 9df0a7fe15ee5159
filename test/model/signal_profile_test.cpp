#include "seactl/model/signal_profile.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace seactl {
namespace {

SignalProfile sine(double amplitude, double frequency, double offset, double phase) {
  SignalProfile s;
  s.type = SignalProfile::Type::kSine;
  s.amplitude = amplitude;
  s.frequency = frequency;
  s.offset = offset;
  s.phase = phase;
  return s;
}

SignalProfile three_steps(std::array<double, 3> times, std::array<double, 3> values) {
  SignalProfile s;
  s.type = SignalProfile::Type::kSteps;
  s.num_steps = 3;
  std::copy(times.begin(), times.end(), s.step_times.begin());
  std::copy(values.begin(), values.end(), s.step_values.begin());
  return s;
}

TEST(SignalProfile, SineStepsAndChirp) {
  const SignalProfile s = sine(2.0, 0.5, 1.0, 0.0);
  EXPECT_NEAR(s.value_at(0.5), 1.0 + 2.0, 1e-12);  // quarter period

  const SignalProfile st = three_steps({0.0, 2.0, 5.0}, {100.0, 0.0, -100.0});
  EXPECT_EQ(st.value_at(1.999), 100.0);
  EXPECT_EQ(st.value_at(2.0), 0.0);
  EXPECT_EQ(st.value_at(7.0), -100.0);

  // A chirp's phase derivative is its instantaneous frequency: check by finite differences.
  SignalProfile c;
  c.type = SignalProfile::Type::kChirp;
  c.amplitude = 1.0;
  c.f_start = 0.0;
  c.f_end = 8.0;
  c.sweep_time = 8.0;
  // At t = 4 s the frequency is 4 Hz: zero crossings 1/8 s apart around there.
  const double t0 = 4.0;  // phase 2 pi * (0.5 * 1 * 16) = 16 pi: a zero crossing
  EXPECT_NEAR(c.value_at(t0), 0.0, 1e-9);
  EXPECT_GT(std::abs(c.value_at(t0 + 1.0 / 16.0)), 0.99);  // quarter period at 4 Hz later
}

TEST(SignalProfile, ChirpEndsAfterItsSweepWhenAsked) {
  SignalProfile c;
  c.type = SignalProfile::Type::kChirp;
  c.amplitude = 100.0;
  c.offset = 1.0;
  c.f_end = 8.0;
  c.sweep_time = 4.0;
  const double held = c.value_at(4.01);  // 8 Hz held: 100 sin(2 pi 8 * 0.01) off the offset
  EXPECT_NEAR(held, 1.0 + 100.0 * std::sin(2.0 * std::numbers::pi * 8.0 * 0.01), 1e-9);
  c.end_after_sweep = true;
  EXPECT_EQ(c.value_at(4.01), 1.0);
  EXPECT_EQ(c.derivative_at(4.01), 0.0);
  // Up to the end of the sweep nothing changes.
  EXPECT_NEAR(c.value_at(3.9), 1.0 + 100.0 * std::sin(std::numbers::pi * 8.0 / 4.0 * 3.9 * 3.9),
              1e-9);
}

TEST(SignalProfile, MaxRateBoundsTheDerivativeSeenThroughTheLag) {
  // A sine: A 2 pi f, checked against the largest finite difference over a period.
  const SignalProfile s = sine(2.0, 0.08, 0.0, 0.3);
  double largest = 0.0;
  for (int k = 0; k < 12500; ++k) {
    const double t = k * 1e-3;
    largest = std::max(largest, std::abs(s.value_at(t + 1e-3) - s.value_at(t)) / 1e-3);
  }
  EXPECT_NEAR(s.max_rate(0.05), 2.0 * 2.0 * std::numbers::pi * 0.08, 1e-12);
  EXPECT_NEAR(largest, s.max_rate(0.05), 1e-6);
  // Steps: the largest jump (from 0 before the first, here 3 N m down from 2 to -1) over the
  // lag; without a lag, unbounded.
  const SignalProfile st = three_steps({1.0, 2.0, 3.0}, {2.0, -1.0, 0.5});
  EXPECT_NEAR(st.max_rate(0.05), 3.0 / 0.05, 1e-12);
  EXPECT_TRUE(std::isinf(st.max_rate(0.0)));
  SignalProfile c;
  c.type = SignalProfile::Type::kConstant;
  c.offset = 5.0;
  EXPECT_EQ(c.max_rate(0.0), 0.0);
  EXPECT_EQ(SignalProfile{}.max_rate(0.0), 0.0);
}

// Issue 24 (one-sided checks): the largest magnitude of a profile on the negative side as on
// the positive one; the patient file's +-150 N m check and the prescriptions rest on it.
TEST(SignalProfile, MaxAbsIsTheLargestMagnitudeOfEitherSign) {
  SignalProfile c;
  c.type = SignalProfile::Type::kConstant;
  for (const double v : {3.0, -3.0}) {
    c.offset = v;
    EXPECT_EQ(c.max_abs(), 3.0) << v;
  }
  // A sine's offset of either sign adds to its amplitude.
  EXPECT_EQ(sine(1.0, 0.5, -2.0, 0.0).max_abs(), 3.0);
  EXPECT_EQ(sine(1.0, 0.5, 2.0, 0.0).max_abs(), 3.0);
  SignalProfile st;
  st.type = SignalProfile::Type::kSteps;
  st.num_steps = 3;
  st.step_times = {0.0, 1.0, 2.0};
  st.step_values = {2.0, -5.0, 1.0};
  EXPECT_EQ(st.max_abs(), 5.0);
}

// Issue 21 item 5: a blended step is continuous in value and rate, monotone, reaches its value
// at t_i + T, its derivative is that of its value (checked by central differences to the
// truncation error of a 1 us difference of a quintic), and its peak rate is 1.875 h / T.
TEST(SignalProfile, BlendedStepsAreSmoothAndTheirRateIsTheValuesDerivative) {
  SignalProfile st = three_steps({1.0, 3.0, 5.0}, {100.0, 0.0, -100.0});
  st.transition_time = 0.05;
  EXPECT_EQ(st.value_at(0.999), 0.0);
  EXPECT_EQ(st.value_at(1.0), 0.0);             // the blend starts at the step time
  EXPECT_NEAR(st.value_at(1.025), 50.0, 1e-9);  // half way at T / 2 (odd symmetry)
  EXPECT_NEAR(st.value_at(1.05), 100.0, 1e-9);  // there at T
  EXPECT_NEAR(st.value_at(3.05), 0.0, 1e-9);
  EXPECT_NEAR(st.value_at(7.0), -100.0, 1e-9);
  EXPECT_NEAR(st.derivative_at(1.025), 1.875 * 100.0 / 0.05, 1e-6);
  EXPECT_NEAR(st.derivative_at(5.025), -1.875 * 100.0 / 0.05, 1e-6);
  EXPECT_DOUBLE_EQ(st.max_rate(0.0), 1.875 * 100.0 / 0.05);
  double previous = st.value_at(0.99), peak = 0.0;
  for (double t = 0.99; t < 1.07; t += 1e-4) {
    const double h = 1e-6;
    const double fd = (st.value_at(t + h) - st.value_at(t - h)) / (2.0 * h);
    EXPECT_NEAR(st.derivative_at(t), fd, 1e-3) << t;
    EXPECT_GE(st.value_at(t), previous - 1e-12) << "not monotone at " << t;
    EXPECT_LE(st.value_at(t), 100.0 + 1e-12) << "overshoots at " << t;
    previous = st.value_at(t);
    peak = std::max(peak, std::abs(st.derivative_at(t)));
  }
  EXPECT_LE(peak, st.max_rate(0.0) * (1.0 + 1e-12));
  EXPECT_GT(peak, 0.999 * st.max_rate(0.0));
}

// Steps closer than T overlap: their changes add, the value stays within the hull of 0 and the
// step values, and max_rate bounds the summed rate.
TEST(SignalProfile, OverlappingBlendsAddAndStayWithinTheStepValues) {
  SignalProfile st = three_steps({0.0, 0.02, 0.04}, {50.0, -80.0, 30.0});
  st.transition_time = 0.05;
  double peak = 0.0;
  for (double t = 0.0; t < 0.2; t += 1e-4) {
    EXPECT_GE(st.value_at(t), -80.0 - 1e-9) << t;
    EXPECT_LE(st.value_at(t), 50.0 + 1e-9) << t;
    peak = std::max(peak, std::abs(st.derivative_at(t)));
  }
  EXPECT_NEAR(st.value_at(0.2), 30.0, 1e-9);
  EXPECT_LE(peak, st.max_rate(0.0));
  EXPECT_DOUBLE_EQ(st.max_rate(0.0), 1.875 * (50.0 + 130.0 + 110.0) / 0.05);
}

// The chirp experiments' taper (SignalProfile::taper_time): the sweep ends with neither its value
// nor its rate stepping, the derivative is the value's (central differences), and max_rate
// bounds it.
TEST(SignalProfile, ATaperedChirpEndsWithoutAStepInValueOrRate) {
  SignalProfile c;
  c.type = SignalProfile::Type::kChirp;
  c.amplitude = 5.0;
  c.f_end = 40.0;
  c.sweep_time = 4.0;
  c.end_after_sweep = true;
  c.taper_time = 2.0 / c.f_end;
  double peak = 0.0;
  for (double t = 3.8; t < 4.1; t += 1e-4) {
    const double h = 1e-7;
    const double fd = (c.value_at(t + h) - c.value_at(t - h)) / (2.0 * h);
    if (std::abs(t - c.sweep_time) > 2e-7) {
      EXPECT_NEAR(c.derivative_at(t), fd, 1e-3 * 1257.0) << t;  // 1257 N/s: A 2 pi f_end
    }
    peak = std::max(peak, std::abs(c.derivative_at(t)));
  }
  EXPECT_NEAR(c.value_at(c.sweep_time - 1e-9), 0.0, 1e-6);
  EXPECT_NEAR(c.derivative_at(c.sweep_time - 1e-9), 0.0, 1e-3);
  EXPECT_EQ(c.derivative_at(c.sweep_time + 1e-6), 0.0);
  EXPECT_LE(peak, c.max_rate(0.0));
  // Before the taper nothing changes.
  SignalProfile plain = c;
  plain.taper_time = 0.0;
  EXPECT_EQ(c.value_at(3.9), plain.value_at(3.9));
}

}  // namespace
}  // namespace seactl
