// seactl verify on the rotary joint (issue 21, item 3): the cascade's tracking q / q_d measured
// with a position multisine, against the joint file's model simulated and against the tuning
// rules' linear model (position_tracking()).
#include "seactl/experiments/rotary_verification.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "seactl/config/rotary_joint.h"
#include "seactl/config/run_config.h"
#include "seactl/experiments/rotary_identification.h"

namespace seactl::experiments {
namespace {

const std::string kConfig = SEACTL_CONFIG_DIR;

config::RunConfig shipped_run() {
  config::RunConfig base = config::load_run_config(kConfig + "/fourbythree/run_default.yaml");
  base.telemetry.enabled = false;
  return base;
}

/// The simulated joint carrying another payload than the run file's 0.5 kg disk.
config::RunConfig mounted(const std::string& payload) {
  config::RunConfig base = shipped_run();
  base.sim.link_inertia =
      base.rotary->urdf_joint.child_axis_inertia +
      config::load_payload(kConfig + "/fourbythree/payloads/" + payload + ".yaml").axis_inertia;
  return base;
}

// On a joint without backlash and Coulomb friction, the measured loop is position_tracking()'s
// (sampled: ZOH torque, the estimator's velocity filter, the PD's and the PI's discretizations,
// the velocity feedforward). Measured: 0.07 dB and 0.4 deg at the worst line; what is left is
// the encoders' counts (4.8e-5 rad beside lines of 2e-4 to 0.017 rad) and the plant's 10
// sub-steps. A wrong discretization or a sample of delay is degrees at 20 Hz (7.2 deg a sample).
TEST(RotaryVerification, TheLinearJointsLoopIsTheTuningRulesPrediction) {
  config::RunConfig base = shipped_run();
  base.sim.backlash = false;
  base.sim.coulomb_friction = false;
  const RotaryVerificationReport r = verify_rotary(base);
  ASSERT_TRUE(r.completed()) << r.run.stop_reason;
  ASSERT_EQ(r.lines.size(), r.linear.size());
  ASSERT_GE(r.lines.size(), 15u);
  EXPECT_LT(r.linear_gain_error_db, 0.2);
  EXPECT_LT(r.linear_phase_error_deg, 1.0);
  // The prediction is the joint file's, which has 0.015 rad of backlash: this joint has none,
  // and the loop is not the file's model's.
  EXPECT_FALSE(r.pass);
  EXPECT_NE(r.why.find("differ from the design's prediction"), std::string::npos) << r.why;
}

// The joint its file describes passes, with its backlash and friction: and so does it read
// without the encoders' quantization (a record that is not the prediction's to the bit).
TEST(RotaryVerification, TheFilesJointPasses) {
  for (bool quantize : {true, false}) {
    config::RunConfig base = shipped_run();
    base.sim.quantize = quantize;
    const RotaryVerificationReport r = verify_rotary(base);
    ASSERT_TRUE(r.completed()) << r.run.stop_reason;
    EXPECT_TRUE(r.pass) << "quantize " << quantize << ": " << r.why;
    EXPECT_LE(r.peak_torque, 0.5 * r.torque_limit);
    EXPECT_LE(r.i2t_peak, 0.3);
    // The backlash is what the small signal meets first: the rules' linear model is far off.
    EXPECT_GT(r.linear_gain_error_db, 6.0);
  }
}

// A payload that is not the run file's 0.5 kg disk: the 1, 2 and 5 kg disks (J_l +6, +25 and
// +105 %). verify fails each, naming the lines: measured, 13, 3 and 10 of 19 lines off by up
// to 17.9, 21.1 and 18.5 dB. (The bare link, -12 %, fails by one line 0.5 dB beyond its band:
// too close to the backlash's scatter to be asserted; docs/identification.md says so.)
TEST(RotaryVerification, AnotherPayloadThanTheFilesFails) {
  for (const char* p : {"disk_1kg", "disk_2kg", "disk_5kg"}) {
    const RotaryVerificationReport r = verify_rotary(mounted(p));
    ASSERT_TRUE(r.completed()) << p << ": " << r.run.stop_reason;
    EXPECT_FALSE(r.pass) << p;
    EXPECT_NE(r.why.find("lines up to 20 Hz differ"), std::string::npos) << p << ": " << r.why;
  }
}

// A new payload, one command (issue 21, item 2), for every disk of Table 11 and the bare link:
// mounted on the 0.5 kg disk's run file, identify payload writes the mounted payload's file from
// the measured J_l (the 2 kg disk: 0.924018 +- 0.0003 against the plant's 0.924, axis_inertia
// 0.27402 for Table 11's 0.274), and the run carrying that file passes verify, where the 0.5 kg
// disk's file fails it (above). The bare link's payload reads as none within its interval.
class MeasuredPayload : public ::testing::TestWithParam<const char*> {};

TEST_P(MeasuredPayload, ItsFilePassesVerify) {
  const config::RunConfig base = mounted(GetParam());
  const Payload file =
      config::load_payload(kConfig + "/fourbythree/payloads/" + GetParam() + ".yaml");
  const double added = file.axis_inertia;
  const RotaryIdentification id = identify_rotary(base);
  const IdentifiedPayload p = identified_payload(id, base, file.mass, "measured");
  ASSERT_TRUE(p.ok) << p.why;
  EXPECT_EQ(p.within_interval_of_none, added == 0.0);  // the bare link: none, within its interval
  EXPECT_NEAR(p.payload.axis_inertia, added, 3.0 * p.link_inertia_ci95);
  EXPECT_LT(p.link_inertia_ci95, 0.005 * p.link_inertia);
  EXPECT_EQ(identified_payload_yaml(p, id, base).rfind(kPayloadIdentificationMarker, 0), 0u);
  config::RunConfig measured = base;
  measured.rotary->payload = p.payload;
  measured.rotary->link_inertia =
      measured.rotary->urdf_joint.child_axis_inertia + p.payload.axis_inertia;
  const RotaryVerificationReport r = verify_rotary(measured);
  ASSERT_TRUE(r.completed()) << r.run.stop_reason;
  EXPECT_TRUE(r.pass) << GetParam() << ": " << r.why;
}

INSTANTIATE_TEST_SUITE_P(TableEleven, MeasuredPayload,
                         ::testing::Values("no_payload", "disk_1kg", "disk_2kg", "disk_5kg"));

// What identify payload refuses, each in words: a mass that cannot carry the inertia measured,
// a link lighter than the URDF's link alone (the URDF is not this joint's).
TEST(RotaryVerification, APayloadTheMeasurementCannotBeIsRefused) {
  const config::RunConfig base = mounted("disk_2kg");
  const RotaryIdentification id = identify_rotary(base);
  const IdentifiedPayload light = identified_payload(id, base, 0.1, "p");
  EXPECT_FALSE(light.ok);
  EXPECT_NE(light.why.find("--mass 0.1 kg cannot carry"), std::string::npos) << light.why;
  config::RunConfig lighter = shipped_run();
  lighter.sim.link_inertia = 0.55;  // below the URDF link's 0.650
  const RotaryIdentification id2 = identify_rotary(lighter);
  const IdentifiedPayload none = identified_payload(id2, lighter, 1.0, "p");
  EXPECT_FALSE(none.ok);
  EXPECT_NE(none.why.find("less than the URDF's link"), std::string::npos) << none.why;
}

// A link that is not at the trajectory's first waypoint when verify starts (0.3 rad from it
// here) is moved there first, which delays the excitation: refused, saying where it was.
TEST(RotaryVerification, ALinkAwayFromTheWaypointIsRefused) {
  config::RunConfig base = shipped_run();
  base.controller.rotary.cascade.trajectory.waypoints[0] = 0.3;  // the simulated link is at 0
  const RotaryVerificationReport r = verify_rotary(base);
  EXPECT_FALSE(r.pass);
  EXPECT_TRUE(r.lines.empty());
  EXPECT_NE(r.why.find("the link started at 0.0000 rad"), std::string::npos) << r.why;
}

// Too large an excitation is refused for the limit it met, not read as the loop.
TEST(RotaryVerification, ARunAtTheTorqueBoundIsRefused) {
  RotaryVerificationOptions o;
  o.excitation.rms = 0.05;
  const RotaryVerificationReport r = verify_rotary(shipped_run(), o);
  EXPECT_FALSE(r.pass);
  EXPECT_TRUE(r.lines.empty());
  EXPECT_NE(r.why.find("a limit bound"), std::string::npos) << r.why;
  EXPECT_NE(r.why.find("the torque reached"), std::string::npos) << r.why;
}

}  // namespace
}  // namespace seactl::experiments
