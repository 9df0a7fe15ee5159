// SrparController::resume(): after a stop the outer law does not jump to its trajectory but
// blends from the measured pose to it over the ramp (a half-cosine in b), as the restart after
// a drive power cycle uses it (test/epos/epos_restart_test.cpp end to end). Here the blend
// itself, against a controller that never stopped (issue 24: the blend's end test turned round
// passed every test of the controller).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "seactl/config/run_config.h"
#include "seactl/control/srpar_controller.h"

namespace seactl {
namespace {

TEST(SrparControllerResume, TheReferenceBlendsFromTheMeasuredPoseToTheTrajectoryOverTheRamp) {
  const config::RunConfig rc =
      config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/srpar/run_default.yaml");
  ASSERT_TRUE(rc.srpar);
  const SrparPlatform& p = rc.srpar->platform;
  SrparController resumed(p, rc.controller.srpar), plain(p, rc.controller.srpar);
  // The platform held at 0.1 rad, the spring unloaded: what the estimator reads back exactly.
  const double pose = 0.1;
  RigReadings in;
  in.motor_angle = pose * p.jacobian * p.motor_to_nut();
  const double ts = p.sample_time, t0 = 2.0, ramp = 0.5;
  resumed.resume(t0, ramp);
  const auto at = [&](double t, SrparController& c) {
    in.time = t;
    return c.step(in).desired_angle;
  };
  // b = 0 at the resume: the measured pose, not the trajectory.
  const double first = at(t0, resumed), target0 = at(t0, plain);
  EXPECT_NEAR(first, pose, 1e-12);
  ASSERT_GT(std::abs(target0 - pose), 0.01) << "the pose must differ from the trajectory here";
  // Half way (b = 1/2) and after the ramp (b = 1: the trajectory itself).
  const double tm = t0 + 0.5 * ramp;
  const double mid = at(tm, resumed), target_mid = at(tm, plain);
  EXPECT_NEAR(mid, 0.5 * (pose + target_mid), 1e-9);
  const double te = t0 + ramp + ts;
  EXPECT_NEAR(at(te, resumed), at(te, plain), 1e-12);
}

}  // namespace
}  // namespace seactl
