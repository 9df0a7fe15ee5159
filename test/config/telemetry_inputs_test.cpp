// A telemetry log is never one of the run's input files: compared by device and inode (a hard
// link, a symbolic link, another spelling), against every file the run reads (issue 22).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "../support/config_sandbox.h"
#include "seactl/config/config_error.h"
#include "seactl/config/discrete_filter_file.h"
#include "seactl/config/file_identity.h"
#include "seactl/config/run_config.h"

namespace seactl::config {
namespace {

namespace fs = std::filesystem;

/// The run file's telemetry url replaced by `url` (enabled), then loaded: the error it raises.
std::string load_error(const test::ConfigSandbox& box, const std::string& run,
                       const std::string& url) {
  std::string text = box.read(run);
  const std::size_t at = text.find("  url: ");
  EXPECT_NE(at, std::string::npos) << run;
  text.replace(at, text.find('\n', at) - at, "  url: \"" + url + "\"");
  box.write(run, text);
  try {
    load_run_config(box.path(run));
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key_path(), "telemetry.url") << e.what();
    return e.what();
  }
  ADD_FAILURE() << url << ": accepted as the telemetry log of " << run;
  return "";
}

bool names(const std::string& what, const std::string& part) {
  return what.find(part) != std::string::npos;
}

TEST(TelemetryLog, AHardLinkToThePlatformIsRefused) {
  test::ConfigSandbox box;
  const fs::path link = box.path("p.lcmlog");
  fs::create_hard_link(box.path("srpar/platform.yaml"), link);
  const std::string before = box.read("srpar/platform.yaml");
  const std::string url = "file://" + link.string() + "?mode=w";
  const std::string what = load_error(box, "srpar/run_open_loop.yaml", url);
  EXPECT_TRUE(names(what, url)) << what;
  EXPECT_TRUE(names(what, "would overwrite")) << what;
  EXPECT_TRUE(names(what, "srpar/platform.yaml")) << what;
  EXPECT_EQ(box.read("srpar/platform.yaml"), before);
}

TEST(TelemetryLog, ASymbolicLinkToThePatientIsRefused) {
  test::ConfigSandbox box;
  const fs::path link = box.path("patient.lcmlog");
  fs::create_symlink(box.path("srpar/patients/table1_subject.yaml"), link);
  const std::string what =
      load_error(box, "srpar/run_open_loop.yaml", "file://" + link.string() + "?mode=w");
  EXPECT_TRUE(names(what, "patients/table1_subject.yaml")) << what;
}

TEST(TelemetryLog, TheURDFByAnotherSpellingIsRefused) {
  test::ConfigSandbox box;
  const std::string what =
      load_error(box, "srpar/run_open_loop.yaml",
                 "file://" + box.path("srpar/../urdf/./srpar.urdf").string() + "?mode=w");
  EXPECT_TRUE(names(what, "srpar.urdf")) << what;
}

TEST(TelemetryLog, TheSourceOfTheHinfFilterIsRefused) {
  // The runtime reads the filter's continuous source for its hash: it is an input too.
  test::ConfigSandbox box;
  const std::string what =
      load_error(box, "srpar/run_hinf_rig.yaml",
                 "file://" + box.path("srpar/hinf_rig.yaml").string() + "?mode=w");
  EXPECT_TRUE(names(what, "srpar/hinf_rig.yaml")) << what;
}

TEST(TelemetryLog, TheGainTableAndTheDesignAreRefused) {
  test::ConfigSandbox box;
  for (const char* f : {"srpar/gains_rrdmjls_rig.yaml", "srpar/design_rrdmjls_rig.yaml"}) {
    const std::string what =
        load_error(box, "srpar/run_default.yaml", "file://" + box.path(f).string() + "?mode=w");
    EXPECT_TRUE(names(what, f)) << what;
  }
}

TEST(TelemetryLog, TheDrivesDeviceDescriptionIsRefused) {
  test::ConfigSandbox box;
  box.write("srpar/drive.eds", "[FileInfo]\n");
  box.replace("srpar/run_epos_virtual.yaml", "  device: epos4 ",
              "  device_description: drive.eds\n  device: epos4 ");
  const std::string what = load_error(box, "srpar/run_epos_virtual.yaml",
                                      "file://" + box.path("srpar/drive.eds").string() + "?mode=w");
  EXPECT_TRUE(names(what, "srpar/drive.eds")) << what;
}

TEST(TelemetryLog, TheRotaryJointsPayloadIsRefused) {
  test::ConfigSandbox box;
  const RunConfig rc = load_run_config(box.path("fourbythree/run_default.yaml"));
  for (const fs::path& f : rc.input_files) {
    const std::string what =
        load_error(box, "fourbythree/run_default.yaml", "file://" + f.string() + "?mode=w");
    EXPECT_TRUE(names(what, f.filename().string())) << what;
  }
}

TEST(TelemetryLog, ANewFileOrAnotherFileIsAccepted) {
  test::ConfigSandbox box;
  box.write("copy_of_platform.lcmlog", box.read("srpar/platform.yaml"));  // a copy, not a link
  for (const char* f : {"new.lcmlog", "copy_of_platform.lcmlog"}) {
    std::string text = box.read("srpar/run_open_loop.yaml");
    const std::size_t at = text.find("  url: ");
    text.replace(at, text.find('\n', at) - at,
                 "  url: \"file://" + (box.path(f)).string() + "?mode=w\"");
    box.write("srpar/run_open_loop.yaml", text);
    EXPECT_NO_THROW(load_run_config(box.path("srpar/run_open_loop.yaml"))) << f;
  }
}

TEST(RunInputs, EveryFileTheRunReadsIsListed) {
  const std::string cfg = SEACTL_CONFIG_DIR;
  const auto listed = [](const RunConfig& rc, const std::string& tail) {
    return std::any_of(rc.input_files.begin(), rc.input_files.end(),
                       [&](const fs::path& f) { return f.string().ends_with(tail); });
  };
  const RunConfig hinf = load_run_config(cfg + "/srpar/run_hinf_rig.yaml");
  for (const char* f : {"srpar/run_hinf_rig.yaml", "srpar/platform.yaml", "urdf/srpar.urdf",
                        "srpar/hinf_rig_1khz.yaml", "srpar/hinf_rig.yaml"}) {
    EXPECT_TRUE(listed(hinf, f)) << f;
  }
  const RunConfig rr = load_run_config(cfg + "/srpar/run_default.yaml");
  for (const char* f : {"srpar/gains_rrdmjls_rig.yaml", "srpar/design_rrdmjls_rig.yaml"}) {
    EXPECT_TRUE(listed(rr, f)) << f;
  }
}

TEST(FileIdentity, ComparesDeviceAndInode) {
  test::ConfigSandbox box;
  const fs::path p = box.path("srpar/platform.yaml");
  fs::create_hard_link(p, box.path("hard"));
  fs::create_symlink(p, box.path("soft"));
  const std::vector<fs::path> inputs = {box.path("srpar/patients/table1_subject.yaml"), p};
  ASSERT_NE(same_file_among(box.path("hard"), inputs), nullptr);
  EXPECT_EQ(*same_file_among(box.path("hard"), inputs), p);
  EXPECT_NE(same_file_among(box.path("soft"), inputs), nullptr);
  EXPECT_NE(same_file_among(box.path("srpar/../srpar/platform.yaml"), inputs), nullptr);
  EXPECT_EQ(same_file_among(box.path("missing"), inputs), nullptr);
  EXPECT_EQ(same_file_among(box.path("srpar/run_default.yaml"), inputs), nullptr);
}

TEST(ContinuousController, AnOverflowingCoefficientIsNamedAtLoad) {
  // Issue 22: 1e308 in hinf_paper.yaml hung the discretization.
  test::ConfigSandbox box;
  box.replace("srpar/hinf_paper.yaml", "334000000000.0", "1e308");
  try {
    load_continuous_controller(box.path("srpar/hinf_paper.yaml"));
    FAIL() << "1e308 accepted";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(e.file().ends_with("srpar/hinf_paper.yaml")) << e.what();
    EXPECT_EQ(e.key_path(), "continuous.den[2]") << e.what();
    EXPECT_TRUE(names(e.what(), "expected a finite number in [-1e+60, 1e+60]")) << e.what();
  }
}

}  // namespace
}  // namespace seactl::config
