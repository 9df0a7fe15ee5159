// CANopen frames, the SDO client and server against each other, PDO sizes and bus load, and the
// CiA 402 state machine. Frame layouts are checked against CiA 301's byte tables (fixed bytes,
// not a round trip alone).
#include <gtest/gtest.h>

#include "seactl/hal/canopen/cia402.h"
#include "seactl/hal/canopen/frames.h"
#include "seactl/hal/canopen/pdo.h"
#include "seactl/hal/canopen/sdo.h"

namespace seactl::hal::canopen {
namespace {

TEST(Frames, NmtSyncHeartbeatEmcyHaveCia301Layouts) {
  const Frame n = encode_nmt(NmtCommand::kStart, 5);
  EXPECT_EQ(n.can_id, 0u);
  EXPECT_EQ(n.len, 2);
  EXPECT_EQ(n.data[0], 0x01);
  EXPECT_EQ(n.data[1], 5);
  EXPECT_EQ(decode_nmt(n)->command, NmtCommand::kStart);
  EXPECT_FALSE(decode_nmt(encode_sync()));
  EXPECT_TRUE(is_sync(encode_sync()));
  const Frame hb = encode_heartbeat(1, NmtState::kPreOperational);
  EXPECT_EQ(hb.can_id, 0x701u);
  EXPECT_EQ(hb.data[0], 0x7F);
  EXPECT_EQ(decode_heartbeat(hb)->state, NmtState::kPreOperational);
  EXPECT_EQ(decode_heartbeat(encode_heartbeat(3, NmtState::kBootUp))->state, NmtState::kBootUp);
  // EPOS following error on node 1: 0x81 11 86 ...
  Frame e{};
  e.can_id = 0x081;
  e.len = 8;
  e.data[0] = 0x11;
  e.data[1] = 0x86;
  e.data[2] = 0x20;
  const auto emcy = decode_emcy(e);
  ASSERT_TRUE(emcy);
  EXPECT_EQ(emcy->node, 1);
  EXPECT_EQ(emcy->error_code, 0x8611);
  EXPECT_EQ(emcy->error_register, 0x20);
  EXPECT_EQ(emcy_name(0x8611), "following error");
  EXPECT_EQ(emcy_name(0x8110), "CAN overrun error (objects lost)");
  EXPECT_EQ(emcy_name(0x81FD), "CAN bus off");
  EXPECT_EQ(emcy_name(0x8250), "RPDO timeout");
  EXPECT_EQ(emcy_name(0x2310), "overcurrent error");
  EXPECT_EQ(emcy_name(0x8999), "monitoring error class 0x8xxx");
  EXPECT_EQ(classify(e).function, Function::kEmcy);
  Frame rtr = e;
  rtr.can_id |= CAN_RTR_FLAG;
  EXPECT_FALSE(decode_emcy(rtr));
}

TEST(Frames, SdoBytesFollowCia301) {
  // Expedited download of 4 bytes: 0x23; of 2 bytes: 0x2B; of 1 byte: 0x2F. Upload request 0x40.
  SdoMessage m;
  m.kind = SdoMessage::Kind::kInitiateDownload;
  m.index = 0x6060;
  m.subindex = 0;
  m.expedited = true;
  m.size_indicated = true;
  m.size = 1;
  m.data[0] = 9;
  Frame f = encode_sdo(0x601, m);
  EXPECT_EQ(f.data[0], 0x2F);
  EXPECT_EQ(f.data[1], 0x60);
  EXPECT_EQ(f.data[2], 0x60);
  EXPECT_EQ(f.data[4], 9);
  m.size = 2;
  EXPECT_EQ(encode_sdo(0x601, m).data[0], 0x2B);
  m.size = 4;
  EXPECT_EQ(encode_sdo(0x601, m).data[0], 0x23);
  const auto d = decode_sdo(f, true);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->kind, SdoMessage::Kind::kInitiateDownload);
  EXPECT_EQ(d->size, 1u);
  EXPECT_EQ(d->index, 0x6060);
  // An abort frame: 0x80, multiplexer, code little-endian.
  SdoMessage a;
  a.kind = SdoMessage::Kind::kAbort;
  a.index = 0x60C2;
  a.subindex = 1;
  a.abort_code = sdo_abort::kNoObject;
  const Frame af = encode_sdo(0x581, a);
  EXPECT_EQ(af.data[0], 0x80);
  EXPECT_EQ(af.data[7], 0x06);
  EXPECT_EQ(af.data[6], 0x02);
  EXPECT_EQ(sdo_abort_name(0x06020000), "object does not exist in the object dictionary");
  EXPECT_EQ(sdo_abort_name(0x05040000), "SDO protocol timed out");
  EXPECT_EQ(sdo_abort_name(0x12345678), "unknown abort code");
  // The same first byte means different things by direction: 0x60.
  Frame x{};
  x.can_id = 0x581;
  x.len = 8;
  x.data[0] = 0x60;
  EXPECT_EQ(decode_sdo(x, false)->kind, SdoMessage::Kind::kInitiateDownloadAck);
  EXPECT_EQ(decode_sdo(x, true)->kind, SdoMessage::Kind::kUploadSegmentReq);
}

/// Runs one client transfer against a server until it ends; returns the result.
SdoClientTransfer::Result exchange(SdoServer& server, SdoClientTransfer& t, Frame first,
                                   int* frames = nullptr) {
  Frame request = first;
  for (int i = 0; i < 1000; ++i) {
    const std::optional<Frame> response = server.handle(request);
    if (!response) return SdoClientTransfer::Result::kIgnored;
    if (frames) ++*frames;
    Frame next;
    bool send = false;
    const auto r = t.on_frame(*response, next, send);
    if (r != SdoClientTransfer::Result::kInProgress) return r;
    EXPECT_TRUE(send);
    request = next;
  }
  return SdoClientTransfer::Result::kIgnored;
}

TEST(Sdo, ExpeditedAndSegmentedTransfersBothWays) {
  ObjectDictionary od;
  od.add(0x6060, 0, 1, Access::kRw, 0);
  od.add(0x1000, 0, 4, Access::kRo, 0x00020192);
  od.add_string(0x1008, 0, "EPOS4 virtual drive, node 1");
  od.add_string(0x2000, 0, "");
  od.find(0x2000, 0)->access = Access::kRw;
  SdoServer server(od, 1);

  SdoClientTransfer up(1, 0x1000, 0);
  ASSERT_EQ(exchange(server, up, up.start_upload()), SdoClientTransfer::Result::kDone);
  ASSERT_EQ(up.data().size(), 4u);
  EXPECT_EQ(get_u32(up.data().data()), 0x00020192u);

  SdoClientTransfer down(1, 0x6060, 0);
  const std::uint8_t nine[1] = {9};
  ASSERT_EQ(exchange(server, down, down.start_download(nine)), SdoClientTransfer::Result::kDone);
  EXPECT_EQ(od.get(0x6060, 0), 9u);

  int frames = 0;
  SdoClientTransfer name(1, 0x1008, 0);
  ASSERT_EQ(exchange(server, name, name.start_upload(), &frames), SdoClientTransfer::Result::kDone);
  EXPECT_EQ(std::string(name.data().begin(), name.data().end()), "EPOS4 virtual drive, node 1");
  EXPECT_EQ(frames, 1 + 4);  // initiate + ceil(27 / 7) segments

  const std::string text = "a segmented download of 40 bytes, toggled";
  SdoClientTransfer seg(1, 0x2000, 0);
  ASSERT_EQ(exchange(server, seg,
                     seg.start_download(std::span(
                         reinterpret_cast<const std::uint8_t*>(text.data()), text.size()))),
            SdoClientTransfer::Result::kDone);
  std::vector<std::uint8_t> stored;
  ASSERT_EQ(od.read(0x2000, 0, stored), 0u);
  EXPECT_EQ(std::string(stored.begin(), stored.end()), text);
}

TEST(Sdo, AbortsAreDecodedAndNamed) {
  ObjectDictionary od;
  od.add(0x1000, 0, 4, Access::kRo, 0x00020192);
  od.add(0x6040, 0, 2, Access::kRw, 0);
  SdoServer server(od, 1);
  const std::uint8_t v[2] = {1, 2};

  SdoClientTransfer missing(1, 0x60C2, 1);
  EXPECT_EQ(exchange(server, missing, missing.start_upload()), SdoClientTransfer::Result::kAborted);
  EXPECT_EQ(missing.abort_code(), sdo_abort::kNoObject);
  SdoClientTransfer sub(1, 0x1000, 3);
  EXPECT_EQ(exchange(server, sub, sub.start_upload()), SdoClientTransfer::Result::kAborted);
  EXPECT_EQ(sub.abort_code(), sdo_abort::kNoSubindex);
  SdoClientTransfer ro(1, 0x1000, 0);
  EXPECT_EQ(exchange(server, ro, ro.start_download(v)), SdoClientTransfer::Result::kAborted);
  EXPECT_EQ(ro.abort_code(), sdo_abort::kReadOnly);
  const std::uint8_t one[1] = {1};
  SdoClientTransfer shortw(1, 0x6040, 0);
  EXPECT_EQ(exchange(server, shortw, shortw.start_download(one)),
            SdoClientTransfer::Result::kAborted);
  EXPECT_EQ(shortw.abort_code(), sdo_abort::kTooShort);
  od.find(0x6040, 0)->forced_abort = sdo_abort::kDeviceState;
  SdoClientTransfer forced(1, 0x6040, 0);
  EXPECT_EQ(exchange(server, forced, forced.start_download(v)),
            SdoClientTransfer::Result::kAborted);
  EXPECT_EQ(forced.abort_code(), sdo_abort::kDeviceState);
}

TEST(Sdo, ClientAbortsAWrongToggleAndIgnoresOtherNodes) {
  SdoClientTransfer t(1, 0x1008, 0);
  t.start_upload();
  SdoMessage init;
  init.kind = SdoMessage::Kind::kInitiateUploadResp;
  init.index = 0x1008;
  init.size_indicated = true;
  init.size = 20;
  Frame next;
  bool send = false;
  // Another node's answer is not ours.
  EXPECT_EQ(t.on_frame(encode_sdo(0x582, init), next, send), SdoClientTransfer::Result::kIgnored);
  EXPECT_EQ(t.on_frame(encode_sdo(0x581, init), next, send),
            SdoClientTransfer::Result::kInProgress);
  EXPECT_EQ(next.data[0], 0x60);  // upload segment request, toggle 0
  SdoMessage seg;
  seg.kind = SdoMessage::Kind::kUploadSegmentResp;
  seg.toggle = true;  // wrong: the first segment has toggle 0
  seg.data_len = 7;
  EXPECT_EQ(t.on_frame(encode_sdo(0x581, seg), next, send), SdoClientTransfer::Result::kAborted);
  EXPECT_TRUE(send);
  EXPECT_EQ(next.data[0], 0x80);
  EXPECT_EQ(t.abort_code(), sdo_abort::kToggle);
  EXPECT_TRUE(t.client_aborted());
}

TEST(Pdo, LayoutFitsFourFramesUnderHalfTheBus) {
  PdoConfig rpdo{false, 1, 0x201, 1, {{0x6040, 0, 16}, {0x60FF, 0, 32}}};
  PdoConfig tpdo1{true, 1, 0x181, 1, {{0x6041, 0, 16}, {0x6064, 0, 32}, {0x3160, 1, 16}}};
  PdoConfig tpdo2{true, 2, 0x281, 1, {{0x606C, 0, 32}, {0x30D1, 2, 32}}};
  EXPECT_EQ(rpdo.bytes(), 6u);
  EXPECT_EQ(tpdo1.bytes(), 8u);
  EXPECT_EQ(tpdo1.entries[2].mapping_word(), 0x31600110u);
  EXPECT_EQ(tpdo1.mapping_index(), 0x1A00);
  EXPECT_EQ(rpdo.communication_index(), 0x1400);
  // 47 + 8n bits nominal: SYNC 47, 6 bytes 95, 8 bytes 111.
  EXPECT_EQ(frame_bits(0, false), 47);
  EXPECT_EQ(frame_bits(8, false), 111);
  EXPECT_EQ(frame_bits(8, true), 135);  // + floor(97 / 4) = 24 stuff bits at worst
  const PdoConfig all[] = {rpdo, tpdo1, tpdo2};
  const BusLoad l = cycle_bus_load(all, 1e-3, 1e6);
  EXPECT_EQ(l.frames, 4);
  EXPECT_EQ(l.bits_nominal, 47 + 95 + 111 + 111);
  EXPECT_NEAR(l.load_nominal, 0.364, 1e-12);
  EXPECT_LT(l.load_worst_case, 0.5);
}

TEST(Cia402, StatuswordsAndTransitions) {
  using namespace cia402;
  EXPECT_EQ(decode_statusword(0x0250), State::kSwitchOnDisabled);  // EPOS after boot
  EXPECT_EQ(decode_statusword(0x0221), State::kReadyToSwitchOn);
  EXPECT_EQ(decode_statusword(0x0233), State::kSwitchedOn);
  EXPECT_EQ(decode_statusword(0x0237), State::kOperationEnabled);
  EXPECT_EQ(decode_statusword(0x0217), State::kQuickStopActive);
  EXPECT_EQ(decode_statusword(0x0208), State::kFault);
  EXPECT_EQ(decode_statusword(0x021F), State::kFaultReactionActive);
  for (State s : {State::kSwitchOnDisabled, State::kReadyToSwitchOn, State::kSwitchedOn,
                  State::kOperationEnabled, State::kQuickStopActive, State::kFault}) {
    EXPECT_EQ(decode_statusword(encode_statusword(s)), s);
  }
  // The master's sequence reaches operation enabled in three steps from switch on disabled.
  State s = State::kSwitchOnDisabled;
  for (int i = 0; i < 3; ++i)
    s = transition(s, decode_controlword(controlword_toward(s, true), false));
  EXPECT_EQ(s, State::kOperationEnabled);
  EXPECT_EQ(transition(s, decode_controlword(controlword::kQuickStop, false)),
            State::kQuickStopActive);
  // Fault: only the rising edge of bit 7 resets it.
  EXPECT_EQ(transition(State::kFault, decode_controlword(0x0080, false)), State::kFault);
  EXPECT_EQ(transition(State::kFault, decode_controlword(0x0080, true)), State::kSwitchOnDisabled);
}

}  // namespace
}  // namespace seactl::hal::canopen
