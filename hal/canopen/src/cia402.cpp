#include "seactl/hal/canopen/cia402.h"

namespace seactl::hal::canopen::cia402 {

std::string_view to_string(State s) {
  switch (s) {
    case State::kNotReadyToSwitchOn:
      return "not ready to switch on";
    case State::kSwitchOnDisabled:
      return "switch on disabled";
    case State::kReadyToSwitchOn:
      return "ready to switch on";
    case State::kSwitchedOn:
      return "switched on";
    case State::kOperationEnabled:
      return "operation enabled";
    case State::kQuickStopActive:
      return "quick stop active";
    case State::kFaultReactionActive:
      return "fault reaction active";
    case State::kFault:
      return "fault";
  }
  return "unknown";
}

State transition(State s, Command cmd) {
  switch (s) {
    case State::kNotReadyToSwitchOn:
    case State::kFaultReactionActive:
      return s;  // the device leaves these by itself
    case State::kFault:
      return cmd == Command::kFaultReset ? State::kSwitchOnDisabled : s;  // 15
    case State::kSwitchOnDisabled:
      return cmd == Command::kShutdown ? State::kReadyToSwitchOn : s;  // 2
    case State::kReadyToSwitchOn:
      if (cmd == Command::kSwitchOn) return State::kSwitchedOn;         // 3
      if (cmd == Command::kEnableOperation) return State::kSwitchedOn;  // 3 (then 4)
      if (cmd == Command::kDisableVoltage || cmd == Command::kQuickStop) {
        return State::kSwitchOnDisabled;  // 7
      }
      return s;
    case State::kSwitchedOn:
      if (cmd == Command::kEnableOperation) return State::kOperationEnabled;  // 4
      if (cmd == Command::kShutdown) return State::kReadyToSwitchOn;          // 6
      if (cmd == Command::kDisableVoltage || cmd == Command::kQuickStop) {
        return State::kSwitchOnDisabled;  // 10
      }
      return s;
    case State::kOperationEnabled:
      if (cmd == Command::kSwitchOn) return State::kSwitchedOn;              // 5
      if (cmd == Command::kShutdown) return State::kReadyToSwitchOn;         // 8
      if (cmd == Command::kDisableVoltage) return State::kSwitchOnDisabled;  // 9
      if (cmd == Command::kQuickStop) return State::kQuickStopActive;        // 11
      return s;
    case State::kQuickStopActive:
      if (cmd == Command::kDisableVoltage) return State::kSwitchOnDisabled;  // 12
      return s;
  }
  return s;
}

std::uint16_t controlword_toward(State s, bool enabled) {
  using namespace controlword;
  if (!enabled) return kDisableVoltage;
  switch (s) {
    case State::kSwitchOnDisabled:
      return kShutdown;
    case State::kReadyToSwitchOn:
      return kSwitchOn;
    case State::kSwitchedOn:
    case State::kOperationEnabled:
      return kEnableOperation;
    case State::kQuickStopActive:
      return kQuickStop;  // held until disabled (quick-stop option 6)
    default:
      return kDisableVoltage;
  }
}

}  // namespace seactl::hal::canopen::cia402
