// seactl verify over CANopen (issue 21): the run's EPOS backend against the virtual EPOS4 (its
// maxon dictionary, the unix: hub), in lock-step, one virtual drive per mode with its user held
// in that mode (as the simulated backend's verification holds its own). The shipped design on
// the plant it was made for passes in every mode, as on the simulated backend; on a drive whose
// velocity loop is 0.3 times the modelled one it is flagged, as there. The plants of issue 21's
// goal that the virtual drive can simulate, identified over CANopen and designed for, pass.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "../support/virtual_rig.h"
#include "seactl/config/identification_file.h"
#include "seactl/config/rrdmjls_design_config.h"
#include "seactl/config/rrdmjls_rig_rows.h"
#include "seactl/control/rrdmjls_design.h"
#include "seactl/experiments/closed_loop_verification.h"
#include "seactl/experiments/drive_identification.h"

namespace seactl {
namespace {

using experiments::ModeVerification;
using experiments::VerificationOptions;
using experiments::VerificationReport;
using test::VirtualRig;

/// The verification of `base` over CANopen: each mode against a virtual drive whose plant holds
/// the user in that mode (verification_config, which the simulated backend's run takes too).
VerificationReport verify_over_canopen(const config::RunConfig& base) {
  VerificationReport all;
  all.pass = true;
  for (OperationMode mode : kAllOperationModes) {
    VerificationOptions o;
    o.modes = {mode};
    VirtualRig rig(experiments::verification_config(base, mode, o));
    const VerificationReport r = experiments::verify_srpar(test::epos_config(base, rig.spec()), o);
    EXPECT_EQ(r.modes.size(), 1u);
    if (r.modes.empty()) continue;
    all.modes.push_back(r.modes[0]);
    all.pass = all.pass && r.pass;
    all.delay = r.delay;
  }
  return all;
}

void print(const char* what, const VerificationReport& r) {
  std::printf("[ measured ] %s: %s\n", what, r.pass ? "PASS" : "FAIL");
  for (const ModeVerification& m : r.modes) {
    std::printf(
        "  %-9s bandwidth %.1f (predicted %.1f) Hz, peak %+.2f dB (predicted %+.2f), worst "
        "%.2f dB, %.1f deg, noise %.3f N, current %.2f A, I2t %.3f%s%s\n",
        std::string(mode_name(m.mode)).c_str(), m.measured_bandwidth_hz, m.predicted_bandwidth_hz,
        m.measured_peak_db, m.predicted_peak_db, experiments::worst_gain_error_db(m),
        experiments::worst_phase_error_deg(m), m.tracking_noise, m.limits.peak_current,
        m.limits.peak_i2t, m.pass ? "" : ": ", m.why.c_str());
  }
}

TEST(EposVerification, OverCanopenTheDesignsRigPassesAsOnTheSimulator) {
  const config::RunConfig base = test::lockstep_run_config("srpar/run_default.yaml", 1.0);
  const VerificationReport sim = experiments::verify_srpar(base, VerificationOptions{});
  print("sim backend", sim);
  const VerificationReport epos = verify_over_canopen(base);
  print("EPOS backend", epos);
  ASSERT_TRUE(sim.pass);
  EXPECT_TRUE(epos.pass);
  ASSERT_EQ(epos.modes.size(), sim.modes.size());
  for (std::size_t i = 0; i < epos.modes.size(); ++i) {
    const ModeVerification &e = epos.modes[i], &s = sim.modes[i];
    EXPECT_TRUE(e.limits.ok) << e.limits.why;
    EXPECT_EQ(e.lines.size(), s.lines.size());
    // The same loop: each line within the verdict's own tolerance of the simulator's (1.5 dB,
    // 15 deg); the potentiometer in whole mV over CANopen and the noise drawn one sample apart
    // are what differ.
    for (std::size_t k = 0; k < e.lines.size() && k < s.lines.size(); ++k) {
      const double fr = e.lines[k].measured.frequency;
      if (fr > 50.0) continue;
      const double gain_db = 20.0 * std::log10(std::abs(e.lines[k].measured.response) /
                                               std::abs(s.lines[k].measured.response));
      const double phase_deg =
          std::arg(e.lines[k].measured.response / s.lines[k].measured.response) * 180.0 /
          3.14159265358979;
      EXPECT_LT(std::abs(gain_db), 1.5) << mode_name(e.mode) << " at " << fr << " Hz";
      EXPECT_LT(std::abs(phase_deg), 15.0) << mode_name(e.mode) << " at " << fr << " Hz";
    }
  }
}

/// run_default in lock-step on a plant whose drive's velocity loop is 0.3 times the modelled
/// gains (21 Hz against 117 Hz).
config::RunConfig slow_drive_run() {
  config::RunConfig base = test::lockstep_run_config("srpar/run_default.yaml", 1.0);
  SrparPlatform plant = base.srpar->platform;
  plant.rig_drive.velocity_kp *= 0.3;
  plant.rig_drive.velocity_ki *= 0.3;
  base.sim.platform = plant;
  return base;
}

TEST(EposVerification, OverCanopenASlowDriveIsFlagged) {
  // The drive's velocity loop at 0.3 times the modelled gains (21 Hz against 117 Hz): the
  // shipped gains left in place. The simulated backend fails it by 9.1-9.3 dB at 48.3 Hz.
  const config::RunConfig base = slow_drive_run();
  const VerificationReport epos = verify_over_canopen(base);
  print("EPOS backend, velocity loop x0.3", epos);
  EXPECT_FALSE(epos.pass);
  for (const ModeVerification& m : epos.modes) {
    EXPECT_TRUE(m.limits.ok) << m.limits.why;  // failed on the loop, not on a limit
    EXPECT_FALSE(m.pass) << mode_name(m.mode);
    EXPECT_GT(experiments::worst_gain_error_db(m), 3.0) << mode_name(m.mode);
  }
}

/// A plant the shipped design has not seen (issue 21's goal), as the virtual EPOS4 simulates it.
struct UnseenPlant {
  const char* name;
  double spring;         ///< K_s times the platform file's
  double velocity_loop;  ///< the drive's velocity-loop gains times the modelled ones
  bool compensated;      ///< the design compensates its drive to the design file's target
};

class EposCommissioning : public ::testing::TestWithParam<UnseenPlant> {};

TEST_P(EposCommissioning, OverCanopenIdentifiedDesignedForAndVerified) {
  // The commissioning path over CANopen: identified against the virtual EPOS4 (its plate
  // locked), designed from that identification, then verified over CANopen against the
  // design's prediction. The identification reads as the simulated backend's on the same plant
  // (the goal's tolerances: the delay within 0.5 sample, K_s within 5 %, the bandwidth within
  // 15 %). (The added samples of delay cannot be set on the virtual drive: the CANopen exchange
  // is its delay.)
  const UnseenPlant& u = GetParam();
  config::RunConfig base = test::lockstep_run_config("srpar/run_default.yaml", 1.0);
  SrparPlatform plant = base.srpar->platform;
  plant.spring_stiffness *= u.spring;
  plant.rig_drive.velocity_kp *= u.velocity_loop;
  plant.rig_drive.velocity_ki *= u.velocity_loop;
  base.sim.platform = plant;
  config::RunConfig locked = base;
  locked.sim.mode_switching.times = {0.0};
  locked.sim.mode_switching.modes = {OperationMode::kFixed};
  locked.sim.patient_voluntary_torque = false;
  const experiments::DriveIdentificationOptions o;
  const experiments::SrparIdentification sim = experiments::identify_srpar(base, o);
  std::string text;
  {
    VirtualRig rig(locked);
    const experiments::SrparIdentification id =
        experiments::identify_srpar(test::epos_config(locked, rig.spec()), o);
    ASSERT_FALSE(id.record.limits_bound) << id.record.limits;
    std::printf(
        "[ measured ] %s over CANopen: %.3f samples, K_s %.0f N/m, bandwidth %.1f Hz (simulated "
        "backend: %.3f, %.0f, %.1f)\n",
        u.name, id.equivalent_delay_samples, id.spring_stiffness.value, id.drive.bandwidth.value,
        sim.equivalent_delay_samples, sim.spring_stiffness.value, sim.drive.bandwidth.value);
    EXPECT_NEAR(id.equivalent_delay_samples, sim.equivalent_delay_samples, 0.5);
    EXPECT_NEAR(id.spring_stiffness.value, plant.spring_stiffness, 0.05 * plant.spring_stiffness);
    EXPECT_NEAR(id.drive.bandwidth.value, sim.drive.bandwidth.value,
                0.15 * sim.drive.bandwidth.value);
    text = experiments::identification_yaml(id, locked, o);
  }
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("seactl_epos_id_" + std::to_string(::getpid()) + "_" + u.name + ".yaml");
  std::ofstream(file) << text;
  const config::SrparIdentificationFile idf =
      config::load_srpar_identification(file, base.srpar->platform);
  std::filesystem::remove(file);
  const config::RrDmjlsDesign d =
      config::load_rrdmjls_design(base.controller.rrdmjls_design, nullptr, nullptr, &idf);
  EXPECT_EQ(d.rig.compensation.has_value(), u.compensated);
  const RrDmjlsSolution sol = solve_rrdmjls(d.problem);
  bool converged = false;
  const std::vector<Eigen::MatrixXd> kalman = config::rig_kalman_gains(d, converged);
  ASSERT_TRUE(converged);
  base.controller.srpar.gain_table.rig = config::rig_rows(d, sol, kalman);
  base.srpar->identification = idf;
  base.srpar->platform = config::identified_platform(base.srpar->platform, idf);
  const VerificationReport epos = verify_over_canopen(base);
  print((std::string("EPOS backend, ") + u.name + ", designed for").c_str(), epos);
  EXPECT_TRUE(epos.pass);
  ASSERT_EQ(epos.modes.size(), 3u);
  for (const ModeVerification& m : epos.modes) {
    EXPECT_TRUE(m.limits.ok) << m.limits.why;
    EXPECT_LT(experiments::worst_gain_error_db(m), 1.5) << mode_name(m.mode);
    EXPECT_LT(std::abs(experiments::worst_phase_error_deg(m)), 15.0) << mode_name(m.mode);
  }
}

INSTANTIATE_TEST_SUITE_P(UnseenPlants, EposCommissioning,
                         ::testing::Values(UnseenPlant{"ks_x1_4", 1.4, 1.0, false},
                                           UnseenPlant{"velocity_loop_x0_3", 1.0, 0.3, true},
                                           UnseenPlant{"velocity_loop_x3", 1.0, 3.0, false}),
                         [](const ::testing::TestParamInfo<UnseenPlant>& i) {
                           return std::string(i.param.name);
                         });

}  // namespace
}  // namespace seactl
