#include <gtest/gtest.h>

#include "seactl/hal/hardware_component.h"

namespace seactl::hal {
namespace {

class Probe final : public HardwareComponent {
 public:
  Probe() : HardwareComponent("probe") {}
  HalStatus configure_result = HalStatus::kOk;
  int errors_handled = 0;

 protected:
  HalStatus on_configure() override { return configure_result; }
  HalStatus on_error() override {
    ++errors_handled;
    return HalStatus::kOk;
  }
};

TEST(Lifecycle, OrdinaryPath) {
  Probe p;
  EXPECT_EQ(p.state(), LifecycleState::kUnconfigured);
  EXPECT_EQ(p.activate(), HalStatus::kInvalidTransition);  // must configure first
  EXPECT_EQ(p.configure(), HalStatus::kOk);
  EXPECT_EQ(p.state(), LifecycleState::kInactive);
  EXPECT_EQ(p.activate(), HalStatus::kOk);
  EXPECT_TRUE(p.active());
  EXPECT_EQ(p.activate(), HalStatus::kInvalidTransition);
  EXPECT_EQ(p.deactivate(), HalStatus::kOk);
  EXPECT_EQ(p.state(), LifecycleState::kInactive);
}

TEST(Lifecycle, FailedConfigureEntersErrorAndRecovers) {
  Probe p;
  p.configure_result = HalStatus::kCommunicationError;
  EXPECT_EQ(p.configure(), HalStatus::kCommunicationError);
  EXPECT_EQ(p.state(), LifecycleState::kError);
  EXPECT_EQ(p.recover(), HalStatus::kOk);
  EXPECT_EQ(p.errors_handled, 1);
  EXPECT_EQ(p.state(), LifecycleState::kUnconfigured);
}

TEST(Lifecycle, MarkErrorFromActive) {
  Probe p;
  ASSERT_EQ(p.configure(), HalStatus::kOk);
  ASSERT_EQ(p.activate(), HalStatus::kOk);
  p.mark_error();
  EXPECT_FALSE(p.active());
  EXPECT_EQ(p.deactivate(), HalStatus::kInvalidTransition);
  EXPECT_EQ(p.recover(), HalStatus::kOk);
}

}  // namespace
}  // namespace seactl::hal
