// The simulated FourByThree joint against Eq. 2 of Ghidini et al. and against the physics of
// its two model mismatches, Coulomb friction and backlash.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/LU>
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

/// Eq. 1 of Ghidini et al. written from Newton's laws for the two bodies, without Eq. 2 (an
/// independent derivation to check the transfer function against). State [th_m, w_m, th_l, w_l]:
///   J_m dw_m = tau - f_m w_m - k (th_m - th_l) - h (w_m - w_l)
///   J_l dw_l =            k (th_m - th_l) + h (w_m - w_l)
/// Its motor velocity per torque, at s = j w, by a complex solve of (sI - A) x = B.
std::complex<double> newton_velocity_response(const RotaryJoint& jt, double jl, double w) {
  const double jm = jt.motor_inertia, fm = jt.motor_viscous, k = jt.spring_stiffness,
               h = jt.spring_damping;
  Eigen::Matrix4d a;
  a << 0, 1, 0, 0,                              //
      -k / jm, -(fm + h) / jm, k / jm, h / jm,  //
      0, 0, 0, 1,                               //
      k / jl, h / jl, -k / jl, -h / jl;
  const Eigen::Vector4cd b(0.0, 1.0 / jm, 0.0, 0.0);
  const Eigen::Matrix4cd m =
      std::complex<double>(0.0, w) * Eigen::Matrix4cd::Identity() - a.cast<std::complex<double>>();
  return m.partialPivLu().solve(b)(1);
}

/// Its sampled-data response (ZOH in, sampled out) by the aliasing sum
/// (1/T) sum_k G(j w_k) H0(j w_k), with the tail beyond |k| = terms added in closed form: for a
/// relative degree 1, G(j w_k) -> 1 / (J_m j w_k), and the tail of G H0 sums to that of
/// (1 - e^{-j w T}) / (J_m (j w_k)^2) = -(1 - e^{-j w T}) / (J_m w_k^2).
std::complex<double> newton_sampled_response(const RotaryJoint& jt, double jl, double w, double ts,
                                             int terms) {
  const std::complex<double> h0num = 1.0 - std::exp(std::complex<double>(0.0, -w * ts));
  std::complex<double> sum = 0.0;
  for (int k = -terms; k <= terms; ++k) {
    const double wk = w + 2.0 * kPi * k / ts;
    sum += newton_velocity_response(jt, jl, wk) * h0num / std::complex<double>(0.0, wk);
  }
  double tail = 0.0;  // sum over |k| > terms of 1 / w_k^2, by pairs, to 1e-16
  for (int k = terms + 1; k < 40 * terms; ++k) {
    const double wp = w + 2.0 * kPi * k / ts, wm = w - 2.0 * kPi * k / ts;
    tail += 1.0 / (wp * wp) + 1.0 / (wm * wm);
  }
  const double step = 2.0 * kPi / ts;  // and the rest beyond 40 terms as an integral
  tail += 2.0 / (step * step * (40.0 * terms - 0.5));
  sum += -h0num * tail / jt.motor_inertia;
  return sum / ts;
}

TEST(RotaryJoint, Eq2MatchesNewtonsLaws) {
  // Eq. 2 against the two bodies written separately: the same function of s, to rounding
  // (1e-12 relative from 0.01 Hz to the 500 Hz Nyquist frequency).
  Joint j;
  const TransferFunction p = rotary_motor_velocity_per_torque(j.linear());
  double worst = 0.0;
  for (double f = 0.01; f <= 500.0; f *= 1.2) {
    const double w = 2.0 * kPi * f;
    const std::complex<double> ref = newton_velocity_response(j.joint(), j.jl(), w);
    worst = std::max(worst, std::abs(p.eval({0.0, w}) - ref) / std::abs(ref));
  }
  std::printf("[ measured ] rotary joint: Eq. 2 vs Newton's laws, worst %.3g\n", worst);
  EXPECT_LT(worst, 1e-12);
}

TEST(RotaryJoint, FrequencyResponseMatchesEq2ToTheReadmeFigure) {
  Joint j;
  RotaryJointPlant plant(j.joint(), j.jl(), 10, false, false);
  const TransferFunction p = rotary_motor_velocity_per_torque(j.linear());
  const double settle = settle_time(p);
  const double ts = plant.sample_time();
  double worst = 0.0, worst_newton = 0.0;
  for (double f : {0.1, 0.5, 1.0, 2.0, 4.0, 5.0, 5.5, 6.0, 7.0, 8.0, 10.0, 20.0, 50.0, 100.0}) {
    const double w = 2.0 * kPi * f;
    // Eq. 2 sampled exactly (partial fractions: the aliasing sum of a relative degree 1
    // converges only as 1/terms, 5e-6 at 4000 terms), and Newton's laws sampled by the
    // aliasing sum with its tail in closed form.
    const auto expected = p.zoh_response_by_residues(w, ts);
    const auto newton = newton_sampled_response(j.joint(), j.jl(), w, ts, 4000);
    const auto measured = measure_velocity_response(plant, f, 1.0, settle, 10.0);
    const double err = std::abs(measured - expected) / std::abs(expected);
    const double err_newton = std::abs(measured - newton) / std::abs(newton);
    // The README's figure (errata, rotary joint: "its response matches Eq. 2 to 7e-9"; worst
    // measured 6.9e-9; the 5e-6 printed before was the truncation of the aliasing sum the
    // reference used, not the simulator). Asserted 1e-8.
    EXPECT_LT(err, 1e-8) << f << " Hz";
    EXPECT_LT(err_newton, 1e-8) << f << " Hz vs Newton's laws";
    worst = std::max(worst, err);
    worst_newton = std::max(worst_newton, err_newton);
  }
  std::printf(
      "[ measured ] rotary joint: worst complex FRF error vs Eq. 2 %.3g, vs Newton's "
      "laws %.3g\n",
      worst, worst_newton);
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

// A weight hung on the link (a constant torque from outside): at rest under it the spring
// carries it beyond the gap, and a motor holding the spring's torque keeps the joint at rest.
// The simulator starts a run whose external torque is on from t = 0 so (the link does not fall
// through the gap and strike the spring), either way round.
TEST(RotaryJoint, AtRestUnderAWeightTheSpringCarriesIt) {
  Joint j;
  const double half = 0.5 * j.joint().backlash, k = j.joint().spring_stiffness;
  RotaryJointPlant plant(j.joint(), j.jl(), 10, true, true);
  plant.rest_under(5.0);
  EXPECT_NEAR(plant.link_angle() - plant.motor_angle(), 5.0 / k + half, 1e-15);
  EXPECT_NEAR(plant.spring_torque(), 5.0, 1e-12);
  for (int n = 0; n < 1000; ++n) plant.step(-5.0, 5.0);
  EXPECT_NEAR(plant.link_angle(), 0.0, 1e-12);
  EXPECT_NEAR(plant.motor_velocity(), 0.0, 1e-12);
  for (const double tau : {5.0, -5.0}) {
    config::RunConfig rc = test::rotary_default();
    rc.sim.disturbance_torque.type = SignalProfile::Type::kConstant;
    rc.sim.disturbance_torque.offset = tau;
    const RotarySimBackend hw(*rc.rotary, rc.sim);
    EXPECT_NEAR(hw.plant().spring_torque(), tau, 1e-12) << tau;
    EXPECT_EQ(hw.plant().link_angle(), 0.0) << tau;
  }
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
