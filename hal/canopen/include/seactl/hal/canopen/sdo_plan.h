#pragma once

// A planned sequence of SDO accesses: what the master will write (and read) to configure a
// node, as data, so that the same list is sent by SdoClient and checked offline against the
// node's device description before anything is sent (`seactl check-config`).

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "seactl/hal/canopen/device_description.h"

namespace seactl::hal::canopen {

class SdoClient;

/// One SDO download: `size` bytes (1, 2 or 4) of `value` (two's complement for a negative one)
/// to (index, sub), and why (for messages: "producer heartbeat 10 ms").
struct SdoWrite {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint8_t size = 4;
  std::uint32_t value = 0;
  std::string why;
};

/// One SDO upload the master relies on; `optional`: its absence is handled (0x1008).
struct SdoRead {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::string why;
  bool optional = false;
};

/// Sends `writes` in order (SdoError names the first that fails).
void execute(SdoClient& sdo, std::span<const SdoWrite> writes);

/// The first access of the plan that a node with description `d` refuses, as a sentence naming
/// the object, the value, its purpose, what the description says and the abort the node would
/// send; empty if every access passes.
std::string check_plan(const DeviceDescription& d, std::span<const SdoWrite> writes,
                       std::span<const SdoRead> reads);

/// "0x6099:01 (Speed for switch search, UNSIGNED32, rw, 1..50000)".
std::string describe_entry(const DeviceDescription& d, std::uint16_t index, std::uint8_t sub);

}  // namespace seactl::hal::canopen
