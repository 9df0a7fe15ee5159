// seactl verify on the rotary joint (issue 21, item 3): the cascade's tracking q / q_d measured
// with a position multisine, against the joint file's model simulated and against the tuning
// rules' linear model (position_tracking()).
#include "seactl/experiments/rotary_verification.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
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

/// The run file's joint with a weight hung on its link: a constant torque from outside (a 1.02 kg
/// weight on a cord wound on a 0.5 m drum gives the 5 N m of these tests).
config::RunConfig preloaded(config::RunConfig base, double torque) {
  base.sim.disturbance_torque.type = SignalProfile::Type::kConstant;
  base.sim.disturbance_torque.offset = torque;
  return base;
}

/// verify with the preload declared, and the excitation 0.010 rad rms: its J_l q'' (+-3 N m)
/// well inside the 5 N m, and the torque (15.6 N m at most) well inside half of the 40 N m
/// (at the default 0.015 rad the preload's window is 4.6 to 5.3 N m: 19.7 N m at most).
RotaryVerificationOptions with_preload(double torque) {
  RotaryVerificationOptions o;
  o.preload = torque;
  o.excitation.rms = 0.010;
  return o;
}

/// The plant's own spring torque (the simulator's ground truth) over the measured periods.
class TrueSpringTorque final : public loop::LoopObserver {
 public:
  TrueSpringTorque(const config::RunConfig& base, const RotaryVerificationOptions& o) {
    const config::RunConfig rc = rotary_verification_config(base, o);
    const SignalProfile& m = rc.controller.rotary.cascade.position_reference;
    from_ = identification::measured_start(m);
    to_ = identification::measured_end(m);
    ts_ = rc.sample_time();
  }
  void on_cycle(const loop::CycleRecord& r) noexcept override {
    const double t = static_cast<double>(r.timing.cycle) * ts_;
    if (!r.truth || t < from_ || t >= to_) return;
    min = std::min(min, r.truth->spring_force);
    max = std::max(max, r.truth->spring_force);
  }
  double min = 1e300, max = -1e300;

 private:
  double from_ = 0.0, to_ = 0.0, ts_ = 0.0;
};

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

// A weight on the link (5 N m) keeps the spring on one side of the backlash's gap: the spring's
// torque over a period, the held preload less J_l q'' (q'' the link encoder's periodic part to
// 40 Hz), never reaches 0, and it is the plant's own (ground truth). Measured at 0.015 rad rms:
// 0.41 to 9.55 N m against the plant's 0.45 to 9.54 (the lines alone gave 1.01 to 9.03); at
// the tests' 0.010 rad, see the printout. The held preload 4.93 N m (the Coulomb friction's
// bias); the tracking noise 5.8e-5 rad where it is 5.6e-4 without the preload, whose spring
// torque swings through 0 (-5.3 to +4.3 N m).
TEST(RotaryVerification, APreloadKeepsTheSpringOnOneSideOfTheGap) {
  const RotaryVerificationOptions o = with_preload(5.0);
  const config::RunConfig base = preloaded(shipped_run(), 5.0);
  TrueSpringTorque truth(base, o);
  run::RunHooks hooks;
  hooks.observers.push_back(&truth);
  const RotaryVerificationReport r = verify_rotary(base, o, hooks);
  ASSERT_TRUE(r.completed()) << r.run.stop_reason;
  std::printf(
      "[ measured ] spring torque %.3f to %.3f N m (true %.3f to %.3f), held %.3f N m, "
      "noise %.2e rad\n",
      r.spring_torque_min, r.spring_torque_max, truth.min, truth.max, r.measured_preload,
      r.tracking_noise);
  EXPECT_TRUE(r.pass) << r.why;
  EXPECT_FALSE(r.crosses_gap());
  EXPECT_GT(truth.min, 0.0);
  EXPECT_NEAR(r.spring_torque_min, truth.min, 0.15);
  EXPECT_NEAR(r.spring_torque_max, truth.max, 0.15);
  EXPECT_NEAR(r.measured_preload, 5.0, 0.1);
  // Without the preload the same excitation swings the spring's torque through 0.
  const RotaryVerificationReport free = verify_rotary(shipped_run());
  ASSERT_TRUE(free.completed()) << free.run.stop_reason;
  EXPECT_TRUE(free.crosses_gap());
  EXPECT_NEAR(free.measured_preload, 0.0, 0.5);
  EXPECT_LT(r.tracking_noise, 0.2 * free.tracking_noise);
}

