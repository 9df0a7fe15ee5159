// The real-time path allocates nothing: a counting global operator new, armed around the calls.
#include <gtest/gtest.h>

#include "../../apps/seactl/telemetry_runtime.h"
#include "../sim/rig_fixtures.h"
#include "../support/counting_allocator.h"
#include "seactl/control/srpar_controller.h"
#include "seactl/hal/sim/srpar_sim_backend.h"
#include "seactl/loop/rig_limits.h"
#include "seactl/loop/srpar_rig_loop.h"
#include "seactl/telemetry/memory_telemetry_publisher.h"
#include "seactl/telemetry/telemetry_channels.h"
#include "seactl/telemetry/telemetry_thread.h"

namespace seactl {
namespace {

using test::CountAllocations;

TEST(RealTimePath, TheCounterCounts) {
  CountAllocations c;
  void* p = ::operator new(16);  // a direct call cannot be elided like a new-expression
  ::operator delete(p);
  EXPECT_EQ(c.count(), 1);
}

void expect_no_allocation(config::RunConfig rc) {
  SrparController controller(*rc.srpar, rc.controller);
  SrparSensorReadings in{0.0, 0.0, 0.0};
  long allocations = 0;
  {
    CountAllocations c;
    for (int k = 0; k < 20000; ++k) {
      in.time = k * 1e-3;
      in.motor_angle = 0.5 * std::sin(k * 1e-3);
      in.spring_deflection = 1e-4 * std::cos(3e-3 * k);
      controller.step(in);
    }
    allocations = c.count();
  }
  EXPECT_EQ(allocations, 0) << rc.controller.type << "/" << rc.controller.reference;
}

TEST(RealTimePath, SrparControllerStepAllocatesNothing) {
  config::RunConfig rc =
      config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/srpar/run_default.yaml");
  expect_no_allocation(rc);  // RR-DMJLS, impedance, detector
  rc.controller.reference = "force";
  rc.controller.force_reference.type = SignalProfile::Type::kSine;
  rc.controller.force_reference.amplitude = 50.0;
  rc.controller.force_reference.frequency = 1.0;
  rc.controller.mode_source = "constant";
  expect_no_allocation(rc);
}

TEST(RealTimePath, RigLoopCycleWithTelemetryAllocatesNothing) {
  // The whole cycle (HAL read, supervisor, controller, HAL write, sync, telemetry push) with the
  // telemetry thread publishing concurrently: only the loop's thread is watched.
  config::RunConfig rc =
      config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/srpar/run_default.yaml");
  hal::sim::SrparSimBackend hw(*rc.srpar, rc.sim);
  SrparController controller(*rc.srpar, rc.controller);
  loop::Supervisor supervisor(loop::srpar_supervisor_limits(rc));
  auto channels = std::make_unique<telemetry::TelemetryChannels>();
  apps::ChannelsSink sink(*channels);
  telemetry::MemoryTelemetryPublisher publisher;
  telemetry::TelemetryThread thread(*channels, publisher);
  loop::SrparRigLoop rig(hw, controller, supervisor, &sink, {});
  ASSERT_EQ(hw.configure_all(), hal::HalStatus::kOk);
  ASSERT_EQ(hw.activate_all(), hal::HalStatus::kOk);
  ASSERT_EQ(hw.drive().enable(), hal::HalStatus::kOk);
  thread.start();
  long allocations = 0;
  {
    CountAllocations c;
    for (std::uint64_t k = 0; k < 5000; ++k) {
      const auto t = static_cast<std::int64_t>(k) * 1'000'000;
      rig.cycle({k, t, t, 0, 0});
    }
    allocations = c.count();
  }
  thread.stop();
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(supervisor.running());
  EXPECT_GT(thread.samples_published(), 0u);
}

}  // namespace
}  // namespace seactl
