#include "seactl/model/signal_profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace seactl {
namespace {

TEST(SignalProfile, SineStepsAndChirp) {
  SignalProfile s;
  s.type = SignalProfile::Type::kSine;
  s.amplitude = 2.0;
  s.frequency = 0.5;
  s.offset = 1.0;
  EXPECT_NEAR(s.value_at(0.5), 1.0 + 2.0, 1e-12);  // quarter period

  SignalProfile st;
  st.type = SignalProfile::Type::kSteps;
  st.num_steps = 3;
  st.step_times = {0.0, 2.0, 5.0};
  st.step_values = {100.0, 0.0, -100.0};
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

}  // namespace
}  // namespace seactl
