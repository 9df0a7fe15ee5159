// The simulated FourByThree joint against Eq. 2 of Ghidini et al. and against the physics of
// its two model mismatches, Coulomb friction and backlash.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "rig_fixtures.h"
#include "seactl/hal/sim/rotary_joint_plant.h"
#include "seactl/hal/sim/rotary_sim_backend.h"
#include "seactl/model/rotary_joint_transfer_function.h"

namespace seactl::hal::sim {
namespace {

constexpr double kPi = std::numbers::pi;

struct Joint {
  config::RunConfig rc = test::rotary_default();
  const RotaryJoint& joint() const { return rc.rotary->joint; }
  double jl() const { return rc.rotary->link_inertia; }
  RotaryJointLinearModel linear() const {
    return {joint().motor_inertia, jl(), joint().motor_viscous, joint().spring_stiffness,
            joint().spring_damping};
  }
};

/// Motor-velocity response to a sampled torque sinusoid, over a window of whole periods.
std::complex<double> measure_velocity_response(RotaryJointPlant& plant, double f, double amp,
                                               double settle, double window_s) {
  plant.reset();
  const double ts = plant.sample_time();
  const double w = 2.0 * kPi * f;
  const int n_settle = static_cast<int>(std::ceil(settle / ts));
  const int window = static_cast<int>(std::llround(window_s / ts));
  std::complex<double> y = 0.0, u = 0.0;
  for (int k = 0; k < n_settle + window; ++k) {
    const double tau = amp * std::sin(w * k * ts);
    if (k >= n_settle) {
      const auto e = std::exp(std::complex<double>(0.0, -w * k * ts));
      y += plant.motor_velocity() * e;
      u += tau * e;
    }
    plant.step(tau, 0.0);
  }
  return y / u;
}

double settle_time(const TransferFunction& tf) {
  double slowest = 1e300;
  for (auto p : poly_roots(tf.den)) slowest = std::min(slowest, -p.real());
  return 15.0 / slowest;
}

TEST(RotaryJoint, FrequencyResponseMatchesEq2Within1Percent) {
  Joint j;
  RotaryJointPlant plant(j.joint(), j.jl(), 10, false, false);
  const TransferFunction p = rotary_motor_velocity_per_torque(j.linear());
  const double settle = settle_time(p);
  double worst = 0.0;
  for (double f : {0.1, 0.5, 1.0, 2.0, 4.0, 5.0, 5.5, 6.0, 7.0, 8.0, 10.0, 20.0, 50.0, 100.0}) {
    const double w = 2.0 * kPi * f;
    const auto expected = p.sampled_zoh_response(w, plant.sample_time(), 4000);
    const auto measured = measure_velocity_response(plant, f, 1.0, settle, 10.0);
    const double err = std::abs(measured - expected) / std::abs(expected);
    EXPECT_LT(err, 0.01) << f << " Hz";
    worst = std::max(worst, err);
  }
  std::printf("[ measured ] rotary joint: worst complex FRF error vs Eq. 2 %.3g\n", worst);
}

TEST(RotaryJoint, ResonanceAndAntiresonanceWhereEq2PutsThem) {
  // Search the simulated |theta'/tau| on a 0.05 Hz grid for its dip and peak, and compare with
  // the extrema of |Eq. 2| itself (damped) and with the undamped sqrt(k/J_l) and
  // sqrt(k (J_l + J_m)/(J_l J_m)).
  Joint j;
  RotaryJointPlant plant(j.joint(), j.jl(), 10, false, false);
  const RotaryJointLinearModel m = j.linear();
  const TransferFunction p = rotary_motor_velocity_per_torque(m);
  const double settle = settle_time(p);
  const double ts = plant.sample_time();
  auto extremum = [&](double f0, double f1, bool peak, auto magnitude) {
    double best_f = f0, best = peak ? -1.0 : 1e300;
    for (double f = f0; f <= f1 + 1e-9; f += 0.05) {
      const double v = magnitude(f);
      if (peak ? v > best : v < best) {
        best = v;
        best_f = f;
      }
    }
    return best_f;
  };
  const auto analytic = [&](double f) {
    return std::abs(p.sampled_zoh_response(2.0 * kPi * f, ts, 4000));
  };
  const auto simulated = [&](double f) {
    return std::abs(measure_velocity_response(plant, f, 1.0, settle, 20.0));
  };
  const double fa_undamped = rotary_antiresonance(m) / (2.0 * kPi);
  const double fr_undamped = rotary_resonance(m) / (2.0 * kPi);
  const double fa_eq2 = extremum(fa_undamped - 1.0, fa_undamped + 1.0, false, analytic);
  const double fr_eq2 = extremum(fr_undamped - 1.0, fr_undamped + 1.0, true, analytic);
  const double fa_sim = extremum(fa_undamped - 1.0, fa_undamped + 1.0, false, simulated);
  const double fr_sim = extremum(fr_undamped - 1.0, fr_undamped + 1.0, true, simulated);
  std::printf(
      "[ measured ] J_l = %.3f: antiresonance sim %.2f Hz, Eq. 2 %.2f Hz, undamped %.3f Hz; "
      "resonance sim %.2f Hz, Eq. 2 %.2f Hz, undamped %.3f Hz\n",
      j.jl(), fa_sim, fa_eq2, fa_undamped, fr_sim, fr_eq2, fr_undamped);
  EXPECT_NEAR(fa_sim, fa_eq2, 0.051);
  EXPECT_NEAR(fr_sim, fr_eq2, 0.051);
  // The damping of Table 10 (h^ = 0.31, f_m^ = 0.27) is not light: it moves the resonance peak
  // of |Eq. 2| some 10 % above the undamped value, so only the ordering is asserted here.
  EXPECT_LT(fa_eq2, fr_eq2);
  EXPECT_LT(fa_undamped, fr_undamped);
}

TEST(RotaryJoint, CoulombFrictionHoldsBelowAndSlipsAbove) {
  Joint j;
  RotaryJointPlant plant(j.joint(), j.jl(), 10, true, false);
  const double cm = j.joint().motor_coulomb;
  for (int k = 0; k < 2000; ++k) plant.step(0.9 * cm, 0.0);
  EXPECT_EQ(plant.motor_angle(), 0.0);
  EXPECT_TRUE(plant.motor_stuck());
  // Above C_m the whole joint accelerates to (tau - C_m)/f_m, the terminal speed where viscous
  // friction takes what Coulomb friction leaves (time constant (J_m + J_l)/f_m = 0.23 s).
  plant.reset();
  const double tau = cm + 0.7;
  for (int k = 0; k < 5000; ++k) plant.step(tau, 0.0);
  EXPECT_NEAR(plant.motor_velocity(), (tau - cm) / j.joint().motor_viscous,
              1e-3 * (tau - cm) / j.joint().motor_viscous);
  EXPECT_NEAR(plant.link_velocity(), plant.motor_velocity(), 1e-6);
}

TEST(RotaryJoint, MotorStopsWhenDrivenBackAndForthBelowBreakaway) {
  // Stick-slip: released from a spin with no torque, friction stops the motor and keeps it stopped.
  Joint j;
  RotaryJointPlant plant(j.joint(), j.jl(), 10, true, false);
  RotaryJointPlant::State x;
  x << 0.0, 0.5, 0.0, 0.5;
  plant.set_state(x);
  for (int k = 0; k < 3000; ++k) plant.step(0.0, 0.0);
  EXPECT_EQ(plant.motor_velocity(), 0.0);
  const double held = plant.motor_angle();
  for (int k = 0; k < 1000; ++k) plant.step(0.0, 0.0);
  EXPECT_EQ(plant.motor_angle(), held);
}

TEST(RotaryJoint, BacklashTransmitsNothingInsideTheGap) {
  Joint j;
  const double half = 0.5 * j.joint().backlash;
  RotaryJointPlant plant(j.joint(), j.jl(), 10, false, true);
  RotaryJointPlant::State x;
  x << 0.99 * half, 0.0, 0.0, 0.0;
  plant.set_state(x);
  EXPECT_EQ(plant.spring_torque(), 0.0);
  x << half + 0.001, 0.0, 0.0, 0.0;  // motor ahead of the link by 1 mrad past the gap
  plant.set_state(x);
  EXPECT_NEAR(plant.spring_torque(), -j.joint().spring_stiffness * 0.001, 1e-12);
  // A small motor oscillation that stays inside the gap leaves the link exactly at rest.
  plant.reset();
  for (int k = 0; k < 3000; ++k) {
    plant.step(0.3 * std::sin(2.0 * kPi * 2.0 * k * 1e-3), 0.0);
    ASSERT_LT(std::abs(plant.motor_angle()), half);
  }
  EXPECT_EQ(plant.link_angle(), 0.0);
  EXPECT_EQ(plant.link_velocity(), 0.0);
}

TEST(RotaryJoint, UndampedJointConservesEnergy) {
  Joint j;
  RotaryJoint jj = j.joint();
  jj.motor_viscous = 0.0;
  jj.spring_damping = 0.0;
  RotaryJointPlant plant(jj, j.jl(), 10, false, false);
  RotaryJointPlant::State x;
  x << 0.0, 0.0, 0.05, 0.0;
  plant.set_state(x);
  const double e0 = plant.mechanical_energy();
  for (int k = 0; k < 10000; ++k) plant.step(0.0, 0.0);
  // RK4 at h = 0.1 ms on a 45 rad/s oscillator: energy drift of order (w h)^5 per step.
  EXPECT_NEAR(plant.mechanical_energy(), e0, 1e-9 * e0);
}

TEST(RotaryJoint, PayloadMountedKeepsTheLinksAngularMomentum) {
  Joint j;
  RotaryJointPlant plant(j.joint(), 0.74, 10, false, false);
  RotaryJointPlant::State x;
  x << 0.3, 1.0, 0.3, 1.0;
  plant.set_state(x);
  plant.set_link_inertia(0.924);  // the 2 kg disk of Table 11
  EXPECT_DOUBLE_EQ(plant.link_inertia(), 0.924);
  EXPECT_NEAR(0.924 * plant.link_velocity(), 0.74 * 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(plant.motor_velocity(), 1.0);  // the motor side is not touched
  EXPECT_THROW(plant.set_link_inertia(0.0), std::invalid_argument);
}

TEST(RotarySim, AnnouncedPayloadChangeIsMountedOnTime) {
  // The default run announces the 2 kg disk at 3 s: the simulated plant takes it in that cycle.
  config::RunConfig rc = test::rotary_default();
  ASSERT_EQ(rc.rotary->payload_changes.size(), 1u);
  RotarySimBackend hw(*rc.rotary, rc.sim);
  const auto at = static_cast<std::uint64_t>(
      std::llround(rc.rotary->payload_changes[0].time / rc.sample_time()));
  while (hw.sample() < at) {
    EXPECT_DOUBLE_EQ(hw.plant().link_inertia(), 0.740);
    hw.sync();
  }
  hw.sync();
  EXPECT_DOUBLE_EQ(hw.plant().link_inertia(), 0.650 + 0.274);
}

TEST(RotarySim, TorqueDriveLimitAndEncoders) {
  Joint j;
  RotarySimBackend hw(*j.rc.rotary, j.rc.sim);
  ASSERT_EQ(hw.configure_all(), HalStatus::kOk);
  ASSERT_EQ(hw.activate_all(), HalStatus::kOk);
  ASSERT_EQ(hw.drive().enable(), HalStatus::kOk);
  EXPECT_EQ(hw.drive().mode(), DriveMode::kTorque);
  ASSERT_EQ(hw.drive().write({1000.0}), HalStatus::kOk);
  DriveStatus s;
  hw.drive().read(s);
  EXPECT_TRUE(s.command_limited);
  for (int k = 0; k < 100; ++k) {
    hw.drive().write({5.0});
    hw.sync();
    EncoderSample m, l;
    ASSERT_EQ(hw.motor_encoder().read(m), HalStatus::kOk);
    ASSERT_EQ(hw.link_encoder()->read(l), HalStatus::kOk);
    EXPECT_LT(std::abs(m.angle - hw.plant().motor_angle()), hw.motor_encoder().radians_per_count());
    EXPECT_LT(std::abs(l.angle - hw.plant().link_angle()), hw.link_encoder()->radians_per_count());
  }
}

}  // namespace
}  // namespace seactl::hal::sim
