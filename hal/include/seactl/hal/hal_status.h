#pragma once

#include <cstdint>
#include <string_view>

namespace seactl::hal {

/// What a HAL call returns instead of throwing: read() and write() run in the real-time loop.
enum class HalStatus : std::uint8_t {
  kOk,
  kNotActive,           ///< the component is not in the active lifecycle state
  kStale,               ///< no new data since the last read
  kOutOfRange,          ///< a sensor reads at its rail: the value cannot be trusted
  kCommunicationError,  ///< bus or device did not answer
  kDeviceFault,         ///< the device reports a fault
  kInvalidCommand,      ///< the command was rejected (non-finite, wrong mode); not applied
  kInvalidTransition,   ///< a lifecycle call that is not allowed in the current state
};

constexpr std::string_view to_string(HalStatus s) {
  switch (s) {
    case HalStatus::kOk:
      return "ok";
    case HalStatus::kNotActive:
      return "not active";
    case HalStatus::kStale:
      return "stale";
    case HalStatus::kOutOfRange:
      return "out of range";
    case HalStatus::kCommunicationError:
      return "communication error";
    case HalStatus::kDeviceFault:
      return "device fault";
    case HalStatus::kInvalidCommand:
      return "invalid command";
    case HalStatus::kInvalidTransition:
      return "invalid lifecycle transition";
  }
  return "unknown";
}

}  // namespace seactl::hal
