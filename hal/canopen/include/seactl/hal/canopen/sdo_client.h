#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "seactl/hal/can/can_bus.h"
#include "seactl/hal/canopen/sdo.h"

namespace seactl::hal::canopen {

/// A failed SDO transfer, named: "node 1: SDO abort 0x06020000 (object does not exist in the
/// object dictionary) writing 0x60C2:01".
class SdoError : public std::runtime_error {
 public:
  SdoError(const std::string& what, std::uint32_t code) : std::runtime_error(what), code_(code) {}
  /// The abort code (0x05040000 for a timeout after every retry).
  std::uint32_t code() const { return code_; }

 private:
  std::uint32_t code_;
};

struct SdoClientOptions {
  int timeout_ms = 50;  ///< per request; EPOS answers within ~1 ms
  int retries = 2;      ///< whole transfer restarts after a timeout (aborts are not retried)
};

/// The blocking SDO client of one node over a bus: for configure time and non-real-time
/// threads only. Frames that are not this transfer's answers go to `other` (so that a boot-up
/// message or an EMCY that arrives meanwhile is not lost).
class SdoClient {
 public:
  using FrameSink = std::function<void(const can::Received&)>;

  SdoClient(can::CanBus& bus, std::uint8_t node, SdoClientOptions options, FrameSink other = {})
      : bus_(bus), node_(node), options_(options), other_(std::move(other)) {}

  std::vector<std::uint8_t> upload(std::uint16_t index, std::uint8_t sub);
  void download(std::uint16_t index, std::uint8_t sub, std::span<const std::uint8_t> value);

  std::uint32_t upload_u32(std::uint16_t index, std::uint8_t sub);
  std::string upload_string(std::uint16_t index, std::uint8_t sub);
  void download_u8(std::uint16_t index, std::uint8_t sub, std::uint8_t v);
  void download_u16(std::uint16_t index, std::uint8_t sub, std::uint16_t v);
  void download_u32(std::uint16_t index, std::uint8_t sub, std::uint32_t v);

  std::uint8_t node() const { return node_; }
  /// Called before every request (and retry) is sent: a master keeps its heartbeat going
  /// through long SDO phases with it (the drive watches that heartbeat meanwhile).
  void set_before_request(std::function<void()> f) { before_request_ = std::move(f); }
  /// Transfers retried after a timeout, since construction.
  std::uint64_t retries_used() const { return retries_used_; }

 private:
  std::vector<std::uint8_t> transfer(std::uint16_t index, std::uint8_t sub, bool upload,
                                     std::span<const std::uint8_t> value);
  can::CanBus& bus_;
  std::uint8_t node_;
  SdoClientOptions options_;
  FrameSink other_;
  std::function<void()> before_request_;
  std::uint64_t retries_used_ = 0;
};

/// Formats 0x6040:00.
std::string object_name(std::uint16_t index, std::uint8_t sub);

}  // namespace seactl::hal::canopen