// With the gap held shut the loop is the loop's, not the backlash's. Measured with 5 N m:
// - the joint without backlash passes against the file's joint (0.14 dB, 0.3 deg at its worst
//   line; without the preload it fails by 14.5 dB, 177 deg);
// - on the joint without Coulomb friction the tuning rules' linear model is the measured loop
//   to 0.11 dB and 0.5 deg (8.7 dB, 101 deg without the preload): the backlash is gone from it;
// - with the file's Coulomb friction the linear model is 5.80 dB, 24.1 deg off, and 2.94 dB,
//   17.2 deg with the friction as its equivalent viscous friction at the motor's speed: the
//   friction is most of what is left of the linear model's distance.
TEST(RotaryVerification, WithThePreloadTheLoopIsTheLinearModelsButForTheFriction) {
  const RotaryVerificationOptions o = with_preload(5.0);
  config::RunConfig no_backlash = preloaded(shipped_run(), 5.0);
  no_backlash.sim.backlash = false;
  const RotaryVerificationReport a = verify_rotary(no_backlash, o);
  ASSERT_TRUE(a.completed()) << a.run.stop_reason;
  EXPECT_TRUE(a.pass) << a.why;
  config::RunConfig no_friction = preloaded(shipped_run(), 5.0);
  no_friction.sim.coulomb_friction = false;
  const RotaryVerificationReport b = verify_rotary(no_friction, o);
  ASSERT_TRUE(b.completed()) << b.run.stop_reason;
  EXPECT_FALSE(b.crosses_gap());
  EXPECT_LT(b.linear_gain_error_db, 0.5);
  EXPECT_LT(b.linear_phase_error_deg, 3.0);
  const RotaryVerificationReport c = verify_rotary(preloaded(shipped_run(), 5.0), o);
  ASSERT_TRUE(c.completed()) << c.run.stop_reason;
  EXPECT_GT(c.linear_gain_error_db, 3.0);
  EXPECT_LT(c.equivalent_gain_error_db, c.linear_gain_error_db - 1.0);
  EXPECT_LT(c.equivalent_phase_error_deg, c.linear_phase_error_deg - 3.0);
}

// With the preload a payload's J_l moves the loop as a linear loop's would: the 1 kg disk on
// the 0.5 kg disk's file (+6 %) passes, 0.83 dB and 7.2 deg off (without the preload the
// backlash made it fail by 17.9 dB); the 2 and 5 kg disks (+25, +105 %) fail, 3.08 and 9.54 dB,
// 29 and 78 deg off. (The bare link, -12 %, fails by 0.33 dB beyond its band: not asserted.)
TEST(RotaryVerification, WithThePreloadAPayloadMovesTheLoopAsItsInertiaDoes) {
  const RotaryVerificationOptions o = with_preload(5.0);
  const RotaryVerificationReport one = verify_rotary(preloaded(mounted("disk_1kg"), 5.0), o);
  ASSERT_TRUE(one.completed()) << one.run.stop_reason;
  EXPECT_TRUE(one.pass) << one.why;
  for (const char* p : {"disk_2kg", "disk_5kg"}) {
    const RotaryVerificationReport r = verify_rotary(preloaded(mounted(p), 5.0), o);
    ASSERT_TRUE(r.completed()) << p << ": " << r.run.stop_reason;
    EXPECT_FALSE(r.crosses_gap()) << p;
    EXPECT_FALSE(r.pass) << p;
    EXPECT_NE(r.why.find("lines up to 20 Hz differ"), std::string::npos) << p << ": " << r.why;
  }
}

// A preload that is not the one declared is named (the drive's mean torque holds the link's),
// each way; one at half the joint's max_torque or more is refused before the run.
TEST(RotaryVerification, APreloadThatIsNotTheDeclaredOneIsNamed) {
  const RotaryVerificationReport hung = verify_rotary(preloaded(shipped_run(), 5.0));
  EXPECT_FALSE(hung.pass);
  EXPECT_NE(hung.why.find("the drive held the link with 4.96 N m on average over the measured "
                          "periods, where the prediction has a preload of 0.00 N m"),
            std::string::npos)
      << hung.why;
  const RotaryVerificationReport none = verify_rotary(shipped_run(), with_preload(5.0));
  EXPECT_FALSE(none.pass);
  EXPECT_NE(none.why.find("where the prediction has a preload of 5.00 N m (allowed +-0.50)"),
            std::string::npos)
      << none.why;
  try {
    verify_rotary(shipped_run(), with_preload(-20.0));
    ADD_FAILURE() << "a preload of -20 N m was not refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("a preload of -20 N m: expected a magnitude below 20 N m"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace seactl::experiments
