#pragma once

// The CiA 402 power state machine: the statusword decoded, and the controlword that moves a
// drive one transition toward a target (CiA 402-2, the "device control" state machine).

#include <cstdint>
#include <string_view>

namespace seactl::hal::canopen::cia402 {

enum class State : std::uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
};
std::string_view to_string(State s);

/// The state a statusword (0x6041) reports.
constexpr State decode_statusword(std::uint16_t sw) {
  if ((sw & 0x4F) == 0x00) return State::kNotReadyToSwitchOn;
  if ((sw & 0x4F) == 0x40) return State::kSwitchOnDisabled;
  if ((sw & 0x6F) == 0x21) return State::kReadyToSwitchOn;
  if ((sw & 0x6F) == 0x23) return State::kSwitchedOn;
  if ((sw & 0x6F) == 0x27) return State::kOperationEnabled;
  if ((sw & 0x6F) == 0x07) return State::kQuickStopActive;
  if ((sw & 0x4F) == 0x0F) return State::kFaultReactionActive;
  if ((sw & 0x4F) == 0x08) return State::kFault;
  return State::kNotReadyToSwitchOn;  // a reserved combination: treat as not ready
}

/// The statusword a drive in `s` reports (bits 0-6; bit 4 voltage enabled where it is).
constexpr std::uint16_t encode_statusword(State s) {
  switch (s) {
    case State::kNotReadyToSwitchOn:
      return 0x0000;
    case State::kSwitchOnDisabled:
      return 0x0040;
    case State::kReadyToSwitchOn:
      return 0x0021;
    case State::kSwitchedOn:
      return 0x0023;
    case State::kOperationEnabled:
      return 0x0037;
    case State::kQuickStopActive:
      return 0x0017;
    case State::kFaultReactionActive:
      return 0x001F;
    case State::kFault:
      return 0x0008;
  }
  return 0;
}

namespace controlword {
constexpr std::uint16_t kShutdown = 0x0006;         ///< -> ready to switch on
constexpr std::uint16_t kSwitchOn = 0x0007;         ///< -> switched on
constexpr std::uint16_t kEnableOperation = 0x000F;  ///< -> operation enabled
constexpr std::uint16_t kDisableVoltage = 0x0000;   ///< -> switch on disabled
constexpr std::uint16_t kQuickStop = 0x0002;        ///< -> quick stop active
constexpr std::uint16_t kFaultReset = 0x0080;       ///< bit 7, on its rising edge
}  // namespace controlword

/// The command a drive decodes from a controlword (CiA 402 table "device control commands").
enum class Command : std::uint8_t {
  kShutdown,
  kSwitchOn,
  kEnableOperation,
  kDisableVoltage,
  kQuickStop,
  kDisableOperation,
  kFaultReset,
  kNone,
};
constexpr Command decode_controlword(std::uint16_t cw, bool bit7_rising) {
  if (bit7_rising) return Command::kFaultReset;
  if ((cw & 0x02) == 0) return Command::kDisableVoltage;
  if ((cw & 0x04) == 0) return Command::kQuickStop;
  if ((cw & 0x0F) == 0x0F) return Command::kEnableOperation;
  if ((cw & 0x0F) == 0x07) return Command::kSwitchOn;  // also "disable operation" from enabled
  // Shutdown is "0 x 1 1 0" (bit 3 either): 0x0E too, as the standard's table has it.
  if ((cw & 0x07) == 0x06) return Command::kShutdown;
  return Command::kNone;
}

/// The drive's transition for `cmd` in state `s` (CiA 402 transitions 2-16; 5 and 16 as EPOS
/// does with quick-stop option code 6: stay in quick stop active until disabled).
State transition(State s, Command cmd);

/// The controlword that takes a drive in `s` one step toward operation enabled (target
/// enabled) or switch on disabled (otherwise); faults need reset_fault's bit-7 edge.
std::uint16_t controlword_toward(State s, bool enabled);

}  // namespace seactl::hal::canopen::cia402
