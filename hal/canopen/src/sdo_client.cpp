#include "seactl/hal/canopen/sdo_client.h"

#include <chrono>
#include <cstdio>

namespace seactl::hal::canopen {

std::string object_name(std::uint16_t index, std::uint8_t sub) {
  char b[16];
  std::snprintf(b, sizeof(b), "0x%04X:%02X", static_cast<unsigned>(index),
                static_cast<unsigned>(sub));
  return b;
}

namespace {
std::string hex32(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof(b), "0x%08X", static_cast<unsigned>(v));
  return b;
}
}  // namespace

std::vector<std::uint8_t> SdoClient::transfer(std::uint16_t index, std::uint8_t sub, bool upload,
                                              std::span<const std::uint8_t> value) {
  using Clock = std::chrono::steady_clock;
  const std::string what = std::string(upload ? "reading " : "writing ") + object_name(index, sub);
  const std::string who = "node " + std::to_string(node_) + ": ";
  for (int attempt = 0; attempt <= options_.retries; ++attempt) {
    if (attempt > 0) ++retries_used_;
    SdoClientTransfer t(node_, index, sub);
    if (before_request_) before_request_();
    const can::Frame first = upload ? t.start_upload() : t.start_download(value);
    if (bus_.write(first) != can::BusStatus::kOk) {
      throw SdoError(who + "cannot send the SDO request " + what + " on " + bus_.name(),
                     sdo_abort::kGeneral);
    }
    auto deadline = Clock::now() + std::chrono::milliseconds(options_.timeout_ms);
    for (;;) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      if (left < 0) break;  // timeout: retry
      can::Received r;
      const can::BusStatus st = bus_.read(r, static_cast<int>(left) + 1);
      if (st == can::BusStatus::kTimeout) continue;
      if (st != can::BusStatus::kOk) {
        throw SdoError(who + std::string(can::to_string(st)) + " on " + bus_.name() + " " + what,
                       sdo_abort::kGeneral);
      }
      can::Frame next;
      bool send = false;
      const SdoClientTransfer::Result res = t.on_frame(r.frame, next, send);
      if (send) bus_.write(next);
      if (res == SdoClientTransfer::Result::kIgnored) {
        if (other_) other_(r);
        continue;
      }
      if (res == SdoClientTransfer::Result::kDone) return t.data();
      if (res == SdoClientTransfer::Result::kAborted) {
        throw SdoError(
            who + (t.client_aborted() ? "SDO protocol error, aborted with " : "SDO abort ") +
                hex32(t.abort_code()) + " (" + std::string(sdo_abort_name(t.abort_code())) + ") " +
                what,
            t.abort_code());
      }
      // In progress: the next segment was sent; a fresh timeout for its answer.
      deadline = Clock::now() + std::chrono::milliseconds(options_.timeout_ms);
    }
  }
  throw SdoError(who + "SDO timeout (" + std::to_string(options_.timeout_ms) + " ms, " +
                     std::to_string(options_.retries + 1) + " attempts) " + what + " on " +
                     bus_.name(),
                 sdo_abort::kTimeout);
}

std::vector<std::uint8_t> SdoClient::upload(std::uint16_t index, std::uint8_t sub) {
  return transfer(index, sub, true, {});
}

void SdoClient::download(std::uint16_t index, std::uint8_t sub,
                         std::span<const std::uint8_t> value) {
  transfer(index, sub, false, value);
}

std::uint32_t SdoClient::upload_u32(std::uint16_t index, std::uint8_t sub) {
  const std::vector<std::uint8_t> v = upload(index, sub);
  std::uint32_t out = 0;
  for (std::size_t i = 0; i < v.size() && i < 4; ++i) out |= std::uint32_t{v[i]} << (8 * i);
  return out;
}

std::string SdoClient::upload_string(std::uint16_t index, std::uint8_t sub) {
  const std::vector<std::uint8_t> v = upload(index, sub);
  std::string s(v.begin(), v.end());
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

void SdoClient::download_u8(std::uint16_t index, std::uint8_t sub, std::uint8_t v) {
  const std::uint8_t b[1] = {v};
  download(index, sub, b);
}
void SdoClient::download_u16(std::uint16_t index, std::uint8_t sub, std::uint16_t v) {
  std::uint8_t b[2];
  put_u16(b, v);
  download(index, sub, b);
}
void SdoClient::download_u32(std::uint16_t index, std::uint8_t sub, std::uint32_t v) {
  std::uint8_t b[4];
  put_u32(b, v);
  download(index, sub, b);
}

}  // namespace seactl::hal::canopen
