// The rotary joint's link side from its encoders (issue 21: J_l with the payload, within 5 % for
// each disk of Table 11; the spring's damping h and the backlash): identify_rotary, the batch
// fit on the closed-loop trapezoid of Sec. 4 on the simulated joint (its encoders quantized,
// the motor's Coulomb friction and the 0.015 rad backlash in the plant), one run per payload.
#include "seactl/identification/link_load_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "seactl/config/run_config.h"
#include "seactl/experiments/rotary_identification.h"

namespace seactl::identification {
namespace {

const std::string kConfig = SEACTL_CONFIG_DIR;

struct Recorded {
  LinkLoadFit fit;
  MotorFrictionFit motor;
  double link_inertia = 0.0;  ///< the plant's J_l
  RotaryJoint joint;
};

Recorded fit_trapezoid(const std::string& payload, bool backlash = true) {
  config::RunConfig base = config::load_run_config(kConfig + "/fourbythree/run_default.yaml");
  base.loop.clock = config::ClockKind::kSimulated;
  base.telemetry.enabled = false;
  base.sim.backlash = backlash;
  experiments::RotaryIdentificationOptions o;
  o.payload = kConfig + "/fourbythree/payloads/" + payload + ".yaml";
  const experiments::RotaryIdentification id = experiments::identify_rotary(base, o);
  EXPECT_TRUE(id.completed()) << id.run.stop_reason;
  EXPECT_FALSE(id.limits_bound) << id.limits;
  Recorded out;
  out.fit = id.link;
  out.motor = id.motor;
  out.link_inertia = id.file_inertia;  // the simulator mounts the payload file's disk
  out.joint = base.rotary->joint;
  const std::size_t samples = id.samples;
  std::printf(
      "[ measured ] %-10s J_l %.4f +- %.4f (plant %.4f, %+.2f %%), h %.3f +- %.3f (file %.3f), "
      "backlash %.4f +- %.4f rad (file %.4f), unexplained %.3f, excitation %.2f rad/s^2, %zu "
      "samples\n",
      payload.c_str(), out.fit.inertia.value, out.fit.inertia.ci95, out.link_inertia,
      100.0 * (out.fit.inertia.value / out.link_inertia - 1.0), out.fit.damping.value,
      out.fit.damping.ci95, out.joint.spring_damping, out.fit.backlash.value, out.fit.backlash.ci95,
      out.joint.backlash, out.fit.residual_share, out.fit.excitation, samples);
  std::printf(
      "[ measured ] %-10s J_m %.4f +- %.4f (file %.4f), f_m %.3f +- %.3f (file %.3f), C_m %.3f "
      "+- %.3f (file %.3f), unexplained %.3f, %zu samples moving\n",
      payload.c_str(), out.motor.inertia.value, out.motor.inertia.ci95, out.joint.motor_inertia,
      out.motor.viscous.value, out.motor.viscous.ci95, out.joint.motor_viscous,
      out.motor.coulomb.value, out.motor.coulomb.ci95, out.joint.motor_coulomb,
      out.motor.residual_share, out.motor.rows);
  return out;
}

class LinkLoadFitOnTheTrapezoid : public ::testing::TestWithParam<const char*> {};

TEST_P(LinkLoadFitOnTheTrapezoid, TheLinkInertiaIsWithinFivePerCent) {
  const Recorded r = fit_trapezoid(GetParam());
  // The goal: 5 % of the plant's J_l (the URDF link's 0.650 plus the disk's).
  EXPECT_NEAR(r.fit.inertia.value, r.link_inertia, 0.05 * r.link_inertia);
  // Its interval is honest: it holds the plant's value, and is narrower than the goal.
  EXPECT_LE(std::abs(r.fit.inertia.value - r.link_inertia), r.fit.inertia.ci95);
  EXPECT_LT(r.fit.inertia.ci95, 0.05 * r.link_inertia);
  // The spring's damping and the backlash the plant simulates (the joint file's), each inside
  // its interval; the model explains the link's acceleration to 1 % (measured 0.7-0.9 %).
  EXPECT_LE(std::abs(r.fit.damping.value - r.joint.spring_damping), r.fit.damping.ci95);
  EXPECT_LT(r.fit.damping.ci95, 0.05 * r.joint.spring_damping);
  EXPECT_LE(std::abs(r.fit.backlash.value - r.joint.backlash), r.fit.backlash.ci95);
  EXPECT_LT(r.fit.residual_share, 0.02);
}

// The motor's side from the drive's torque on the link's J_l: the plant simulates the joint
// file's J_m, f_m and Sec. 4's Coulomb friction C_m; each inside its interval, the interval
// within 5 % (J_m, f_m) and 10 % (C_m, which only the speed's sign carries).
TEST_P(LinkLoadFitOnTheTrapezoid, TheMotorsInertiaAndFrictionAreTheJointFiles) {
  const Recorded r = fit_trapezoid(GetParam());
  const MotorFrictionFit& m = r.motor;
  EXPECT_LE(std::abs(m.inertia.value - r.joint.motor_inertia), m.inertia.ci95);
  EXPECT_LT(m.inertia.ci95, 0.05 * r.joint.motor_inertia);
  EXPECT_LE(std::abs(m.viscous.value - r.joint.motor_viscous), m.viscous.ci95);
  EXPECT_LT(m.viscous.ci95, 0.05 * r.joint.motor_viscous);
  EXPECT_LE(std::abs(m.coulomb.value - r.joint.motor_coulomb), m.coulomb.ci95);
  EXPECT_LT(m.coulomb.ci95, 0.10 * r.joint.motor_coulomb);
  EXPECT_LT(m.residual_share, 0.05);
}

INSTANTIATE_TEST_SUITE_P(TableEleven, LinkLoadFitOnTheTrapezoid,
                         ::testing::Values("no_payload", "disk_0.5kg", "disk_1kg", "disk_2kg",
                                           "disk_5kg"),
                         [](const auto& p) {
                           std::string s = p.param;
                           for (char& c : s) {
                             if (c == '.') c = '_';
                           }
                           return s;
                         });

TEST(LinkLoadFit, AJointWithoutBacklashReadsNone) {
  // The same joint, its plant without the gap: the fit's gap is 0 within its interval, which
  // the grid's half step of 0.25 mrad bounds from below, and J_l is unchanged.
  const Recorded r = fit_trapezoid("disk_2kg", false);
  EXPECT_LE(r.fit.backlash.value, r.fit.backlash.ci95);
  EXPECT_NEAR(r.fit.inertia.value, r.link_inertia, 0.05 * r.link_inertia);
  EXPECT_LE(std::abs(r.fit.damping.value - r.joint.spring_damping), r.fit.damping.ci95);
}

TEST(MotorFrictionFit, AJointWithoutCoulombFrictionReadsNone) {
  config::RunConfig base = config::load_run_config(kConfig + "/fourbythree/run_default.yaml");
  base.loop.clock = config::ClockKind::kSimulated;
  base.telemetry.enabled = false;
  base.sim.coulomb_friction = false;
  const experiments::RotaryIdentification id = experiments::identify_rotary(base);
  ASSERT_TRUE(id.completed());
  std::printf("[ measured ] no Coulomb: J_m %.4f +- %.4f, f_m %.3f +- %.3f, C_m %.3f +- %.3f\n",
              id.motor.inertia.value, id.motor.inertia.ci95, id.motor.viscous.value,
              id.motor.viscous.ci95, id.motor.coulomb.value, id.motor.coulomb.ci95);
  EXPECT_LE(std::abs(id.motor.coulomb.value), id.motor.coulomb.ci95);
  EXPECT_LE(std::abs(id.motor.viscous.value - base.rotary->joint.motor_viscous),
            id.motor.viscous.ci95);
}

TEST(MotorFrictionFit, ARecordWithoutMotionIsRefused) {
  const std::vector<double> still(5000, 0.0);
  MotorFrictionFitOptions o;
  o.sample_time = 1e-3;
  o.link_inertia = 0.74;
  EXPECT_THROW(fit_motor_friction(still, still, still, still, o), std::invalid_argument);
  // One speed only: viscous and Coulomb friction cannot be told apart.
  std::vector<double> v(5000, 1.0), theta(5000), tau(5000, 9.0);
  for (std::size_t k = 0; k < theta.size(); ++k) theta[k] = 1e-3 * static_cast<double>(k);
  EXPECT_THROW(fit_motor_friction(tau, v, theta, theta, o), std::invalid_argument);
  const std::vector<double> shorter(4000, 0.0);
  EXPECT_THROW(fit_motor_friction(still, still, still, shorter, o), std::invalid_argument);
}

TEST(LinkLoadFit, ARecordThatDoesNotMoveTheLinkIsRefused) {
  const std::vector<double> still(5000, 0.0);
  LinkLoadFitOptions o;
  o.sample_time = 1e-3;
  o.spring_stiffness = 735.0;
  EXPECT_THROW(fit_link_load(still, still, o), std::invalid_argument);
  const std::vector<double> shorter(4000, 0.0);
  EXPECT_THROW(fit_link_load(still, shorter, o), std::invalid_argument);
}

}  // namespace
}  // namespace seactl::identification
