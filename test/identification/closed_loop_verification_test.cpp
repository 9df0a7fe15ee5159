// `seactl verify` (issue 21, item 3): the force loop measured in closed loop against its
// design's prediction, on the simulated rig: the plant the design was made for passes in every
// mode; plants it was not made for, with the shipped gains left in place, are flagged.
#include "seactl/experiments/closed_loop_verification.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "seactl/config/run_config.h"

namespace seactl::experiments {
namespace {

const std::string kConfig = SEACTL_CONFIG_DIR;

config::RunConfig base_run(const std::string& file = "/srpar/run_default.yaml") {
  config::RunConfig rc = config::load_run_config(kConfig + file);
  rc.loop.clock = config::ClockKind::kSimulated;
  rc.telemetry.enabled = false;
  return rc;
}

void print(const char* what, const VerificationReport& r) {
  std::printf("[ measured ] %s: %s\n", what, r.pass ? "PASS" : "FAIL");
  for (const ModeVerification& m : r.modes) {
    std::printf(
        "  %-9s bandwidth %.1f (predicted %.1f) Hz, peak %+.2f dB at %.1f Hz (predicted %+.2f), "
        "noise %.3f N, worst gain excess %+.2f dB at %.1f Hz, phase %+.1f deg at %.1f Hz, "
        "current %.2f A, I2t %.3f%s%s\n",
        std::string(mode_name(m.mode)).c_str(), m.measured_bandwidth_hz, m.predicted_bandwidth_hz,
        m.measured_peak_db, m.peak_frequency_hz, m.predicted_peak_db, m.tracking_noise,
        m.worst_gain_excess_db, m.worst_gain_hz, m.worst_phase_excess_deg, m.worst_phase_hz,
        m.limits.peak_current, m.limits.peak_i2t, m.pass ? "" : ": ", m.why.c_str());
    for (const VerifiedLine& l : m.lines) {
      std::printf(
          "    %6.1f Hz  meas %+6.2f dB %+7.1f deg  pred %+6.2f dB %+7.1f deg  err %+5.2f dB "
          "%+6.1f deg (allowed %.2f, %.1f)\n",
          l.measured.frequency, 20 * std::log10(std::abs(l.measured.response)),
          std::arg(l.measured.response) * 57.2958, 20 * std::log10(std::abs(l.predicted)),
          std::arg(l.predicted) * 57.2958, l.gain_error_db, l.phase_error_deg, l.allowed_gain_db,
          l.allowed_phase_deg);
    }
  }
}

TEST(Verification, TheRigTheDesignWasMadeForPassesInEveryMode) {
  const VerificationReport r = verify_srpar(base_run(), VerificationOptions{});
  print("the default run", r);
  EXPECT_TRUE(r.pass);
  ASSERT_EQ(r.modes.size(), 3u);
  for (const ModeVerification& m : r.modes) {
    // The small signal it was measured with: nothing near a limit (checked by the verdict).
    EXPECT_TRUE(m.limits.ok) << m.limits.why;
    // 20 lines asked for; two fall on one harmonic of 1 / 2.048 s and are merged.
    EXPECT_EQ(m.lines.size(), 19u);
    // Measured 0.43-0.48 dB and 5.6-6.2 deg at worst: the model's own error (a pure delay and a
    // fitted lag for the simulated drive's current and velocity loops, quantized sensors).
    EXPECT_LT(worst_gain_error_db(m), 1.0) << mode_name(m.mode);
    EXPECT_LT(worst_phase_error_deg(m), 10.0) << mode_name(m.mode);
  }
}

TEST(Verification, TwoMoreSamplesOfDelayWithTheShippedGainsFail) {
  config::RunConfig rc = base_run();
  rc.sim.command_delay += 2;
  const VerificationReport r = verify_srpar(rc, VerificationOptions{});
  print("two more samples of delay", r);
  EXPECT_FALSE(r.pass);
  for (const ModeVerification& m : r.modes) {
    EXPECT_FALSE(m.pass) << mode_name(m.mode);
    // Read back as the time the loop runs late: 2 ms is two samples (measured 2.00-2.15).
    EXPECT_NE(m.why.find("ms later than the design's loop"), std::string::npos) << m.why;
    const VerifiedLine* at48 = nullptr;
    for (const VerifiedLine& l : m.lines) {
      if (std::abs(l.measured.frequency - 48.3) < 0.1) at48 = &l;
    }
    ASSERT_NE(at48, nullptr);
    const double lag_ms = -at48->phase_error_deg / 360.0 / at48->measured.frequency * 1e3;
    EXPECT_NEAR(lag_ms, 2.0, 0.3) << mode_name(m.mode);
  }
}

TEST(Verification, ASlowerDriveWithTheShippedGainsFails) {
  config::RunConfig rc = base_run();
  SrparPlatform plant = rc.srpar->platform;
  plant.rig_drive.velocity_kp *= 0.3;
  plant.rig_drive.velocity_ki *= 0.3;
  rc.sim.platform = plant;
  const VerificationReport r = verify_srpar(rc, VerificationOptions{});
  print("velocity loop x0.3", r);
  EXPECT_FALSE(r.pass);
  for (const ModeVerification& m : r.modes) {
    EXPECT_FALSE(m.pass) << mode_name(m.mode);
    // The slow drive rolls the force off: measured 9.1-9.3 dB below the prediction at 48 Hz.
    EXPECT_GT(worst_gain_error_db(m), 6.0) << mode_name(m.mode);
  }
}

TEST(Verification, ARunWithoutARigDesignIsRefusedNamingWhy) {
  try {
    verify_srpar(base_run("/srpar/run_paper.yaml"), VerificationOptions{});
    FAIL() << "the paper's rows have no rig design to predict from";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rig design's gain table"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace seactl::experiments
