// seactl identify on the rotary joint over CANopen (issue 21: "the same on the virtual EPOS"):
// the EPOS backend in CST against the virtual EPOS4 (its maxon dictionary, the unix: hub), in
// lock-step, over Sec. 4's trapezoid. The drive's torque comes back as its torque actual in
// per mille of the motor's rated torque (0.02 N m at the link a unit), one sample after the
// command: the link's and the motor's fits read the joint as on the simulated backend.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../support/virtual_rig.h"
#include "seactl/experiments/rotary_identification.h"
#include "seactl/experiments/trapezoid_experiment.h"

namespace seactl {
namespace {

void print(const char* what, const experiments::RotaryIdentification& id) {
  std::printf(
      "[ measured ] %s: J_l %.4f +- %.4f (file %.4f), h %.3f +- %.3f, backlash %.4f +- %.4f; "
      "J_m %.4f +- %.4f, f_m %.3f +- %.3f, C_m %.3f +- %.3f, unexplained %.3f; peak torque "
      "%.2f N m\n",
      what, id.link.inertia.value, id.link.inertia.ci95, id.file_inertia, id.link.damping.value,
      id.link.damping.ci95, id.link.backlash.value, id.link.backlash.ci95, id.motor.inertia.value,
      id.motor.inertia.ci95, id.motor.viscous.value, id.motor.viscous.ci95, id.motor.coulomb.value,
      id.motor.coulomb.ci95, id.motor.residual_share, id.peak_torque);
}

TEST(EposRotaryIdentification, OverCanopenTheJointReadsAsItsFile) {
  const config::RunConfig base = test::lockstep_run_config("fourbythree/run_default.yaml", 7.0);
  const experiments::RotaryIdentification sim = experiments::identify_rotary(base);
  print("sim backend", sim);
  test::VirtualRig rig(experiments::trapezoid_config(base, std::nullopt, false));
  const experiments::RotaryIdentification epos =
      experiments::identify_rotary(test::epos_config(base, rig.spec()));
  print("EPOS backend", epos);
  ASSERT_TRUE(epos.completed()) << epos.run.stop_reason;
  EXPECT_FALSE(epos.limits_bound) << epos.limits;
  const RotaryJoint& j = base.rotary->joint;
  // The goal's 5 % on J_l, each figure inside its interval of the plant's value.
  EXPECT_LE(std::abs(epos.link.inertia.value - epos.file_inertia), epos.link.inertia.ci95);
  EXPECT_LT(epos.link.inertia.ci95, 0.05 * epos.file_inertia);
  EXPECT_LE(std::abs(epos.link.damping.value - j.spring_damping), epos.link.damping.ci95);
  EXPECT_LE(std::abs(epos.motor.inertia.value - j.motor_inertia), epos.motor.inertia.ci95);
  EXPECT_LT(epos.motor.inertia.ci95, 0.05 * j.motor_inertia);
  EXPECT_LE(std::abs(epos.motor.viscous.value - j.motor_viscous), epos.motor.viscous.ci95);
  EXPECT_LT(epos.motor.viscous.ci95, 0.05 * j.motor_viscous);
  EXPECT_LE(std::abs(epos.motor.coulomb.value - j.motor_coulomb), epos.motor.coulomb.ci95);
  EXPECT_LT(epos.motor.coulomb.ci95, 0.10 * j.motor_coulomb);
}

}  // namespace
}  // namespace seactl
