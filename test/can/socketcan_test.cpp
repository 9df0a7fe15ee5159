// The SocketCAN backend against the kernel's CAN stack on vcan0 (run inside tools' vcan VM:
// this kernel has no PF_CAN). Filters are the kernel's CAN_RAW_FILTER, error frames the
// kernel's error-mask delivery, timestamps the kernel's SO_TIMESTAMPNS.
#include <gtest/gtest.h>
#include <linux/can/error.h>

#include <atomic>
#include <ctime>
#include <thread>

#include "seactl/hal/can/can_bus.h"
#include "seactl/hal/epos/epos_backend.h"
#include "seactl/hal/epos/virtual_epos.h"
#include "seactl/run/run_session.h"

namespace seactl::hal::can {
namespace {

constexpr const char* kBus = "socketcan:vcan0";

Frame frame(canid_t id, std::uint8_t a) {
  const std::uint8_t d[3] = {a, 0x55, static_cast<std::uint8_t>(~a)};
  return make_frame(id, d);
}

std::int64_t realtime_ns() {
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

TEST(SocketCan, FramesArriveInOrderWithKernelTimestamps) {
  auto tx = open_bus(kBus);
  auto rx = open_bus(kBus);
  const std::int64_t before = realtime_ns();
  for (int i = 0; i < 50; ++i)
    ASSERT_EQ(tx->write(frame(0x181, static_cast<std::uint8_t>(i))), BusStatus::kOk);
  for (int i = 0; i < 50; ++i) {
    Received r;
    ASSERT_EQ(rx->read(r, 1000), BusStatus::kOk);
    EXPECT_EQ(r.frame.can_id, 0x181u);
    EXPECT_EQ(r.frame.len, 3);
    EXPECT_EQ(r.frame.data[0], i);
    // The kernel stamps the frame on reception: after `before`, not in the future.
    EXPECT_GE(r.timestamp_ns, before);
    EXPECT_LE(r.timestamp_ns, realtime_ns());
  }
  Received r;
  EXPECT_EQ(tx->read(r, 20), BusStatus::kTimeout);  // no own messages (CAN_RAW_RECV_OWN_MSGS off)
}

TEST(SocketCan, KernelReceiveFiltersMatchTheUnixBackendRule) {
  BusOptions o;
  o.filters = {{0x180, 0x780}, {0x701 | CAN_INV_FILTER, CAN_SFF_MASK}};
  auto tx = open_bus(kBus);
  auto rx = open_bus(kBus, o);
  const canid_t ids[] = {0x181, 0x701, 0x702, 0x1FF};
  for (canid_t id : ids) ASSERT_EQ(tx->write(frame(id, 1)), BusStatus::kOk);
  std::vector<canid_t> got;
  Received r;
  while (rx->read(r, 100) == BusStatus::kOk) got.push_back(r.frame.can_id);
  // The kernel ORs the filters, as passes_filters() does for the unix hub.
  std::vector<canid_t> expected;
  for (canid_t id : ids) {
    if (passes_filters(o.filters, id)) expected.push_back(id);
  }
  EXPECT_EQ(got, expected);
  EXPECT_EQ(got, (std::vector<canid_t>{0x181, 0x702, 0x1FF}));
}

TEST(SocketCan, ErrorFramesReachOnlySocketsWithTheErrorMask) {
  auto tx = open_bus(kBus);
  auto rx = open_bus(kBus);
  BusOptions none;
  none.error_mask = 0;
  auto deaf = open_bus(kBus, none);
  Frame busoff{};
  busoff.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  busoff.len = CAN_ERR_DLC;
  Frame passive{};
  passive.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;
  passive.len = CAN_ERR_DLC;
  passive.data[1] = CAN_ERR_CRTL_RX_PASSIVE;
  ASSERT_EQ(tx->write(passive), BusStatus::kOk);
  ASSERT_EQ(tx->write(busoff), BusStatus::kOk);
  ASSERT_EQ(tx->write(frame(0x123, 9)), BusStatus::kOk);
  Received r;
  ASSERT_EQ(rx->read(r, 1000), BusStatus::kOk);
  EXPECT_TRUE(rx->error_state().error_passive);
  ASSERT_EQ(rx->read(r, 1000), BusStatus::kOk);
  EXPECT_TRUE(rx->error_state().bus_off);
  ASSERT_EQ(rx->read(r, 1000), BusStatus::kOk);
  EXPECT_EQ(r.frame.can_id, 0x123u);
  ASSERT_EQ(deaf->read(r, 1000), BusStatus::kOk);
  EXPECT_EQ(r.frame.can_id, 0x123u);  // the error frames were not delivered here
  EXPECT_EQ(deaf->error_state().error_frames, 0u);
}

TEST(SocketCan, AMissingInterfaceIsNamed) {
  try {
    open_bus("socketcan:can7");
    FAIL();
  } catch (const BusError& e) {
    EXPECT_NE(std::string(e.what()).find("socketcan:can7: no such interface"), std::string::npos);
  }
}

// The whole CANopen exchange on the kernel's CAN stack: the EPOS backend (master) and the
// virtual EPOS4, each on its own raw socket on vcan0 (vcan echoes every frame to the other
// sockets, as a bus does), 1 s of the default run in lock-step: boot, SDO configuration, PDO
// mapping, enable, 1,000 SYNC cycles, safe stop at the end.
TEST(SocketCan, FullCanopenExchangeWithTheVirtualEpos) {
  config::RunConfig rc =
      config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/srpar/run_default.yaml");
  rc.loop.clock = config::ClockKind::kSimulated;
  rc.loop.duration = 1.0;
  rc.telemetry.enabled = false;
  rc.backend = config::BackendKind::kEpos;
  rc.epos.bus = kBus;
  rc.epos.node_id = 1;
  rc.epos.lockstep_window_ms = 200;
  // The VM emulates the CPU when it has no KVM (about 5 ms of wall time per cycle here, with
  // stalls of tens of ms): the drive's heartbeat consumer, which falls back to wall time when
  // SYNCs pause for 20 ms, gets 500 ms instead of 50 so that a stall is not a dead master.
  rc.epos.drive_heartbeat_consumer_ms = 500;
  rc.epos.heartbeat_timeout_ms = 500;
  auto drive_bus = open_bus(kBus);
  epos::VirtualEposOptions o;
  o.node_id = 1;
  o.plant_hash = rc.plant_hash;  // it simulates this run file's plant (the master checks)
  o.plant_file = rc.file.filename().string();
  epos::VirtualEpos drive(*rc.srpar, rc.sim, *drive_bus, o);
  std::atomic<bool> stop{false};
  std::thread t([&] { drive.run(stop); });
  run::RunSummary s;
  epos::EposLinkStats stats;
  {
    epos::EposBackend backend(*rc.srpar, rc.epos, true);
    s = run::run_session(rc, backend);
    stats = backend.stats();
  }
  stop = true;
  t.join();
  EXPECT_EQ(s.outcome, run::RunOutcome::kCompleted) << s.stop_reason;
  EXPECT_GE(stats.syncs, rc.cycles());
  EXPECT_EQ(stats.missing_cycles, 0u);
  const epos::VirtualEposReport r = drive.report();
  EXPECT_EQ(r.missed_rpdos, 0u);
  EXPECT_GE(r.tpdos_sent, 2 * rc.cycles());
  EXPECT_GT(s.figures.max_abs_spring_force, 10.0);  // it moved the simulated SRPAR
}

}  // namespace
}  // namespace seactl::hal::can
