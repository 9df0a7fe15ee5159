// Every number of the platform, patient, joint and payload files has a two-sided physical range
// (the loaders say why each bound holds): a value just outside either bound is refused at load,
// naming the file, the key and the range. Table-driven over every numeric key of those files.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

#include "seactl/config/patient.h"
#include "seactl/config/prescription.h"
#include "seactl/config/rotary_joint.h"
#include "seactl/config/run_config.h"
#include "seactl/config/srpar_platform.h"

namespace seactl::config {
namespace {

enum class FileKind { kPlatform, kPatient, kPrescription, kJoint, kPayload };

struct Bound {
  FileKind kind;
  const char* key;  // dotted key path
  double lo;        // the range's ends as the loader states them
  double hi;
  bool lo_open;  // (lo, ...: lo itself is refused
  bool integer;  // an integer key (counts, bits)
};

const char* file_of(FileKind k) {
  switch (k) {
    case FileKind::kPlatform:
      return "srpar/platform.yaml";
    case FileKind::kPatient:
      return "srpar/patients/table1_subject.yaml";
    case FileKind::kPrescription:
      return "srpar/prescriptions/table1_subject.yaml";
    case FileKind::kJoint:
      return "fourbythree/joint1.yaml";
    case FileKind::kPayload:
      return "fourbythree/payloads/disk_5kg.yaml";
  }
  return "";
}

constexpr FileKind P = FileKind::kPlatform;
constexpr FileKind H = FileKind::kPatient;
constexpr FileKind R = FileKind::kPrescription;
constexpr FileKind J = FileKind::kJoint;
constexpr FileKind L = FileKind::kPayload;

// The table is the specification; the loaders carry the physical reasoning of every bound.
const Bound kBounds[] = {
    {P, "sample_time", 1e-5, 0.1, false, false},
    {P, "transmission.pulley_ratio", 0.1, 10.0, false, false},
    {P, "transmission.screw_lead", 0.0005, 0.05, false, false},
    {P, "transmission.jacobian", 0.005, 0.5, false, false},
    {P, "transmission.nut_mass", 0.0, 10.0, false, false},
    {P, "transmission.nut_damping", 0.0, 1e5, false, false},
    {P, "transmission.pulley_inertia", 0.0, 1e-2, false, false},
    {P, "transmission.pulley_damping", 0.0, 0.1, false, false},
    {P, "motor.inertia", 1e-8, 1e-2, false, false},
    {P, "motor.damping", 0.0, 0.1, false, false},
    {P, "motor.torque_constant", 1e-3, 5.0, false, false},
    {P, "motor.winding.resistance", 1e-3, 1e3, false, false},
    {P, "motor.winding.inductance", 1e-7, 1.0, false, false},
    {P, "motor.winding.rated_current", 0.01, 100.0, false, false},
    {P, "motor.winding.thermal_time_constant", 0.1, 3600.0, false, false},
    {P, "spring.stiffness", 1e3, 1e7, false, false},
    {P, "platform.inertia", 1e-5, 1.0, false, false},
    {P, "platform.damping", 0.0, 100.0, false, false},
    {P, "drive.velocity_kp", 0.0, 1e3, true, false},
    {P, "drive.velocity_ki", 0.0, 1e6, false, false},
    {P, "drive.current_limit", 0.0, 100.0, true, false},
    {P, "drive.max_speed", 0.0, 1e4, true, false},
    {P, "drive.quick_stop_deceleration", 0.0, 1e6, true, false},
    {P, "drive.profile_acceleration", 1.0, 4.5e8, false, false},
    {P, "drive.rig_loops.supply_voltage", 1.0, 100.0, false, false},
    {P, "drive.rig_loops.velocity_loop_rate", 1.0, 1e5, false, false},
    {P, "drive.rig_loops.current_loop_rate", 1.0, 1e6, false, false},
    {P, "drive.rig_loops.current_kp", 0.0, 100.0, true, false},
    {P, "drive.rig_loops.current_ki", 0.0, 1e7, false, false},
    {P, "drive.rig_loops.velocity_kp", 0.0, 100.0, true, false},
    {P, "drive.rig_loops.velocity_ki", 0.0, 1e5, false, false},
    {P, "drive.rig_loops.velocity_filter", 0.0, 500.0, true, false},  // Nyquist of 1 kHz
    {P, "sensors.motor_encoder.counts_per_rev", 4, 4294967296.0, false, true},
    {P, "sensors.spring_potentiometer.supply_voltage", 0.5, 30.0, false, false},
    {P, "sensors.spring_potentiometer.travel", 1e-4, 0.2, false, false},
    {P, "sensors.spring_potentiometer.taper_base", 1.0, 1e6, true, false},
    {P, "sensors.spring_potentiometer.adc_bits", 8, 24, false, true},
    {H, "modes.fixed.inertia", 0.0, 100.0, true, false},
    {H, "modes.fixed.damping", 0.0, 1e6, false, false},
    {H, "modes.fixed.stiffness", 0.0, 1e6, false, false},
    {H, "modes.resistive.inertia", 0.0, 100.0, true, false},
    {H, "modes.resistive.damping", 0.0, 1e6, false, false},
    {H, "modes.resistive.stiffness", 0.0, 1e6, false, false},
    {H, "modes.passive.inertia", 0.0, 100.0, true, false},
    {H, "modes.passive.damping", 0.0, 1e6, false, false},
    {H, "modes.passive.stiffness", 0.0, 1e6, false, false},
    {H, "lower_limits.inertia", 0.0, 100.0, false, false},
    {H, "lower_limits.damping", 0.0, 1e6, false, false},
    {H, "lower_limits.stiffness", 0.0, 1e6, false, false},
    {R, "range_of_motion.lower", -1.5707963267948966, 0.0, false, false},  // [-pi/2, 0)
    {R, "range_of_motion.upper", 0.0, 1.5707963267948966, true, false},
    {R, "max_interaction_torque", 0.0, 150.0, true, false},
    {R, "max_ankle_speed", 0.0, 50.0, true, false},
    {R, "impedance.stiffness", 0.0, 1e3, false, false},
    {R, "impedance.damping", 0.0, 100.0, false, false},
    {R, "virtual_wall.margin", 0.0, 0.5, true, false},
    {R, "virtual_wall.stiffness", 0.0, 1e3, true, false},
    {H, "mode_detector.cutoff_frequency", 0.0, 500.0, true, false},
    {H, "mode_detector.fixed_max_velocity", 0.0, 50.0, true, false},
    {H, "mode_detector.resistive_max_velocity", 0.0, 50.0, true, false},
    {H, "mode_detector.angle_threshold", 0.0, 1.5707963267948966, true, false},
    {H, "mode_detector.dwell_time", 0.0, 10.0, false, false},
    {H, "push_rate.resistive", 0.0, 1e4, false, false},
    {H, "push_rate.passive", 0.0, 1e4, false, false},
    {J, "sample_time", 1e-5, 0.1, false, false},
    {J, "motor.inertia", 1e-3, 100.0, false, false},
    {J, "motor.viscous_friction", 0.0, 500.0, false, false},
    {J, "motor.coulomb_friction", 0.0, 500.0, false, false},
    {J, "spring.stiffness", 10.0, 1e5, false, false},
    {J, "spring.damping", 0.0, 100.0, false, false},
    {J, "backlash", 0.0, 0.5, false, false},
    {J, "drive.max_torque", 0.0, 500.0, true, false},
    {J, "drive.gear_ratio", 1.0, 1000.0, false, false},
    {J, "drive.motor_rated_torque", 1e-3, 100.0, false, false},
    {J, "drive.motor_torque_constant", 1e-3, 5.0, false, false},
    {J, "drive.motor_thermal_time_constant", 1.0, 3600.0, false, false},
    {J, "sensors.motor_encoder.counts_per_rev", 4, 4294967296.0, false, true},
    {J, "sensors.link_encoder.counts_per_rev", 4, 4294967296.0, false, true},
    {L, "mass", 0.0, 20.0, false, false},
    {L, "axis_inertia", 0.0, 5.0, false, false},  // mass (5 kg) x (1 m)^2
};

std::string text_of(double v, bool integer) {
  if (integer) return std::to_string(static_cast<long long>(v));
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

/// The file with `key` set to `value`, loaded by its own parser.
void load_with(FileKind kind, const std::string& key, const std::string& value) {
  const std::string label = std::string(SEACTL_CONFIG_DIR) + "/" + file_of(kind);
  YAML::Node root = YAML::LoadFile(label);
  YAML::Node n;
  n.reset(root);
  std::string rest = key;
  for (std::size_t dot; (dot = rest.find('.')) != std::string::npos; rest = rest.substr(dot + 1)) {
    YAML::Node child = n[rest.substr(0, dot)];
    ASSERT_TRUE(child.IsMap()) << key;
    n.reset(child);
  }
  ASSERT_TRUE(n[rest].IsScalar()) << key << " is not a number of " << file_of(kind);
  n[rest] = value;
  const Node parsed = Node::parse(YAML::Dump(root), label);
  switch (kind) {
    case FileKind::kPlatform:
      parse_srpar_platform(parsed);
      break;
    case FileKind::kPatient:
      parse_patient(parsed, 0.001);
      break;
    case FileKind::kPrescription:
      parse_prescription(parsed);
      break;
    case FileKind::kJoint:
      parse_rotary_joint(parsed);
      break;
    case FileKind::kPayload:
      parse_payload(parsed);
      break;
  }
}

void expect_refused(const Bound& b, const std::string& text) {
  try {
    load_with(b.kind, b.key, text);
    ADD_FAILURE() << file_of(b.kind) << ": " << b.key << " = " << text << " was accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_TRUE(e.file().ends_with(file_of(b.kind))) << e.file();
    EXPECT_EQ(e.key_path(), b.key) << what;
    EXPECT_NE(what.find(file_of(b.kind)), std::string::npos) << what;
    EXPECT_NE(what.find(b.key), std::string::npos) << what;
    // The message states the two-sided range it expected.
    EXPECT_NE(what.find(b.integer ? "expected an integer in [" : "expected a finite number in "),
              std::string::npos)
        << what;
    EXPECT_NE(what.find(", "), std::string::npos) << what;
  }
}

class PhysicalRange : public ::testing::TestWithParam<Bound> {};

TEST_P(PhysicalRange, BothSidesAreRefusedNamingFileKeyAndRange) {
  const Bound& b = GetParam();
  // Below: half of a positive lower bound, the bound itself when it is open, just below 0, or
  // 1 % beyond a negative one.
  const double below = b.lo > 0.0   ? (b.lo_open ? b.lo : (b.integer ? b.lo - 1 : 0.5 * b.lo))
                       : b.lo < 0.0 ? (b.lo_open ? b.lo : 1.01 * b.lo)
                                    : (b.lo_open ? 0.0 : -1e-6);
  expect_refused(b, text_of(below, b.integer));
  // Above: 1 % past the upper bound (one past it for an integer), and an absurd 1e300.
  expect_refused(b, text_of(b.integer ? b.hi + 1 : 1.01 * b.hi, b.integer));
  expect_refused(b, "1e300");
}

INSTANTIATE_TEST_SUITE_P(EveryKey, PhysicalRange, ::testing::ValuesIn(kBounds),
                         [](const ::testing::TestParamInfo<Bound>& p) {
                           std::string n = std::string(file_of(p.param.kind)) + "_" + p.param.key;
                           for (char& c : n) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return n;
                         });

TEST(PhysicalRange, ATableCoversEveryNumberOfTheFiles) {
  // Every scalar of the four files that parses as a number is in kBounds: a new key cannot
  // arrive without its range being tested.
  for (FileKind k : {P, H, J, L}) {
    const YAML::Node root = YAML::LoadFile(std::string(SEACTL_CONFIG_DIR) + "/" + file_of(k));
    std::vector<std::pair<std::string, YAML::Node>> todo = {{"", root}};
    while (!todo.empty()) {
      auto [prefix, n] = todo.back();
      todo.pop_back();
      if (n.IsMap()) {
        for (const auto& kv : n) {
          todo.emplace_back(prefix + (prefix.empty() ? "" : ".") + kv.first.as<std::string>(),
                            kv.second);
        }
      } else if (n.IsScalar() && prefix != "transition_matrix") {
        double v = 0.0;
        std::istringstream in(n.Scalar());
        if (!(in >> v) || !in.eof()) continue;  // a word: a name, a model, a file
        bool covered = false;
        for (const Bound& b : kBounds) covered = covered || (b.kind == k && prefix == b.key);
        EXPECT_TRUE(covered) << file_of(k) << ": " << prefix << " has no range in the table";
      }
    }
  }
}

TEST(PhysicalRange, CoulombFrictionTheDriveCannotOvercomeIsRefused) {
  try {
    load_with(FileKind::kJoint, "motor.coulomb_friction", "40.0");  // = drive.max_torque
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key_path(), "motor.coulomb_friction") << e.what();
    EXPECT_NE(std::string(e.what()).find("below drive.max_torque"), std::string::npos) << e.what();
  }
}

TEST(PhysicalRange, AnInertiaWithoutMassIsRefused) {
  const std::string file = std::string(SEACTL_CONFIG_DIR) + "/fourbythree/payloads/no_payload.yaml";
  std::string text = "name: ghost\nmass: 0.0\naxis_inertia: 0.1\n";
  try {
    parse_payload(Node::parse(text, file));
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key_path(), "axis_inertia") << e.what();
    EXPECT_NE(std::string(e.what()).find("at most mass x (1 m)^2"), std::string::npos) << e.what();
  }
}

TEST(PhysicalRange, EveryShippedFileLoads) {
  // Every run file (it loads its platform or joint, patient, URDF, payloads, gains, filters).
  std::size_t runs = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(SEACTL_CONFIG_DIR)) {
    const std::string name = e.path().filename().string();
    if (name.starts_with("run_") && name.ends_with(".yaml")) {
      EXPECT_NO_THROW(load_run_config(e.path())) << e.path();
      ++runs;
    }
    if (e.path().parent_path().filename() == "payloads") {
      EXPECT_NO_THROW(load_payload(e.path())) << e.path();
    }
  }
  EXPECT_GE(runs, 10u);
}

// Issue 24: the drive's peak current may equal the winding's rated current (5.77 A), not fall
// below it: the boundary itself loads, a hundredth of an ampere below is refused.
TEST(PhysicalRange, ADriveCurrentLimitAtTheRatedCurrentLoadsAndBelowItIsRefused) {
  EXPECT_NO_THROW(load_with(FileKind::kPlatform, "drive.current_limit", "5.77"));
  try {
    load_with(FileKind::kPlatform, "drive.current_limit", "5.76");
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key_path(), "drive.current_limit") << e.what();
    EXPECT_NE(std::string(e.what()).find(">= motor.winding.rated_current"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace seactl::config
