// Issue 23, item 5: say what is used. A ConfigTrace records every value the loaders read (the
// file, the key, the value as read, the unit, and whether it is the loader's default), which
// `seactl check-config --print` lists; a value inside its admissible range but implausible for
// its unit loads with a warning that names the unit expected (a stiffness in N m/deg, an angle
// in degrees). The shipped files load without a warning.
#include "seactl/config/config_trace.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "../support/config_sandbox.h"
#include "seactl/config/config_node.h"
#include "seactl/config/patient.h"
#include "seactl/config/run_config.h"

namespace seactl::config {
namespace {

const ConfigRead* find(const std::vector<ConfigRead>& reads, const std::string& key) {
  for (const ConfigRead& r : reads) {
    if (r.key == key) return &r;
  }
  return nullptr;
}

TEST(ConfigTrace, RecordsEachValueWithItsFileUnitAndWhetherItIsTheDefault) {
  const Node n = Node::parse(
      "a:\n  k: 15.0\n  words: passive\n  list: [1, 2, 3]\n  on: true\n  n: 7\n", "f.yaml");
  ConfigTrace trace;
  const Node a = n.at("a");
  EXPECT_EQ(a.number("k", Range::positive("N m/rad")), 15.0);
  EXPECT_EQ(a.number_or("missing", 2.5, Range::positive("s, at most a day")), 2.5);
  EXPECT_EQ(a.choice("words", {"fixed", "passive"}), "passive");
  EXPECT_EQ(a.numbers("list", 3, Range::any("rad")).size(), 3u);
  EXPECT_TRUE(a.boolean("on"));
  EXPECT_EQ(a.integer("n", 0, 10), 7);
  EXPECT_EQ(a.number("k", Range::positive("N m/rad")), 15.0);  // read twice: listed once
  const std::vector<ConfigRead> r = trace.reads();
  ASSERT_EQ(r.size(), 6u);
  EXPECT_EQ(r[0].file, "f.yaml");
  EXPECT_EQ(r[0].key, "a.k");
  EXPECT_EQ(r[0].value, "15");
  EXPECT_EQ(r[0].unit, "N m/rad");
  EXPECT_FALSE(r[0].defaulted);
  EXPECT_EQ(r[1].key, "a.missing");
  EXPECT_EQ(r[1].value, "2.5");
  EXPECT_EQ(r[1].unit, "s");  // the unit alone, not the range's explanation
  EXPECT_TRUE(r[1].defaulted);
  EXPECT_EQ(r[2].value, "passive");
  EXPECT_EQ(r[3].key, "a.list");  // a list is one entry, not one per element
  EXPECT_EQ(r[3].value, "[1, 2, 3]");
  EXPECT_EQ(r[4].value, "true");
  EXPECT_EQ(r[5].value, "7");
}

TEST(ConfigTrace, RecordsNothingWithoutATraceAndStopsWithIt) {
  const Node n = Node::parse("k: 1.0\n", "f.yaml");
  n.number("k", Range::positive(""));  // no trace alive: nothing to record into
  std::vector<ConfigRead> after;
  {
    ConfigTrace trace;
    n.number("k", Range::positive(""));
    after = trace.reads();
  }
  EXPECT_EQ(after.size(), 1u);
  ConfigTrace fresh;
  EXPECT_TRUE(fresh.reads().empty());
}

TEST(ConfigTrace, TheRunFileListsTheModelFilesAndTheUrdfLimits) {
  ConfigTrace trace;
  const RunConfig rc = load_run_config(std::string(SEACTL_CONFIG_DIR) + "/srpar/run_default.yaml");
  const std::vector<ConfigRead> r = trace.reads();
  const ConfigRead* kv = find(r, "impedance.stiffness");
  ASSERT_NE(kv, nullptr);
  EXPECT_NE(kv->file.find("prescriptions/table1_subject.yaml"), std::string::npos);
  EXPECT_EQ(kv->value, "15");
  EXPECT_EQ(kv->unit, "N m/rad");
  const ConfigRead* lower = find(r, "joint[@name='ankle']/limit@lower");
  ASSERT_NE(lower, nullptr);
  EXPECT_NE(lower->file.find("srpar.urdf"), std::string::npos);
  EXPECT_EQ(std::stod(lower->value), rc.srpar->ankle.lower);
  const ConfigRead* offset = find(r, "controller.reference.trajectory.offset");
  ASSERT_NE(offset, nullptr);
  EXPECT_TRUE(offset->defaulted);
}

TEST(ConfigWarnings, AStiffnessInNmPerDegreeIsNamedWithTheUnitExpected) {
  test::ConfigSandbox box;
  // 12 N m/rad written in N m/deg: 0.21.
  box.replace("srpar/prescriptions/table1_subject.yaml", "  stiffness: 15.0       # K_v",
              "  stiffness: 0.21       # K_v");
  const RunConfig rc = load_run_config(box.path("srpar/run_default.yaml"));
  ASSERT_EQ(rc.warnings.size(), 1u);
  const ConfigWarning& w = rc.warnings[0];
  EXPECT_NE(w.file.find("prescriptions/table1_subject.yaml"), std::string::npos);
  EXPECT_EQ(w.key, "impedance.stiffness");
  EXPECT_NE(w.message.find("0.21 N m/rad is implausible (expected N m/rad)"), std::string::npos)
      << w.message;
  EXPECT_NE(w.message.find("N m/deg?"), std::string::npos) << w.message;
  EXPECT_EQ(rc.srpar->prescription.impedance.stiffness, 0.21);  // loaded as given, not clamped
}

TEST(ConfigWarnings, ZeroAndTheShippedValuesArePlausible) {
  test::ConfigSandbox box;
  box.replace("srpar/prescriptions/table1_subject.yaml", "  stiffness: 15.0       # K_v",
              "  stiffness: 0.0       # K_v");
  EXPECT_TRUE(load_run_config(box.path("srpar/run_default.yaml")).warnings.empty());
  // Every shipped run file: no warning.
  for (const char* rig : {"srpar", "fourbythree"}) {
    for (const auto& e :
         std::filesystem::directory_iterator(std::string(SEACTL_CONFIG_DIR) + "/" + rig)) {
      const std::string name = e.path().filename().string();
      if (!name.starts_with("run_") || e.path().extension() != ".yaml") continue;
      const RunConfig rc = load_run_config(e.path());
      EXPECT_TRUE(rc.warnings.empty()) << name << ": " << rc.warnings.front().message;
    }
  }
}

TEST(ConfigWarnings, AnAngleOfMoreThanATurnIsTakenForDegrees) {
  const Node n = Node::parse("a: 30\nb: 0.5\nc: -7\n", "angles.yaml");
  take_warnings();
  n.number("a", Range::any("rad"));
  n.number("b", Range::any("rad"));
  n.number("c", Range::any("rad, within the device's travel"));
  n.number("a", Range::any("s"));  // not an angle
  const std::vector<ConfigWarning> w = take_warnings();
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0].key, "a");
  EXPECT_NE(w[0].message.find("30 rad is implausible"), std::string::npos) << w[0].message;
  EXPECT_NE(w[0].message.find("degrees?"), std::string::npos);
  EXPECT_EQ(w[1].key, "c");
  EXPECT_TRUE(take_warnings().empty());  // taken
}

TEST(ConfigWarnings, ThePatientsStiffnessLikewise) {
  // The patient file alone (it is an input of the gain design: the run file would refuse the
  // shipped table for another patient before anything else).
  test::ConfigSandbox box;
  box.replace("srpar/patients/table1_subject.yaml", "    stiffness: 20.0", "    stiffness: 0.35");
  take_warnings();
  load_patient(box.path("srpar/patients/table1_subject.yaml"), 1e-3);
  const std::vector<ConfigWarning> w = take_warnings();
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].key, "modes.passive.stiffness");
  EXPECT_NE(w[0].message.find("N m/deg?"), std::string::npos);
}

}  // namespace
}  // namespace seactl::config
