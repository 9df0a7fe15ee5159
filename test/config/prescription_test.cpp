// The therapist's prescription (issue 22, item 2): the shipped files load with their numbers,
// and a prescription that is not narrower than the device on either side, that lacks a key,
// carries an unknown one, is written for another patient or that a run's reference would leave
// is refused at load, naming the file, the field and what was expected (the device's value
// beside the one given). The two-sided physical range of every number is physical_ranges_test's.
#include <gtest/gtest.h>

#include <string>

#include "../support/config_sandbox.h"
#include "seactl/config/run_config.h"

namespace seactl::config {
namespace {

constexpr const char* kRx = "srpar/prescriptions/table1_subject.yaml";
constexpr const char* kRun = "srpar/run_default.yaml";

TEST(Prescription, TheShippedOnesLoadIntoTheSupervisorAndTheLaw) {
  for (const char* run : {"/srpar/run_default.yaml", "/srpar/run_hinf.yaml"}) {
    const RunConfig rc = load_run_config(std::string(SEACTL_CONFIG_DIR) + run);
    const Prescription& p = rc.srpar->prescription;
    EXPECT_EQ(p.patient, rc.srpar->patient.name) << run;
    EXPECT_DOUBLE_EQ(p.angle_lower, -0.30);
    EXPECT_DOUBLE_EQ(p.angle_upper, 0.30);
    EXPECT_DOUBLE_EQ(p.max_interaction_torque, 20.0);
    EXPECT_DOUBLE_EQ(p.max_ankle_speed, 2.0);
    EXPECT_DOUBLE_EQ(p.wall_margin, 0.08);
    EXPECT_DOUBLE_EQ(p.wall_stiffness, 80.0);
    // The impedance law's K_v, B_v come from the prescription, its torque limited to the
    // prescribed one, and the wall reaches the controller.
    const SrparControllerParams& c = rc.controller.srpar;
    EXPECT_DOUBLE_EQ(c.impedance.gains.stiffness, 15.0);
    EXPECT_DOUBLE_EQ(c.impedance.gains.damping, 0.0);
    EXPECT_DOUBLE_EQ(c.impedance.effort_limit, 20.0);
    EXPECT_DOUBLE_EQ(c.wall.margin, 0.08);
    EXPECT_DOUBLE_EQ(c.wall.lower, -0.30);
    // The prescription is one of the run's inputs (under its hash, never overwritten).
    bool listed = false;
    for (const auto& f : rc.input_files)
      listed |= f.string().ends_with("table1_subject.yaml") &&
                f.string().find("prescriptions") != std::string::npos;
    EXPECT_TRUE(listed) << run;
  }
}

struct Refusal {
  const char* name;
  const char* file;  // edited, relative to config/
  const char* from;
  const char* to;
  const char* error_file;  // the file the error names (a suffix)
  const char* key;         // the key path it names
  const char* expected1;   // substrings of the message
  const char* expected2;
};

// Each case edits one line of a shipped file; the run file is loaded.
const Refusal kRefusals[] = {
    // Narrower than the device on both sides: equal to the URDF's is refused, beyond it too.
    {"lower edge at the URDF's", kRx, "  lower: -0.30\n", "  lower: -0.35\n", kRx,
     "range_of_motion.lower", "the URDF lower limit -0.35 rad", "got '-0.35'"},
    {"lower edge beyond the URDF's", kRx, "  lower: -0.30\n", "  lower: -0.4\n", kRx,
     "range_of_motion.lower", "the URDF lower limit -0.35 rad", "got '-0.4'"},
    {"upper edge at the URDF's", kRx, "  upper: 0.30\n", "  upper: 0.35\n", kRx,
     "range_of_motion.upper", "the URDF upper limit 0.35 rad", "got '0.35'"},
    {"upper edge beyond the URDF's", kRx, "  upper: 0.30\n", "  upper: 0.5\n", kRx,
     "range_of_motion.upper", "the URDF upper limit 0.35 rad", "got '0.5'"},
    {"torque at the URDF effort", kRx, "max_interaction_torque: 20.0\n",
     "max_interaction_torque: 48.0\n", kRx, "max_interaction_torque", "the URDF effort 48 N m",
     "got '48.0'"},
    {"torque above the URDF effort", kRx, "max_interaction_torque: 20.0\n",
     "max_interaction_torque: 60.0\n", kRx, "max_interaction_torque", "the URDF effort 48 N m",
     "got '60.0'"},
    {"speed at the URDF velocity", kRx, "max_ankle_speed: 2.0\n", "max_ankle_speed: 3.47\n", kRx,
     "max_ankle_speed", "the URDF velocity 3.47 rad/s", "got '3.47'"},
    {"speed above the URDF velocity", kRx, "max_ankle_speed: 2.0\n", "max_ankle_speed: 5.0\n", kRx,
     "max_ankle_speed", "the URDF velocity 3.47 rad/s", "got '5.0'"},
    // Out of the physical range (a sign the wrong way round is the classic).
    {"lower edge on the positive side", kRx, "  lower: -0.30\n", "  lower: 0.1\n", kRx,
     "range_of_motion.lower", "below neutral (0)", "got '0.1'"},
    {"upper edge on the negative side", kRx, "  upper: 0.30\n", "  upper: -0.1\n", kRx,
     "range_of_motion.upper", "above neutral (0)", "got '-0.1'"},
    {"negative torque", kRx, "max_interaction_torque: 20.0\n", "max_interaction_torque: -5\n", kRx,
     "max_interaction_torque", "(0, 150]", "got '-5'"},
    {"speed not a number", kRx, "max_ankle_speed: 2.0\n", "max_ankle_speed: fast\n", kRx,
     "max_ankle_speed", "(0, 50]", "got 'fast'"},
    {"infinite wall stiffness", kRx, "  stiffness: 80.0 ", "  stiffness: .inf ", kRx,
     "virtual_wall.stiffness", "(0, 1000]", ""},
    // The wall's own consistency and the spring's.
    {"margins overlap", kRx, "  margin: 0.08 ", "  margin: 0.3 ", kRx, "virtual_wall.margin",
     "below half the range of motion (0.3 rad)", "got '0.3'"},
    {"wall torque at the edge above the prescribed torque", kRx, "  stiffness: 80.0 ",
     "  stiffness: 600.0 ", kRx, "virtual_wall.stiffness", "stiffness x margin / 2 = 24 N m",
     "below max_interaction_torque (20 N m)"},
    {"wall stiffer than a third of the spring", kRx, "  stiffness: 80.0 ", "  stiffness: 82.0 ",
     kRx, "virtual_wall.stiffness", "(97 N m/rad)", "K_s J^2 / 3 = 96 N m/rad"},
    // Missing and unknown keys.
    {"missing speed", kRx, "max_ankle_speed: 2.0\n", "", kRx, "max_ankle_speed", "missing", ""},
    {"missing wall margin", kRx,
     "  margin: 0.08          # m [rad]: the wall begins at +-0.22 rad, beyond the exercise's "
     "0.2\n",
     "", kRx, "virtual_wall.margin", "missing", ""},
    {"misspelt section", kRx, "virtual_wall:\n", "virtual_wal:\n", kRx, "virtual_wal",
     "unknown key", ""},
    {"unknown key", kRx, "max_ankle_speed: 2.0\n", "max_ankle_speed: 2.0\nmax_angle: 0.3\n", kRx,
     "max_angle", "unknown key", ""},
    {"impedance left in the patient file", "srpar/patients/table1_subject.yaml",
     "mode_detector:  #", "impedance:\n  stiffness: 15.0\n  damping: 0.0\nmode_detector:  #",
     "srpar/patients/table1_subject.yaml", "impedance", "unknown key", ""},
    {"another patient's prescription", kRx, "patient: table1_subject ", "patient: second_subject ",
     kRx, "patient", "the run's patient 'table1_subject'", "got 'second_subject'"},
    {"run file without a prescription", kRun, "prescription: prescriptions/table1_subject.yaml", "",
     kRun, "prescription", "missing", ""},
    {"prescription file missing", kRun, "prescriptions/table1_subject.yaml",
     "prescriptions/nobody.yaml", "prescriptions/nobody.yaml", "", "cannot open", ""},
    // A run whose reference asks for what the supervisor would stop.
    {"trajectory beyond the range of motion", kRx, "  upper: 0.30\n", "  upper: 0.19\n", kRun,
     "controller.reference.trajectory", "within the prescription's range of motion [-0.3, 0.19]",
     ""},
    {"force reference above the prescribed torque", kRun,
     "    type: impedance\n    trajectory:             # desired ankle angle [rad]\n"
     "      type: sine\n      amplitude: 0.2\n      frequency: 0.25",
     "    type: force\n    force:\n      type: constant\n      value: 700.0", kRun,
     "controller.reference.force", "max_interaction_torque / J = 666.667 N (20 N m)", "got"},
};

class PrescriptionRefused : public ::testing::TestWithParam<Refusal> {};

TEST_P(PrescriptionRefused, AtLoadNamingFileFieldAndExpected) {
  const Refusal& r = GetParam();
  test::ConfigSandbox box;
  box.replace(r.file, r.from, r.to);
  try {
    load_run_config(box.path(kRun));
    ADD_FAILURE() << r.name << ": accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_TRUE(e.file().ends_with(r.error_file)) << r.name << ": " << what;
    if (*r.key) {
      EXPECT_EQ(e.key_path(), r.key) << r.name << ": " << what;
    }
    EXPECT_NE(what.find(r.expected1), std::string::npos) << r.name << ": " << what;
    EXPECT_NE(what.find(r.expected2), std::string::npos) << r.name << ": " << what;
  }
}

INSTANTIATE_TEST_SUITE_P(Prescription, PrescriptionRefused, ::testing::ValuesIn(kRefusals),
                         [](const auto& p) {
                           std::string n = p.param.name;
                           for (char& c : n) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return n;
                         });

TEST(Prescription, JustInsideTheDeviceOnBothSidesIsAccepted) {
  // The checks are strict at the device's value, not beyond it: 1 mrad, 0.1 N m and
  // 0.01 rad/s inside the URDF load (the wall at the edge stays under the torque).
  test::ConfigSandbox box;
  box.replace(kRx, "  lower: -0.30\n", "  lower: -0.349\n");
  box.replace(kRx, "  upper: 0.30\n", "  upper: 0.349\n");
  box.replace(kRx, "max_interaction_torque: 20.0\n", "max_interaction_torque: 47.9\n");
  box.replace(kRx, "max_ankle_speed: 2.0\n", "max_ankle_speed: 3.46\n");
  box.replace(kRx, "  stiffness: 80.0 ", "  stiffness: 81.0 ");  // 15 + 81 = K_s J^2 / 3
  const RunConfig rc = load_run_config(box.path(kRun));
  EXPECT_DOUBLE_EQ(rc.srpar->prescription.angle_lower, -0.349);
  EXPECT_DOUBLE_EQ(rc.srpar->prescription.max_ankle_speed, 3.46);
}

}  // namespace
}  // namespace seactl::config
