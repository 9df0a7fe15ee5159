// seactl verify on the rotary joint over CANopen (issue 21: "the same on the virtual EPOS"): the
// EPOS backend in CST against the virtual EPOS4 (its maxon dictionary, the unix: hub), in
// lock-step. The torque goes out in per mille of the motor's rated torque (0.02 N m at the link a
// unit) and is applied one SYNC later: the prediction has that sample (rotary_loop_sampling), not
// the per mille's rounding, so the record is not the prediction's to the bit.
#include <gtest/gtest.h>

#include <cstdio>

#include "../support/virtual_rig.h"
#include "seactl/config/rotary_joint.h"
#include "seactl/experiments/rotary_verification.h"

namespace seactl {
namespace {

void print(const char* what, const experiments::RotaryVerificationReport& r) {
  std::printf(
      "[ measured ] %s: %s, worst line %.2f dB / %.1f deg off the file's model, peak %+.2f dB at "
      "%.2f Hz (predicted %+.2f), torque %.2f N m, delay %d\n",
      what, r.pass ? "PASS" : "FAIL", experiments::worst_gain_error_db(r.lines),
      experiments::worst_phase_error_deg(r.lines), r.measured_peak_db, r.peak_frequency_hz,
      r.predicted_peak_db, r.peak_torque, r.sampling.delay_samples);
}

experiments::RotaryVerificationReport verify_over_canopen(
    const config::RunConfig& base, const experiments::RotaryVerificationOptions& o = {}) {
  test::VirtualRig rig(experiments::rotary_verification_config(base, o));
  return experiments::verify_rotary(test::epos_config(base, rig.spec()), o);
}

TEST(EposRotaryVerification, OverCanopenTheFilesJointPasses) {
  const config::RunConfig base = test::lockstep_run_config("fourbythree/run_default.yaml", 7.0);
  const experiments::RotaryVerificationReport r = verify_over_canopen(base);
  print("EPOS backend, the file's joint", r);
  ASSERT_TRUE(r.completed()) << r.run.stop_reason;
  EXPECT_EQ(r.sampling.delay_samples, 1);
  EXPECT_TRUE(r.pass) << r.why;
}

TEST(EposRotaryVerification, OverCanopenTheTwoKilogramDiskOnTheHalfKilogramsFileFails) {
  config::RunConfig base = test::lockstep_run_config("fourbythree/run_default.yaml", 7.0);
  base.sim.link_inertia =
      base.rotary->urdf_joint.child_axis_inertia +
      config::load_payload(std::string(SEACTL_CONFIG_DIR) + "/fourbythree/payloads/disk_2kg.yaml")
          .axis_inertia;
  const experiments::RotaryVerificationReport r = verify_over_canopen(base);
  print("EPOS backend, 2 kg mounted, the 0.5 kg disk's file", r);
  ASSERT_TRUE(r.completed()) << r.run.stop_reason;
  EXPECT_FALSE(r.pass);
  EXPECT_NE(r.why.find("lines up to 20 Hz differ"), std::string::npos) << r.why;
}

// A weight on the link (5 N m, the virtual EPOS4's joint carrying it from the start) over
// CANopen: the drive holds it (its mean torque, in per mille of the rated torque), the spring
// stays on one side of the gap, and the joint passes against its file's model with the preload.
TEST(EposRotaryVerification, OverCanopenAPreloadedJointStaysOnOneSideOfTheGapAndPasses) {
  config::RunConfig base = test::lockstep_run_config("fourbythree/run_default.yaml", 7.0);
  base.sim.disturbance_torque.type = SignalProfile::Type::kConstant;
  base.sim.disturbance_torque.offset = 5.0;
  experiments::RotaryVerificationOptions o;
  o.preload = 5.0;
  o.excitation.rms = 0.010;  // as the simulator's test: J_l q'' +-3 N m, the torque 16 N m
  const experiments::RotaryVerificationReport r = verify_over_canopen(base, o);
  print("EPOS backend, the file's joint with 5 N m on its link", r);
  std::printf("[ measured ] held %.3f N m, spring torque %.2f to %.2f N m\n", r.measured_preload,
              r.spring_torque_min, r.spring_torque_max);
  ASSERT_TRUE(r.completed()) << r.run.stop_reason;
  EXPECT_TRUE(r.pass) << r.why;
  EXPECT_FALSE(r.crosses_gap());
  EXPECT_NEAR(r.measured_preload, 5.0, 0.1);
}

}  // namespace
}  // namespace seactl
