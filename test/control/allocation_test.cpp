// The real-time path allocates nothing: a counting global operator new, armed around the calls.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "../sim/rig_fixtures.h"
#include "seactl/control/srpar_controller.h"

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_armed.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace seactl {
namespace {

class CountAllocations {
 public:
  CountAllocations() {
    g_allocations = 0;
    g_armed = true;
  }
  ~CountAllocations() { g_armed = false; }
  long count() const { return g_allocations.load(); }
};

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
  config::RunConfig rc = config::load_run_config(std::string(SEACTL_CONFIG_DIR) +
                                                 "/srpar/run_default.yaml");
  expect_no_allocation(rc);  // RR-DMJLS, impedance, detector
  rc.controller.reference = "force";
  rc.controller.force_reference.type = SignalProfile::Type::kSine;
  rc.controller.force_reference.amplitude = 50.0;
  rc.controller.force_reference.frequency = 1.0;
  rc.controller.mode_source = "constant";
  expect_no_allocation(rc);
}

}  // namespace
}  // namespace seactl
