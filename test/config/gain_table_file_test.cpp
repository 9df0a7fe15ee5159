// A gain table's bookkeeping (its convergence and mean_square_stability blocks) is checked as
// strictly as its gains: keys once each, none unknown, every number in the range the design
// writes (issue 22: `iterations: banana` or `full_radius: -7` loaded). A design file's
// `platform:` and `patient:`, which a run replaces by its own, are read and checked too.
#include <gtest/gtest.h>

#include <string>

#include "../support/config_sandbox.h"
#include "seactl/config/run_config.h"

namespace seactl::config {
namespace {

struct Edit {
  const char* name;
  const char* file;  // file edited, relative to config/
  const char* from;  // text replaced (once in the file)
  const char* to;
  const char* run;   // run file loaded
  const char* key;   // key path the error must name
  const char* says;  // a phrase of the explanation
};

void PrintTo(const Edit& e, std::ostream* os) { *os << e.name; }

constexpr const char* kTable = "srpar/gains_rrdmjls.yaml";
constexpr const char* kRigTable = "srpar/gains_rrdmjls_rig.yaml";
constexpr const char* kPaper = "srpar/run_paper.yaml";
constexpr const char* kDefault = "srpar/run_default.yaml";

const Edit kTableEdits[] = {
    {"iterations banana", kTable, "iterations: 23593", "iterations: banana", kPaper,
     "convergence.iterations", "expected an integer in [1, 100000000], got 'banana'"},
    {"full radius -7", kTable, "full_radius: 0.999999999999995", "full_radius: -7", kPaper,
     "mean_square_stability.full_radius", "from the reduced radius to 1"},
    {"removed states nan", kTable, "removed_states: 1", "removed_states: .nan", kPaper,
     "mean_square_stability.removed_states", "expected an integer in [0, 4], got '.nan'"},
    {"duplicate key in convergence", kTable, "  iterations: 23593\n",
     "  iterations: 23593\n  iterations: 23593\n", kPaper, "convergence.iterations", "given twice"},
    {"unknown key in convergence", kTable, "  iterations: 23593\n",
     "  iterations: 23593\n  speed: fast\n", kPaper, "convergence.speed", "unknown key"},
    {"duplicate key in mean_square_stability", kTable, "  removed_states: 1",
     "  removed_states: 1\n  removed_states: 1", kPaper, "mean_square_stability.removed_states",
     "given twice"},
    {"unknown key in mean_square_stability", kTable, "  removed_states: 1",
     "  removed_states: 1\n  delayed_radius: 0.5", kPaper, "mean_square_stability.delayed_radius",
     "unknown key"},
    {"final change beyond the tolerance", kTable, "final_relative_change: 9.9944685370886981e-13",
     "final_relative_change: 1e308", kPaper, "convergence.final_relative_change",
     "below the tolerance (converged)"},
    {"tolerance nan", kTable, "tolerance: 9.9999999999999998e-13", "tolerance: .nan", kPaper,
     "convergence.tolerance", "in (0, 1) [relative]"},
    {"rig table: removed states beyond its states", kRigTable, "removed_states: 0",
     "removed_states: 9", kDefault, "mean_square_stability.removed_states",
     "expected an integer in [0, 5]"},
    {"rig table: full radius not the reduced one", kRigTable, "full_radius: 0.96900310730962369",
     "full_radius: 0.5", kDefault, "mean_square_stability.full_radius",
     "the reduced radius (no state removed)"},
    {"rig table: iterations negative", kRigTable, "iterations: 274", "iterations: -274", kDefault,
     "convergence.iterations", "expected an integer in [1, 100000000]"},
    {"rig table: unknown key in convergence", kRigTable, "  iterations: 274\n",
     "  iterations: 274\n  note: x\n", kDefault, "convergence.note", "unknown key"},
    // The design file's platform and patient, replaced at run time by the run's own.
    {"rig design names another patient", "srpar/design_rrdmjls_rig.yaml",
     "patient: patients/table1_subject.yaml", "patient: patients/second_subject.yaml", kDefault,
     "patient", "whose modes or transition matrix differ from the run's patient"},
};

class GainTableBookkeeping : public ::testing::TestWithParam<Edit> {};

TEST_P(GainTableBookkeeping, IsRefusedNamingFileAndKey) {
  const Edit& m = GetParam();
  test::ConfigSandbox box;
  box.replace(m.file, m.from, m.to);
  try {
    load_run_config(box.path(m.run));
    FAIL() << m.name << ": loaded without an error";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_TRUE(e.file().ends_with(m.file)) << m.name << ": names file " << e.file();
    EXPECT_EQ(e.key_path(), m.key) << m.name << ": " << what;
    EXPECT_NE(what.find(m.says), std::string::npos) << m.name << ": " << what;
    EXPECT_NE(what.find(m.file), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(Issue22, GainTableBookkeeping, ::testing::ValuesIn(kTableEdits),
                         [](const ::testing::TestParamInfo<Edit>& p) {
                           std::string n = p.param.name;
                           for (char& c : n) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return n;
                         });

TEST(DesignPlant, ADesignNamingAMissingPlatformIsRefusedAtRunTime) {
  // Before, a run never read the design's platform: a file that does not exist was accepted.
  test::ConfigSandbox box;
  box.replace("srpar/design_rrdmjls.yaml", "platform: platform.yaml", "platform: nowhere.yaml");
  try {
    load_run_config(box.path(kPaper));
    FAIL() << "loaded without an error";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(e.file().ends_with("nowhere.yaml")) << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
}

TEST(DesignPlant, ADesignNamingAnotherPlatformIsRefusedAtRunTime) {
  // A valid platform file with another lever: the design's gains are not for the run's rig.
  test::ConfigSandbox box;
  std::string other = box.read("srpar/platform.yaml");
  other.replace(other.find("jacobian: 0.03 "), 15, "jacobian: 0.04 ");
  box.write("srpar/platform_other.yaml", other);
  box.replace("srpar/design_rrdmjls.yaml", "platform: platform.yaml",
              "platform: platform_other.yaml");
  try {
    load_run_config(box.path(kPaper));
    FAIL() << "loaded without an error";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(e.file().ends_with("srpar/design_rrdmjls.yaml")) << e.what();
    EXPECT_EQ(e.key_path(), "platform") << e.what();
    EXPECT_NE(std::string(e.what()).find("whose physics differ from the run's platform"),
              std::string::npos)
        << e.what();
  }
}

TEST(DesignPlant, ACopyOfTheRunsPlatformIsAccepted) {
  // The same physics under another file name (and comments) is the same platform.
  test::ConfigSandbox box;
  box.write("srpar/platform_copy.yaml", "# a copy\n" + box.read("srpar/platform.yaml"));
  box.replace("srpar/design_rrdmjls.yaml", "platform: platform.yaml",
              "platform: platform_copy.yaml");
  EXPECT_NO_THROW(load_run_config(box.path(kPaper)));
}

// Issue 24: the filter's error dynamics (I - L C) A are checked, not A alone: the rig's A is
// stable to 1 - 4e-15 in every mode, so only the L of the check can fail it. The fixed mode's
// L with its first entry a hundred times larger is refused there, before the digest.
TEST(RigGainTable, AnUnstableKalmanFilterIsRefusedNamingTheModesL) {
  test::ConfigSandbox box;
  std::string t = box.read(kRigTable);
  const std::size_t l = t.find("    l: [53.94069638665389,", t.find("  fixed:"));
  ASSERT_NE(l, std::string::npos);
  t.replace(l, 26, "    l: [5394.069638665389,");
  box.write(kRigTable, t);
  try {
    load_run_config(box.path(kDefault));
    FAIL() << "loaded without an error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key_path(), "modes.fixed.l") << e.what();
    EXPECT_NE(std::string(e.what()).find("a stable Kalman filter"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace seactl::config
