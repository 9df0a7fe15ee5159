// The unix-socket bus keeps SocketCAN's semantics: every other client gets every frame in order,
// the sender gets no echo, receive filters and the error mask act as CAN_RAW_FILTER and
// CAN_RAW_ERR_FILTER do, error frames set the bus state, frames carry a kernel timestamp.
#include "seactl/hal/can/can_bus.h"

#include <gtest/gtest.h>
#include <linux/can/error.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "seactl/hal/can/can_hub.h"

namespace seactl::hal::can {
namespace {

class HubFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = std::filesystem::temp_directory_path() /
            ("seactl_hub_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".sock");
    hub_ = std::make_unique<CanHub>(path_);
    thread_ = std::thread([this] { hub_->run(stop_); });
  }
  void TearDown() override {
    stop_ = true;
    thread_.join();
  }
  std::string spec() const { return "unix:" + path_.string(); }

  std::filesystem::path path_;
  std::unique_ptr<CanHub> hub_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

Frame frame(canid_t id, std::uint8_t a) {
  const std::uint8_t d[2] = {a, static_cast<std::uint8_t>(a ^ 0xFF)};
  return make_frame(id, d);
}

TEST_F(HubFixture, RelaysEveryFrameInOrderToEveryOtherClientWithoutEcho) {
  auto a = open_bus(spec());
  auto b = open_bus(spec());
  auto c = open_bus(spec());
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the hub accepts all three
  for (int i = 0; i < 200; ++i)
    ASSERT_EQ(a->write(frame(0x181, static_cast<std::uint8_t>(i))), BusStatus::kOk);
  for (CanBus* rx : {b.get(), c.get()}) {
    for (int i = 0; i < 200; ++i) {
      Received r;
      ASSERT_EQ(rx->read(r, 1000), BusStatus::kOk) << i;
      EXPECT_EQ(r.frame.can_id, 0x181u);
      EXPECT_EQ(r.frame.len, 2);
      EXPECT_EQ(r.frame.data[0], static_cast<std::uint8_t>(i));  // in order
      EXPECT_EQ(r.frame.data[1], static_cast<std::uint8_t>(i ^ 0xFF));
      EXPECT_GT(r.timestamp_ns, 0);  // SO_TIMESTAMPNS on the unix socket too
    }
  }
  Received r;
  EXPECT_EQ(a->read(r, 50), BusStatus::kTimeout);  // no echo to the sender
  EXPECT_EQ(b->read(r, 0), BusStatus::kTimeout);   // non-blocking read of an empty queue
}

TEST_F(HubFixture, ReceiveFiltersActAsCanRawFilter) {
  BusOptions o;
  o.filters = {{0x180, 0x780}, {0x701 | CAN_INV_FILTER, CAN_SFF_MASK}};
  auto tx = open_bus(spec());
  auto rx = open_bus(spec(), o);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  // 0x181 passes the first filter; 0x701 fails both (the inverted one rejects exactly it);
  // 0x702 passes the inverted one.
  for (canid_t id : {0x181u, 0x701u, 0x702u, 0x1FFu})
    ASSERT_EQ(tx->write(frame(id, 1)), BusStatus::kOk);
  std::vector<canid_t> got;
  Received r;
  while (rx->read(r, 200) == BusStatus::kOk) got.push_back(r.frame.can_id);
  EXPECT_EQ(got, (std::vector<canid_t>{0x181, 0x702, 0x1FF}));
  // The rule itself.
  const can_filter only_sync[] = {{0x080, CAN_SFF_MASK}};
  EXPECT_TRUE(passes_filters(only_sync, 0x080));
  EXPECT_FALSE(passes_filters(only_sync, 0x081));
  EXPECT_TRUE(passes_filters({}, 0x123));
}

TEST_F(HubFixture, ErrorFramesSetBusOffAndErrorPassiveOnlyWhenAskedFor) {
  auto tx = open_bus(spec());
  BusOptions none;
  none.error_mask = 0;
  auto deaf = open_bus(spec(), none);
  auto rx = open_bus(spec());
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  Frame passive{};
  passive.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;
  passive.len = CAN_ERR_DLC;
  passive.data[1] = CAN_ERR_CRTL_TX_PASSIVE;
  Frame busoff{};
  busoff.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  busoff.len = CAN_ERR_DLC;
  ASSERT_EQ(tx->write(passive), BusStatus::kOk);
  ASSERT_EQ(tx->write(busoff), BusStatus::kOk);
  ASSERT_EQ(tx->write(frame(0x123, 0)), BusStatus::kOk);
  Received r;
  ASSERT_EQ(rx->read(r, 1000), BusStatus::kOk);
  EXPECT_TRUE(r.frame.can_id & CAN_ERR_FLAG);
  EXPECT_TRUE(rx->error_state().error_passive);
  EXPECT_FALSE(rx->error_state().bus_off);
  ASSERT_EQ(rx->read(r, 1000), BusStatus::kOk);
  EXPECT_TRUE(rx->error_state().bus_off);
  EXPECT_EQ(rx->error_state().error_frames, 2u);
  // Without an error mask only the data frame arrives.
  ASSERT_EQ(deaf->read(r, 1000), BusStatus::kOk);
  EXPECT_EQ(r.frame.can_id, 0x123u);
  EXPECT_EQ(deaf->error_state().error_frames, 0u);
  // A restart clears bus-off.
  BusErrorState s;
  s.bus_off = true;
  Frame restarted{};
  restarted.can_id = CAN_ERR_FLAG | CAN_ERR_RESTARTED;
  apply_error_frame(restarted, s);
  EXPECT_FALSE(s.bus_off);
}

TEST_F(HubFixture, AClosedHubIsReported) {
  auto a = open_bus(spec());
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  stop_ = true;
  thread_.join();
  hub_.reset();  // closes every client connection
  Received r;
  EXPECT_EQ(a->read(r, 1000), BusStatus::kClosed);
  thread_ = std::thread([] {});
}

TEST(CanBus, BadSpecsAreNamed) {
  EXPECT_THROW(open_bus("tcp:1234"), BusError);
  try {
    open_bus("unix:/nonexistent/dir/hub.sock");
    FAIL();
  } catch (const BusError& e) {
    EXPECT_NE(std::string(e.what()).find("unix:/nonexistent/dir/hub.sock: cannot connect"),
              std::string::npos);
  }
  EXPECT_TRUE(valid_bus_spec("socketcan:can0"));
  EXPECT_TRUE(valid_bus_spec("unix:/tmp/x.sock"));
  EXPECT_FALSE(valid_bus_spec("socketcan:"));
  EXPECT_FALSE(valid_bus_spec("can0"));
}

}  // namespace
}  // namespace seactl::hal::can
