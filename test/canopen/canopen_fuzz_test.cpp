// Randomized test of every decoder and of the SDO client and server state machines: 200,000
// random frames (biased toward the CANopen identifiers and command bytes that matter) and
// 20,000 random SDO conversations. No crash, no hang, no undefined behaviour (run it under
// the sanitizer preset), and the invariants below on whatever they accept.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "seactl/hal/canopen/cia402.h"
#include "seactl/hal/canopen/frames.h"
#include "seactl/hal/canopen/sdo.h"

namespace seactl::hal::canopen {
namespace {

Frame random_frame(std::mt19937_64& rng) {
  std::uniform_int_distribution<unsigned> byte(0, 255);
  Frame f{};
  const unsigned pick = byte(rng) % 8;
  static constexpr canid_t bases[] = {0x000, 0x080, 0x180, 0x580, 0x600, 0x700, 0x280, 0x200};
  f.can_id = pick < 7 ? bases[pick] + (byte(rng) % 130) : static_cast<canid_t>(rng());
  f.len = static_cast<std::uint8_t>(byte(rng) % 10);  // 8 and 9: out of range too
  for (auto& d : f.data) d = static_cast<std::uint8_t>(byte(rng));
  if (byte(rng) < 128) {
    // Command bytes the SDO machines branch on.
    static constexpr std::uint8_t cs[] = {0x00, 0x01, 0x10, 0x11, 0x20, 0x30, 0x40, 0x41,
                                          0x43, 0x4F, 0x60, 0x70, 0x80, 0x23, 0x21, 0x0B};
    f.data[0] = cs[byte(rng) % 16];
  }
  return f;
}

TEST(CanopenFuzz, DecodersAcceptOnlyWellFormedFrames) {
  std::mt19937_64 rng(11);
  int accepted = 0;
  for (int i = 0; i < 200000; ++i) {
    Frame f = random_frame(rng);
    if (f.len > 8) f.len = 8 + (f.len & 1);  // a corrupt len: decoders must not read past it
    const CobId c = classify(f);
    if (const auto n = decode_nmt(f)) {
      EXPECT_EQ(f.len, 2);
      EXPECT_LE(n->node, 127);
      EXPECT_EQ(c.function, Function::kNmt);
      ++accepted;
    }
    if (const auto h = decode_heartbeat(f)) {
      EXPECT_EQ(c.function, Function::kHeartbeat);
      EXPECT_EQ(decode_heartbeat(encode_heartbeat(h->node, h->state))->state, h->state);
      ++accepted;
    }
    if (const auto e = decode_emcy(f)) {
      EXPECT_EQ(c.function, Function::kEmcy);
      const Frame back = encode_emcy(*e);
      EXPECT_EQ(0, std::memcmp(back.data, f.data, 8));
      EXPECT_FALSE(emcy_name(e->error_code).empty());
      ++accepted;
    }
    for (bool from_client : {true, false}) {
      if (const auto m = decode_sdo(f, from_client)) {
        EXPECT_LE(m->data_len, 7);
        // Encoding the decoded message and decoding again gives the same meaning.
        const auto again = decode_sdo(encode_sdo(0x581, *m), from_client);
        ASSERT_TRUE(again);
        EXPECT_EQ(again->kind, m->kind);
        EXPECT_EQ(again->data_len, m->data_len);
        EXPECT_FALSE(sdo_abort_name(m->abort_code).empty());
        ++accepted;
      }
    }
    const auto sw = static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
    const cia402::State s = cia402::decode_statusword(sw);
    EXPECT_EQ(cia402::decode_statusword(cia402::encode_statusword(s)), s);
    (void)cia402::transition(s, cia402::decode_controlword(sw, (f.data[2] & 1) != 0));
  }
  EXPECT_GT(accepted, 10000);  // the bias reaches the decoders' accepting paths
}

TEST(CanopenFuzz, SdoServerAndClientSurviveRandomConversations) {
  std::mt19937_64 rng(402);
  ObjectDictionary od;
  od.add(0x1000, 0, 4, Access::kRo, 0x00020192);
  od.add(0x6040, 0, 2, Access::kRw);
  od.add(0x60FF, 0, 4, Access::kRw);
  od.add_string(0x1008, 0, "EPOS4 fuzz");
  od.add_string(0x2000, 0, "");
  od.find(0x2000, 0)->access = Access::kRw;
  SdoServer server(od, 1);
  int done = 0;
  for (int conv = 0; conv < 20000; ++conv) {
    static constexpr std::uint16_t idx[] = {0x1000, 0x6040, 0x60FF, 0x1008, 0x2000, 0x60C2};
    SdoClientTransfer t(1, idx[rng() % 6], static_cast<std::uint8_t>(rng() % 2));
    std::vector<std::uint8_t> value(rng() % 40);
    for (auto& b : value) b = static_cast<std::uint8_t>(rng());
    Frame request = (rng() & 1) ? t.start_upload() : t.start_download(value);
    for (int step = 0; step < 20; ++step) {
      // Now and then a random frame replaces the request or the response (a noisy bus).
      if (rng() % 8 == 0) request = random_frame(rng);
      request.can_id = kSdoRxBase + 1;
      std::optional<Frame> response = server.handle(request);
      if (!response) break;
      if (rng() % 8 == 0) {
        response = random_frame(rng);
        response->can_id = kSdoTxBase + 1;
      }
      Frame next;
      bool send = false;
      const auto r = t.on_frame(*response, next, send);
      if (r == SdoClientTransfer::Result::kDone) {
        ++done;
        EXPECT_LE(t.data().size(), kMaxSdoValue);
        break;
      }
      if (r != SdoClientTransfer::Result::kInProgress) break;
      ASSERT_TRUE(send);
      request = next;
    }
    // The dictionary keeps its fixed sizes whatever was written.
    std::vector<std::uint8_t> v;
    ASSERT_EQ(od.read(0x60FF, 0, v), 0u);
    EXPECT_EQ(v.size(), 4u);
    EXPECT_EQ(od.get(0x1000, 0), 0x00020192u);
  }
  EXPECT_GT(done, 2000);
}

}  // namespace
}  // namespace seactl::hal::canopen
