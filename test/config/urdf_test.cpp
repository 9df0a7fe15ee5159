#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "seactl/config/config_error.h"
#include "seactl/config/urdf_model.h"

namespace seactl::config {
namespace {

std::filesystem::path write_urdf(const std::string& body) {
  const auto p =
      std::filesystem::temp_directory_path() /
      ("seactl_urdf_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
       ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".urdf");
  std::ofstream(p) << "<?xml version=\"1.0\"?><robot name=\"r\">" << body << "</robot>";
  return p;
}

TEST(Urdf, SrparAnkleLimitsAndInertia) {
  const UrdfJoint j = load_urdf_joint(std::string(SEACTL_CONFIG_DIR) + "/urdf/srpar.urdf", "ankle");
  EXPECT_DOUBLE_EQ(j.lower, -0.35);
  EXPECT_DOUBLE_EQ(j.upper, 0.35);
  EXPECT_DOUBLE_EQ(j.velocity, 3.47);
  EXPECT_DOUBLE_EQ(j.effort, 48.0);
  EXPECT_EQ(j.child_link, "foot_plate");
  EXPECT_NEAR(j.child_axis_inertia, 0.0013, 1e-15);
}

TEST(Urdf, ParallelAxisTheoremAboutTheJointAxis) {
  // A 2 kg link whose centre is 0.3 m off the z axis, rotated 90 deg about x so that its
  // principal izz' = 0.1 lands on y: about z the joint sees iyy' + m r^2 = 0.05 + 2 * 0.09.
  const auto p = write_urdf(
      "<link name=\"base\"/><link name=\"l\"><inertial><origin xyz=\"0.3 0 0\" "
      "rpy=\"1.5707963267948966 0 0\"/>"
      "<mass value=\"2\"/><inertia ixx=\"0.06\" ixy=\"0\" ixz=\"0\" iyy=\"0.05\" iyz=\"0\" "
      "izz=\"0.1\"/>"
      "</inertial></link><joint name=\"j\" type=\"revolute\"><parent link=\"base\"/><child "
      "link=\"l\"/>"
      "<axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"5\" velocity=\"2\"/></joint>");
  const UrdfJoint j = load_urdf_joint(p, "j");
  EXPECT_NEAR(j.child_axis_inertia, 0.05 + 2.0 * 0.09, 1e-12);
  std::filesystem::remove(p);
}

/// A one-link URDF with the given <inertial> and <limit> contents, which must be refused with
/// `key` and `says`.
void expect_bad_link(const std::string& inertial, const std::string& limit, const std::string& key,
                     const std::string& says) {
  const auto p = write_urdf("<link name=\"base\"/><link name=\"l\"><inertial>" + inertial +
                            "</inertial></link><joint name=\"j\" type=\"revolute\"><parent "
                            "link=\"base\"/><child link=\"l\"/><axis xyz=\"0 0 1\"/>" +
                            limit + "</joint>");
  try {
    load_urdf_joint(p, "j");
    ADD_FAILURE() << "loaded: " << inertial << " " << limit;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key_path(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
  }
  std::filesystem::remove(p);
}

TEST(Urdf, UnphysicalInertiaAndLimitsAreRefused) {
  const std::string ok_limit = "<limit lower=\"-1\" upper=\"1\" effort=\"5\" velocity=\"2\"/>";
  const std::string unit = "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>";
  expect_bad_link("<mass value=\"-1\"/>" + unit, ok_limit, "link[@name='l']/inertial/mass",
                  "a mass in (0, 1e4]");
  // Not positive definite (an eigenvalue of -1), and positive but beyond the triangle inequality.
  expect_bad_link(
      "<mass value=\"1\"/><inertia ixx=\"1\" ixy=\"2\" ixz=\"0\" iyy=\"1\" "
      "iyz=\"0\" izz=\"1\"/>",
      ok_limit, "link[@name='l']/inertial/inertia", "positive definite");
  expect_bad_link(
      "<mass value=\"1\"/><inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" "
      "iyz=\"0\" izz=\"1\"/>",
      ok_limit, "link[@name='l']/inertial/inertia", "triangle inequality");
  // Limits so wide that the supervisor's checks would never fire.
  expect_bad_link("<mass value=\"1\"/>" + unit,
                  "<limit lower=\"-1e300\" upper=\"1e300\" effort=\"5\" velocity=\"2\"/>",
                  "joint[@name='j']/limit", "-2 pi <= lower < upper <= 2 pi");
  expect_bad_link("<mass value=\"1\"/>" + unit,
                  "<limit lower=\"-1\" upper=\"1\" effort=\"1e300\" velocity=\"2\"/>",
                  "joint[@name='j']/limit", "effort in (0, 1e4]");
}

TEST(Urdf, ContinuousJointIsRefused) {
  const auto p = write_urdf(
      "<link name=\"base\"/><link name=\"l\"><inertial><mass value=\"1\"/>"
      "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"
      "<joint name=\"j\" type=\"continuous\"><parent link=\"base\"/><child link=\"l\"/></joint>");
  try {
    load_urdf_joint(p, "j");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key_path(), "joint[@name='j']");
    EXPECT_NE(std::string(e.what()).find("revolute"), std::string::npos);
  }
  std::filesystem::remove(p);
}

TEST(Urdf, MissingFileAndGarbageAreNamed) {
  EXPECT_THROW(load_urdf_joint("/nonexistent/x.urdf", "j"), ConfigError);
  const auto p = write_urdf("<link name=");
  try {
    load_urdf_joint(p, "j");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("not a valid URDF"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(p.filename().string()), std::string::npos);
  }
  std::filesystem::remove(p);
}

}  // namespace
}  // namespace seactl::config
