// `seactl identify patient` (issue 21): the ankle of the patient on the platform measured per
// mode under the run's force law, on the simulated rig: Table 1's subject and a subject the
// run's patient file does not describe (half Table 1's stiffness) read back within their
// intervals, no limit bound, and the written file is a patient file that loads.
#include "seactl/experiments/patient_identification.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "seactl/config/patient.h"
#include "seactl/config/run_config.h"

namespace seactl::experiments {
namespace {

const std::string kConfig = SEACTL_CONFIG_DIR;

config::RunConfig base_run() {
  config::RunConfig rc = config::load_run_config(kConfig + "/srpar/run_default.yaml");
  rc.loop.clock = config::ClockKind::kSimulated;
  rc.telemetry.enabled = false;
  return rc;
}

void print(const char* what, const PatientIdentification& id) {
  for (const AnkleModeIdentification& m : id.modes) {
    std::printf(
        "[ measured ] %s, %s: J_h %.5f +- %.5f, C_h %.4f +- %.4f, K_h %.3f +- %.3f; fit %.2f %% "
        "rms over %d lines; motion %.4f rad rms; current %.2f A, I2t %.3f%s%s\n",
        what, std::string(mode_name(m.mode)).c_str(), m.inertia.value, m.inertia.ci95,
        m.damping.value, m.damping.ci95, m.stiffness.value, m.stiffness.ci95,
        100.0 * m.load.rms_relative_error, m.load.lines_used, m.angle_rms, m.limits.peak_current,
        m.limits.peak_i2t, m.ok ? "" : ": ", m.why.c_str());
  }
}

/// Within the interval, and the interval no wider than `share` of the value.
void expect_measured(const identification::Estimate& e, double truth, double share,
                     const char* what) {
  EXPECT_NEAR(e.value, truth, e.ci95) << what;
  EXPECT_LT(e.ci95, share * truth) << what;
}

void expect_patient(const PatientIdentification& id, const Patient& truth) {
  ASSERT_TRUE(id.ok);
  ASSERT_EQ(id.modes.size(), 2u);
  for (const AnkleModeIdentification& m : id.modes) {
    SCOPED_TRACE(std::string(mode_name(m.mode)));
    EXPECT_TRUE(m.limits.ok) << m.limits.why;
    const AnkleImpedance& t = truth.mode(m.mode);
    expect_measured(m.stiffness, t.stiffness, 0.05, "K_h");
    expect_measured(m.inertia, t.inertia, 0.10, "J_h");
    expect_measured(m.damping, t.damping, 0.25, "C_h");
    // The simulated resistive subject pushes of their own accord (1 N m at 0.05 Hz): what of it
    // the high-pass leaves in the low lines is the misfit there (measured 2.5-2.7 %; passive,
    // who does not push: 0.4 %), half the 10 % at which a mode is refused.
    EXPECT_LT(m.load.rms_relative_error, 0.05);
  }
}

TEST(PatientIdentification, ReadsTable1sSubject) {
  const config::RunConfig rc = base_run();
  const PatientIdentification id = identify_srpar_patient(rc, PatientIdentificationOptions{});
  print("table 1 subject", id);
  expect_patient(id, rc.srpar->patient);
}

TEST(PatientIdentification, ReadsASubjectThePatientFileDoesNotDescribe) {
  config::RunConfig rc = base_run();
  const Patient half =
      config::load_patient(kConfig + "/srpar/simulated/table1_subject_half_stiffness.yaml",
                           rc.sample_time())
          .patient;
  rc.sim.patient = half;
  const PatientIdentification id = identify_srpar_patient(rc, PatientIdentificationOptions{});
  print("half-stiffness subject", id);
  expect_patient(id, half);
}

// The platform's own damping is taken off the measured total: where the platform file says
// more than the platform has, the ankle would be left a negative damping. Refused, naming it.
TEST(PatientIdentification, RefusesWhereThePlatformFilesDampingIsNotThePlatforms) {
  config::RunConfig rc = base_run();
  rc.sim.platform = rc.srpar->platform;       // the plant: C_plat 3.5
  rc.srpar->platform.platform_damping = 4.5;  // the file the controller and the fit take
  const PatientIdentification id = identify_srpar_patient(rc, PatientIdentificationOptions{});
  print("C_plat file 4.5, plant 3.5", id);
  EXPECT_FALSE(id.ok);
  ASSERT_EQ(id.modes.size(), 2u);
  const AnkleModeIdentification& passive = id.modes[1];
  EXPECT_FALSE(passive.ok);
  EXPECT_NE(passive.why.find("the platform file's C_plat (4.5)"), std::string::npos) << passive.why;
  EXPECT_NE(passive.why.find("is the platform's damping its file's?"), std::string::npos);
  // The resistive ankle (C_h 5) keeps a positive damping, 1 N m s/rad short of its own.
  EXPECT_TRUE(id.modes[0].ok) << id.modes[0].why;
  EXPECT_NEAR(id.modes[0].damping.value, 4.0, 0.2);
}

TEST(PatientIdentification, TheFileItWritesIsAPatientFile) {
  const config::RunConfig rc = base_run();
  const PatientIdentificationOptions o;
  const PatientIdentification id = identify_srpar_patient(rc, o);
  ASSERT_TRUE(id.ok);
  const std::string text = patient_identification_yaml(id, rc, o);
  EXPECT_EQ(text.rfind(kPatientIdentificationMarker, 0), 0u);
  const std::string path = ::testing::TempDir() + "/measured_patient.yaml";
  std::ofstream(path) << text;
  const config::PatientFile f = config::load_patient(path, rc.sample_time());
  EXPECT_EQ(f.patient.name, rc.srpar->patient.name);
  for (OperationMode m : kAllOperationModes) {
    const AnkleImpedance& got = f.patient.mode(m);
    const AnkleImpedance& want = id.measured.mode(m);
    // Written to 6 digits.
    EXPECT_NEAR(got.stiffness, want.stiffness, 1e-5 * want.stiffness);
    EXPECT_NEAR(got.inertia, want.inertia, 1e-5 * want.inertia);
    EXPECT_NEAR(got.damping, want.damping, 1e-5 * want.damping);
  }
  // The fixed mode and the rest are the run's patient file's, exactly.
  EXPECT_EQ(f.patient.mode(OperationMode::kFixed).stiffness,
            rc.srpar->patient.mode(OperationMode::kFixed).stiffness);
  EXPECT_EQ(f.patient.transition_matrix, rc.srpar->patient.transition_matrix);
  EXPECT_EQ(f.patient.push_rate, rc.srpar->patient.push_rate);
  EXPECT_EQ(f.patient.lower_limits.damping, rc.srpar->patient.lower_limits.damping);
}

}  // namespace
}  // namespace seactl::experiments
