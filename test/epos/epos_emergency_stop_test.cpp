// Issue 22, item 4, over CANopen: the operator's emergency stop on a digital input of the EPOS
// (epos.emergency_stop_input), carried by TPDO3 on every SYNC, against the virtual EPOS on both
// rigs. The press the drive samples at SYNC k is read by the loop in the next cycle and its
// quick-stop controlword takes effect at SYNC k + 1: one cycle. A lost input (TPDO3 stops) is
// the stale input's quick stop; a switch pressed at power-on stops the start-up before the
// enable. (test/epos/strict_drive.sh does the same against maxon's own dictionary.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <string>

#include "../support/rig_case.h"
#include "../support/virtual_rig.h"
#include "seactl/hal/canopen/pdo.h"
#include "seactl/hal/epos/epos_backend.h"
#include "seactl/hal/epos/epos_objects.h"
#include "seactl/hal/epos/epos_torque_axis.h"
#include "seactl/loop/supervisor.h"
#include "seactl/run/run_session.h"

namespace seactl {
namespace {

using test::VirtualRig;

using test::RigCase;

// The run file on the simulated clock, the switch on bit 16 of 0x60FD, its schedule as given.
config::RunConfig with_switch(const RigCase& c, double duration, double press_at,
                              double lost_at = std::numeric_limits<double>::infinity()) {
  config::RunConfig rc = test::lockstep_run_config(c.file, duration);
  rc.epos.emergency_stop_bit = 16;  // what the virtual drive's input sets
  rc.sim.emergency_stop.wired = true;
  rc.sim.emergency_stop.press_at = press_at;
  rc.sim.emergency_stop.lost_at = lost_at;
  return rc;
}

struct EposRun {
  run::RunSummary summary;
  hal::epos::EposLinkStats stats;
  std::vector<std::string> drive_events;
};

EposRun run_epos(const RigCase& c, const config::RunConfig& base) {
  VirtualRig rig(base);
  config::RunConfig rc = test::epos_config(base, rig.spec());
  rc.epos.emergency_stop_bit = base.epos.emergency_stop_bit;
  rc.epos.lockstep_window_ms = std::min(rc.epos.lockstep_window_ms, base.epos.lockstep_window_ms);
  EposRun r;
  if (c.srpar) {
    hal::epos::EposBackend b(*rc.srpar, rc.epos, true);
    r.summary = run::run_session(rc, b);
    r.stats = b.stats();
  } else {
    hal::epos::EposBackend b(*rc.rotary, rc.epos, true);
    r.summary = run::run_session(rc, b);
    r.stats = b.stats();
  }
  rig.stop_drive();
  r.drive_events = rig.drive().report().events;
  return r;
}

// The SYNC count of the first drive event containing `what` ("[sync N] ..."), or -1.
long long sync_of(const std::vector<std::string>& events, const std::string& what) {
  for (const std::string& e : events) {
    if (e.find(what) == std::string::npos) continue;
    unsigned long long n = 0;
    if (std::sscanf(e.c_str(), "[sync %llu]", &n) == 1) return static_cast<long long>(n);
  }
  return -1;
}

class EposEmergencyStop : public ::testing::TestWithParam<RigCase> {};

TEST_P(EposEmergencyStop, APressIsTheQuickStopOneCycleAfterTheDriveSampledIt) {
  const EposRun r = run_epos(GetParam(), with_switch(GetParam(), 3.0, 1.0));
  ASSERT_EQ(r.summary.outcome, run::RunOutcome::kFault) << r.summary.stop_reason;
  EXPECT_EQ(r.summary.fault_flags, loop::kFaultEmergencyStop) << r.summary.supervisor;
  EXPECT_EQ(r.summary.stop_kind, loop::StopKind::kQuick);
  // The drive's t = 0 is its first SYNC in operation enabled, the loop's cycle 0; the press at
  // 1 s is in the TPDO3 of the loop's SYNC 1000, which cycle 1001 reads.
  EXPECT_EQ(r.summary.fault_cycle, 1001u) << r.summary.stop_reason;
  // On the drive: the press sampled at one SYNC, its quick stop (CiA 402 transition 11) at the
  // next one.
  const long long pressed = sync_of(r.drive_events, "emergency stop pressed");
  const long long stopped = sync_of(r.drive_events, "operation enabled -> quick stop active");
  ASSERT_GE(pressed, 0);
  ASSERT_GE(stopped, 0);
  EXPECT_EQ(stopped - pressed, 1) << "the press at SYNC " << pressed << ", the quick stop at "
                                  << stopped;
  std::printf(
      "[ measured ] %s over CANopen: pressed at SYNC %lld, the drive in quick stop at "
      "SYNC %lld (%lld cycle), the loop latched it at its cycle %llu\n",
      GetParam().name, pressed, stopped, stopped - pressed,
      static_cast<unsigned long long>(r.summary.fault_cycle));
  // Every cycle had its TPDO3: 5 frames a cycle, none missing.
  EXPECT_EQ(r.stats.bus_load.frames, 5);
  EXPECT_EQ(r.stats.missing_cycles, 0u);
  EXPECT_NE(r.summary.backend_report.find("emergency-stop input"), std::string::npos);
}

TEST_P(EposEmergencyStop, ALostInputIsTheQuickStopOfAStaleInput) {
  config::RunConfig base =
      with_switch(GetParam(), 3.0, std::numeric_limits<double>::infinity(), 1.0);
  base.epos.lockstep_window_ms = 20;  // each cycle waits this long for the TPDO3 that is gone
  const EposRun r = run_epos(GetParam(), base);
  ASSERT_EQ(r.summary.outcome, run::RunOutcome::kFault) << r.summary.stop_reason;
  // TPDO3 stops: the cycle misses it (the other TPDOs still come), the input goes stale.
  EXPECT_TRUE(r.summary.fault_flags & loop::kFaultStaleEmergencyStop) << r.summary.supervisor;
  EXPECT_EQ(r.summary.stop_kind, loop::StopKind::kQuick);
  EXPECT_GE(r.summary.fault_cycle, 1001u);
  EXPECT_LE(r.summary.fault_cycle, 1001u + 3u);
}

TEST_P(EposEmergencyStop, AReleasedSwitchChangesNothing) {
  const EposRun r = run_epos(GetParam(), with_switch(GetParam(), 2.0, 10.0));
  EXPECT_EQ(r.summary.outcome, run::RunOutcome::kCompleted) << r.summary.stop_reason;
  EXPECT_EQ(r.stats.missing_cycles, 0u);
}

TEST_P(EposEmergencyStop, PressedAtPowerOnTheDriveIsNeverEnabled) {
  const EposRun r = run_epos(GetParam(), with_switch(GetParam(), 2.0, 0.0));
  ASSERT_EQ(r.summary.outcome, run::RunOutcome::kStartFailed) << r.summary.stop_reason;
  EXPECT_NE(r.summary.stop_reason.find("the emergency stop is pressed (or its circuit is open)"),
            std::string::npos)
      << r.summary.stop_reason;
  EXPECT_NE(r.summary.stop_reason.find("bit 16 (epos.emergency_stop_input) is 0"),
            std::string::npos)
      << r.summary.stop_reason;
  EXPECT_EQ(sync_of(r.drive_events, "-> operation enabled"), -1)
      << "the drive was enabled with the switch pressed";
}

INSTANTIATE_TEST_SUITE_P(BothRigs, EposEmergencyStop,
                         ::testing::Values(RigCase{"srpar/run_paper.yaml", "SRPAR", true},
                                           RigCase{"fourbythree/run_default.yaml", "rotary",
                                                   false}),
                         [](const auto& p) { return std::string(p.param.name); });

TEST(EposEmergencyStopLayout, TheInputIsTpdo3OnEveryDevice) {
  config::EposOptions o;
  o.node_id = 3;
  EXPECT_EQ(hal::epos::velocity_axis_pdos(o).size(), 3u);  // no switch: no TPDO3
  o.emergency_stop_bit = 16;
  const auto v4 = hal::epos::velocity_axis_pdos(o);
  ASSERT_EQ(v4.size(), 4u);
  EXPECT_TRUE(v4[3].transmit);
  EXPECT_EQ(v4[3].number, 3);
  EXPECT_EQ(v4[3].cob_id, 0x383u);
  EXPECT_EQ(v4[3].transmission_type, 1);  // every SYNC
  ASSERT_EQ(v4[3].entries.size(), 1u);
  EXPECT_EQ(v4[3].entries[0].mapping_word(), 0x60FD0020u);
  o.device = config::EposDevice::kEpos2;
  o.emergency_stop_bit = 15;
  const auto v2 = hal::epos::velocity_axis_pdos(o);
  ASSERT_EQ(v2.size(), 4u);
  EXPECT_EQ(v2[3].entries[0].mapping_word(), 0x20710110u);
  o.device = config::EposDevice::kEpos4;
  o.emergency_stop_bit = 16;
  const auto t = hal::epos::torque_axis_pdos(o);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[3].entries[0].mapping_word(), 0x60FD0020u);
  // The price on the bus: one 4-byte frame a cycle, 47 + 32 bits (95 with worst-case stuffing):
  // 443 bits per 1 ms cycle, 44.3 % of 1 Mbit/s, 53.5 % at worst (the 4-frame layout: 36.4 %
  // and 44.0 %). Above the 4-frame layout's goal of 50 % at worst, below 60 %.
  const hal::canopen::BusLoad l = hal::canopen::cycle_bus_load(v4, 1e-3, 1e6);
  EXPECT_EQ(l.frames, 5);
  EXPECT_EQ(l.bits_nominal, 364 + 79);
  EXPECT_EQ(l.bits_worst_case, 440 + 95);
  EXPECT_LT(l.load_worst_case, 0.6);
}

}  // namespace
}  // namespace seactl
