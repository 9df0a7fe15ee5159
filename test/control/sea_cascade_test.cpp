// The PD-PI cascade (Fig. 2 of Ghidini et al.) as a law: saturation, anti-windup, and a gain
// change that does not step the torque; and the rotary joint's controller rescheduling at a
// payload change.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "seactl/control/rotary_joint_controller.h"
#include "seactl/control/sea_cascade_law.h"
#include "seactl/model/minimum_jerk_move.h"
#include "seactl/model/trapezoid_trajectory.h"

namespace seactl {
namespace {

constexpr double kJm = 0.883024, kK = 735.343764, kH = 7.8928, kFm = 6.966257;

CascadeGains gains_for(double jl) {
  CascadeGains g;
  EXPECT_EQ(tune_cascade({kJm, jl, kFm, kK, kH}, 3, g), TuningStatus::kOk);
  return g;
}

SeaCascadeParams law_params() { return {1e-3, 40.0, 0.05}; }

TEST(SeaCascadeLaw, ProportionalPathsByHand) {
  const CascadeGains g = gains_for(0.74);
  SeaCascadeLaw law(law_params(), g);
  // First sample: no derivative kick, integrator empty: tau = K_p,v (K_p,p e_q + ff - w).
  const SeaCascadeOutput& u = law.step({0.01, 0.2, 0.0, 0.05});
  EXPECT_NEAR(u.velocity_setpoint, g.kp_p * 0.01 + 0.2, 1e-12);
  EXPECT_NEAR(u.torque, g.kp_v * (g.kp_p * 0.01 + 0.2 - 0.05), 1e-12);
  // Second sample with e_q up by 1e-3: the derivative filter's first step K_d de / (T_f + T_s).
  const SeaCascadeOutput& v = law.step({0.011, 0.2, 0.0, 0.05});
  EXPECT_NEAR(v.velocity_setpoint - (g.kp_p * 0.011 + 0.2), g.kd_p * 1e-3 / (g.tf_p + 1e-3), 1e-12);
}

TEST(SeaCascadeLaw, SaturatesAtMaxTorqueWithoutWindingUp) {
  SeaCascadeLaw law(law_params(), gains_for(0.74));
  // A huge velocity error held 2 s: the torque stays at the limit, the integrator never takes
  // more than the limit on its own, and once the error reverses the torque leaves the limit at
  // once (a wound-up integrator would hold it there for seconds).
  for (int k = 0; k < 2000; ++k) {
    const SeaCascadeOutput& u = law.step({0.0, 5.0, 0.0, 0.0});
    ASSERT_LE(std::abs(u.torque), 40.0);
    EXPECT_TRUE(u.saturated);
  }
  EXPECT_LE(std::abs(law.integrator()), 40.0);
  int cycles_at_limit = 0;
  for (int k = 0; k < 100; ++k) {
    if (law.step({0.0, -0.5, 0.0, 0.0}).torque >= 40.0) ++cycles_at_limit;
  }
  EXPECT_EQ(cycles_at_limit, 0);
}

TEST(SeaCascadeLaw, GainChangeIsBumpless) {
  // Identical errors before and after a switch from the 0.5 kg to the 5 kg gains: the torque of
  // the cycle after the switch differs from the one before by the integrator's own increment
  // K_i,v,old T_s e_v only (1e-9 N m: rounding), while a naive switch would step it by
  // (K_p,v,new - K_p,v,old) e_v + K_p,v,new (K_p,p,new - K_p,p,old) e_q, far more.
  const CascadeGains g0 = gains_for(0.74), g1 = gains_for(1.514);
  SeaCascadeLaw law(law_params(), g0);
  const SeaCascadeInput in{0.02, 0.5, 0.0, 0.3};
  double before = 0.0, ev = 0.0;
  for (int k = 0; k < 10; ++k) {
    before = law.step(in).torque;
    ev = law.output().velocity_error;
  }
  ASSERT_LT(std::abs(before), 40.0);
  law.set_gains(g1);
  const double after = law.step(in).torque;
  // The integrator's increment of the cycle before the switch, with the old K_i,v.
  const double own_increment = g0.ki_v * 1e-3 * ev;
  EXPECT_NEAR(after - before, own_increment, 1e-9);
  const double naive_step =
      (g1.kp_v - g0.kp_v) * ev + g1.kp_v * (g1.kp_p - g0.kp_p) * in.position_reference;
  EXPECT_GT(std::abs(naive_step), 10.0 * std::abs(own_increment));
  // The outer loop's transfer offset decays: 1 s later the gains are the new ones alone.
  for (int k = 0; k < 1000; ++k) law.step(in);
  EXPECT_NEAR(law.output().velocity_setpoint, g1.kp_p * 0.02 + 0.5, 1e-8);
}

RotaryJoint joint1() {
  RotaryJoint j;
  j.sample_time = 1e-3;
  j.motor_inertia = kJm;
  j.motor_viscous = kFm;
  j.spring_stiffness = kK;
  j.spring_damping = kH;
  j.max_torque = 40.0;
  return j;
}

RotaryJointControllerParams cascade_params(GainSchedule gains) {
  RotaryJointControllerParams p;
  p.type = ControllerType::kCascade;
  p.velocity_cutoff = 40.0;
  RotaryCascadeParams& c = p.cascade;
  c.velocity_crossover = 3;
  c.gains = gains;
  c.link_inertia = 0.74;
  c.gain_link_inertia = gains == GainSchedule::kScheduled ? 0.74 : 0.65;
  c.payload_schedule[0] = {0.3, 1.514};
  c.num_payload_changes = 1;
  c.trajectory.waypoints = {0.0, 1.0};
  c.trajectory.num_waypoints = 2;
  c.trajectory.max_velocity = 1.0;
  c.trajectory.max_acceleration = 2.0;
  c.law = law_params();
  return p;
}

TEST(RotaryJointCascade, PayloadChangeReschedulesOnTimeAndWithoutATorqueStep) {
  RotaryJointController ctl(joint1(), cascade_params(GainSchedule::kScheduled));
  const CascadeGains g5 = gains_for(1.514);
  // A joint that follows the accelerating reference 2 mrad behind: the errors change smoothly,
  // so the torque's increments do; the switch at 0.3 s (mid-acceleration) must not stand out.
  // (It starts on the reference: 2 mrad off at the first step would be an approach move.)
  TrapezoidTrajectory ref(cascade_params(GainSchedule::kScheduled).cascade.trajectory);
  RigReadings in;
  double prev = 0.0, max_increment_before = 0.0, switch_increment = 0.0;
  for (int k = 0; k < 400; ++k) {
    in.time = k * 1e-3;
    in.motor_angle = in.link_angle = ref.sample(in.time).position - (k > 0 ? 0.002 : 0.0);
    const double tau = ctl.step(in).command;
    ASSERT_FALSE(ctl.output().command_limited);
    const double d = std::abs(tau - prev);
    if (k > 200 && k < 300) max_increment_before = std::max(max_increment_before, d);
    if (k == 300) switch_increment = d;
    prev = tau;
    if (k == 299) {
      EXPECT_EQ(ctl.gain_updates(), 0u);
    }
  }
  EXPECT_EQ(ctl.gain_updates(), 1u);
  EXPECT_DOUBLE_EQ(ctl.gain_link_inertia(), 1.514);
  EXPECT_DOUBLE_EQ(ctl.cascade()->gains().kp_v, g5.kp_v);
  // Bumpless: the increment at the switch within 1.5x the largest of the 100 cycles before it.
  // A naive switch would add (K_p,v,new - K_p,v,old) e_v + K_p,v,new dK_p,p e_q on top.
  EXPECT_GT(max_increment_before, 0.0);
  EXPECT_LE(switch_increment, 1.5 * max_increment_before);
  const CascadeGains g0 = gains_for(0.74);
  const double ev = ctl.cascade()->output().velocity_error;
  const double naive = std::abs((g5.kp_v - g0.kp_v) * ev + g5.kp_v * (g5.kp_p - g0.kp_p) * 0.002);
  EXPECT_GT(naive, 3.0 * max_increment_before);
}

TEST(RotaryJointCascade, FrozenGainsStayAtTheNoPayloadValue) {
  RotaryJointController ctl(joint1(), cascade_params(GainSchedule::kFrozen));
  RigReadings in;
  for (int k = 0; k < 600; ++k) {
    in.time = k * 1e-3;
    ctl.step(in);
  }
  EXPECT_EQ(ctl.gain_updates(), 0u);
  EXPECT_DOUBLE_EQ(ctl.cascade()->gains().kp_v, gains_for(0.65).kp_v);
  // The spring-torque reference follows the true J_l all the same.
  EXPECT_DOUBLE_EQ(ctl.gain_link_inertia(), 0.65);
}

TEST(RotaryJointCascade, AnUpdateOutsideTheBoxKeepsTheGainsInUse) {
  // The loader refuses such a schedule; a controller given one anyway never extrapolates.
  RotaryJointControllerParams p = cascade_params(GainSchedule::kScheduled);
  p.cascade.payload_schedule[0] = {0.3, 2.5 * kJm};
  RotaryJointController ctl(joint1(), p);
  RigReadings in;
  for (int k = 0; k < 400; ++k) {
    in.time = k * 1e-3;
    ctl.step(in);
  }
  EXPECT_EQ(ctl.refused_updates(), 1u);
  EXPECT_EQ(ctl.gain_updates(), 0u);
  EXPECT_EQ(ctl.last_tuning_status(), TuningStatus::kLinkInertiaOutOfBox);
  EXPECT_DOUBLE_EQ(ctl.cascade()->gains().kp_p, gains_for(0.74).kp_p);
}

TEST(RotaryJointCascade, RefusesGainsOutsideTheBox) {
  RotaryJointControllerParams p = cascade_params(GainSchedule::kScheduled);
  p.cascade.gain_link_inertia = 2.5 * kJm;
  EXPECT_THROW(RotaryJointController(joint1(), p), std::invalid_argument);
}

TEST(RotaryJointCascade, AStartAwayFromTheTrajectoryApproachesItWithinItsLimits) {
  // The link 0.83 rad from the trajectory's first waypoint at the first step (where a stop left
  // it): the reference starts where the link is and reaches the waypoint at rest, within the
  // trajectory's 1 rad/s and 2 rad/s^2, in the shortest minimum-jerk time, max(1.875 d / v,
  // sqrt(5.7735 d / a)) = 1.556 s; the trajectory then runs that much late (its start dwell,
  // then its move). From the waypoint itself there is no approach.
  RotaryJointControllerParams p = cascade_params(GainSchedule::kScheduled);
  p.cascade.num_payload_changes = 0;
  p.cascade.trajectory.start = 0.5;
  const double q0 = 0.83;
  const double T = MinimumJerkMove::shortest_duration(q0, 1.0, 2.0);
  EXPECT_NEAR(T, std::max(1.875 * q0, std::sqrt(5.773502692 * q0 / 2.0)), 1e-9);
  RotaryJointController away(joint1(), p), at(joint1(), p);
  const TrapezoidTrajectory plan(p.cascade.trajectory);
  RigReadings in, home;
  in.link_angle = in.motor_angle = q0;
  double vmax = 0.0, amax = 0.0, previous_v = 0.0;
  for (int k = 0; k < 4000; ++k) {
    in.time = home.time = k * 1e-3;
    const RigControlOutput& o = away.step(in);
    if (k == 0) {
      EXPECT_DOUBLE_EQ(o.desired_angle, q0);
      EXPECT_EQ(o.desired_velocity, 0.0);
    }
    vmax = std::max(vmax, std::abs(o.desired_velocity));
    if (k > 0) amax = std::max(amax, std::abs(o.desired_velocity - previous_v) / 1e-3);
    previous_v = o.desired_velocity;
    if (in.time >= T) {
      // The trajectory, shifted by the approach.
      EXPECT_NEAR(o.desired_angle, plan.sample(in.time - T).position, 1e-12) << in.time;
    }
    const RigControlOutput& h = at.step(home);
    EXPECT_EQ(h.desired_angle, plan.sample(home.time).position);
  }
  EXPECT_LE(vmax, 1.0 + 1e-9);
  EXPECT_LE(amax, 2.0 + 1e-2);  // differenced over 1 ms
}

TEST(TrapezoidTrajectory, PaperTrapezoidReachesAndReturns) {
  TrapezoidTrajectoryParams p;
  p.waypoints = {0.0, 1.5708, 0.0};
  p.num_waypoints = 3;
  p.max_velocity = 1.0;
  p.max_acceleration = 2.0;
  p.start = 0.5;
  p.dwell = 1.0;
  const TrapezoidTrajectory t(p);
  // Each move: 0.5 s accelerating, 1.0708 s cruising, 0.5 s decelerating.
  EXPECT_NEAR(t.end_time(), 0.5 + 2.0708 + 1.0 + 2.0708, 1e-12);
  EXPECT_DOUBLE_EQ(t.sample(0.4).position, 0.0);
  EXPECT_NEAR(t.sample(0.75).velocity, 0.5, 1e-12);
  EXPECT_NEAR(t.sample(1.5).velocity, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(t.sample(3.0).position, 1.5708);
  EXPECT_NEAR(t.sample(3.57 + 0.25).acceleration, -2.0, 1e-12);
  EXPECT_DOUBLE_EQ(t.sample(10.0).position, 0.0);
  // Position is the integral of velocity: midpoint sums over the whole profile, to 1e-6 rad.
  double q = 0.0;
  for (int k = 0; k < 7000; ++k) q += 1e-3 * t.sample((k + 0.5) * 1e-3).velocity;
  EXPECT_NEAR(q, 0.0, 1e-6);
  double q1 = 0.0;
  for (int k = 0; k < 3000; ++k) q1 += 1e-3 * t.sample((k + 0.5) * 1e-3).velocity;
  EXPECT_NEAR(q1, 1.5708, 1e-6);
}

}  // namespace
}  // namespace seactl
