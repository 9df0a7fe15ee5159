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

}  // namespace
}  // namespace seactl
