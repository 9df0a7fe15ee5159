#include "seactl/hal/sim/sim_drive.h"

#include <gtest/gtest.h>

#include <limits>

namespace seactl::hal::sim {
namespace {

struct ActiveDrive {
  SimDrive drive{"d", DriveMode::kVelocity, 523.6};
  ActiveDrive() {
    EXPECT_EQ(drive.configure(), HalStatus::kOk);
    EXPECT_EQ(drive.activate(), HalStatus::kOk);
  }
};

TEST(SimDrive, NothingWorksUntilActive) {
  SimDrive d("d", DriveMode::kVelocity, 1.0);
  DriveStatus s;
  EXPECT_EQ(d.read(s), HalStatus::kNotActive);
  EXPECT_EQ(d.write({0.5}), HalStatus::kNotActive);
  EXPECT_EQ(d.enable(), HalStatus::kNotActive);
}

TEST(SimDrive, NonFiniteCommandIsRejectedAndNotApplied) {
  ActiveDrive a;
  SimDrive& d = a.drive;
  ASSERT_EQ(d.enable(), HalStatus::kOk);
  ASSERT_EQ(d.write({10.0}), HalStatus::kOk);
  EXPECT_EQ(d.write({std::numeric_limits<double>::quiet_NaN()}), HalStatus::kInvalidCommand);
  EXPECT_EQ(d.write({std::numeric_limits<double>::infinity()}), HalStatus::kInvalidCommand);
  EXPECT_EQ(d.applied_command(), 10.0);
}

TEST(SimDrive, OverLimitCommandIsLimitedAndReported) {
  ActiveDrive a;
  SimDrive& d = a.drive;
  ASSERT_EQ(d.enable(), HalStatus::kOk);
  ASSERT_EQ(d.write({-600.0}), HalStatus::kOk);
  EXPECT_EQ(d.applied_command(), -523.6);
  DriveStatus s;
  ASSERT_EQ(d.read(s), HalStatus::kOk);
  EXPECT_TRUE(s.command_limited);
  ASSERT_EQ(d.write({100.0}), HalStatus::kOk);
  ASSERT_EQ(d.read(s), HalStatus::kOk);
  EXPECT_FALSE(s.command_limited);
}

TEST(SimDrive, FaultLatchesUntilReset) {
  ActiveDrive a;
  SimDrive& d = a.drive;
  ASSERT_EQ(d.enable(), HalStatus::kOk);
  d.inject_fault(0x8611);  // EPOS: following error
  DriveStatus s;
  EXPECT_EQ(d.read(s), HalStatus::kDeviceFault);
  EXPECT_EQ(s.state, DriveState::kFault);
  EXPECT_EQ(s.fault_code, 0x8611u);
  EXPECT_EQ(d.enable(), HalStatus::kDeviceFault);
  EXPECT_EQ(d.disable(), HalStatus::kOk);
  EXPECT_EQ(d.power_state(), DriveState::kFault);  // disable does not clear a fault
  EXPECT_EQ(d.reset_fault(), HalStatus::kOk);
  EXPECT_EQ(d.power_state(), DriveState::kDisabled);
  EXPECT_EQ(d.enable(), HalStatus::kOk);
  EXPECT_EQ(d.applied_command(), 0.0);  // no stale command after power-up
}

TEST(SimDrive, QuickStopOnlyFromEnabled) {
  ActiveDrive a;
  SimDrive& d = a.drive;
  EXPECT_EQ(d.quick_stop(), HalStatus::kOk);
  EXPECT_EQ(d.power_state(), DriveState::kDisabled);
  ASSERT_EQ(d.enable(), HalStatus::kOk);
  EXPECT_EQ(d.quick_stop(), HalStatus::kOk);
  EXPECT_EQ(d.power_state(), DriveState::kQuickStopActive);
}

}  // namespace
}  // namespace seactl::hal::sim
