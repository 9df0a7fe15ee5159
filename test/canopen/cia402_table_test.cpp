// The CiA 402 drive state machine held to the standard's tables entry by entry (IEC 61800-7-201
// / CiA 402 part 2, "device control": the controlword commands with their don't-care bits, and
// the transitions 2 to 16), not only along the path the master takes (issue 24: a wrong
// transition passed every test because the drive model used by the tests had it wrong too).
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "seactl/hal/canopen/cia402.h"

namespace seactl::hal::canopen::cia402 {
namespace {

std::string name(Command c) {
  switch (c) {
    case Command::kShutdown:
      return "shutdown";
    case Command::kSwitchOn:
      return "switch on";
    case Command::kEnableOperation:
      return "enable operation";
    case Command::kDisableVoltage:
      return "disable voltage";
    case Command::kQuickStop:
      return "quick stop";
    case Command::kDisableOperation:
      return "disable operation";
    case Command::kFaultReset:
      return "fault reset";
    case Command::kNone:
      return "none";
  }
  return "?";
}

// The standard's command table, bits 7 3 2 1 0 of the controlword (x: either):
//   shutdown           0 x 1 1 0      switch on          0 0 1 1 1
//   disable voltage    0 x x 0 x      quick stop         0 x 0 1 x
//   disable operation  0 0 1 1 1      enable operation   0 1 1 1 1
//   fault reset        bit 7 rising (the other bits do not matter)
// "Switch on" and "disable operation" share a code (the state tells them apart); this
// implementation decodes both as kSwitchOn, which transition() takes as transition 5 from
// operation enabled.
Command standard_command(std::uint16_t cw) {
  const bool b0 = cw & 0x01, b1 = cw & 0x02, b2 = cw & 0x04, b3 = cw & 0x08;
  if (!b1) return Command::kDisableVoltage;
  if (!b2) return Command::kQuickStop;
  if (!b0) return Command::kShutdown;
  return b3 ? Command::kEnableOperation : Command::kSwitchOn;
}

TEST(Cia402Table, EveryControlwordDecodesAsTheStandardsCommandTableSays) {
  // Bits 0-3 in every combination, with the bits the state machine ignores (4-6 operation-mode
  // specific, 8 halt, 9-15 manufacturer's or reserved) clear and then set.
  for (std::uint16_t high : {std::uint16_t{0x0000}, std::uint16_t{0xFF70}}) {
    for (std::uint16_t low = 0; low < 16; ++low) {
      const std::uint16_t cw = high | low;
      EXPECT_EQ(name(decode_controlword(cw, false)), name(standard_command(cw)))
          << "controlword 0x" << std::hex << cw;
      // A rising bit 7 is a fault reset whatever the other bits say.
      EXPECT_EQ(decode_controlword(cw | 0x80, true), Command::kFaultReset)
          << "controlword 0x" << std::hex << (cw | 0x80);
    }
  }
}

TEST(Cia402Table, EveryStateAndCommandMovesAsTheStandardsTransitionTableSays) {
  using S = State;
  using C = Command;
  const S states[] = {
      S::kNotReadyToSwitchOn, S::kSwitchOnDisabled, S::kReadyToSwitchOn,     S::kSwitchedOn,
      S::kOperationEnabled,   S::kQuickStopActive,  S::kFaultReactionActive, S::kFault};
  const C commands[] = {
      C::kShutdown,   C::kSwitchOn, C::kEnableOperation, C::kDisableVoltage, C::kQuickStop,
      C::kFaultReset, C::kNone};
  // The standard's transitions caused by a command (the others, 0, 1, 13, 14, are the
  // device's own). Any pair not listed leaves the state as it is.
  struct Entry {
    S from;
    C cmd;
    S to;
    int number;
  };
  const Entry table[] = {
      {S::kSwitchOnDisabled, C::kShutdown, S::kReadyToSwitchOn, 2},
      {S::kReadyToSwitchOn, C::kSwitchOn, S::kSwitchedOn, 3},
      // "Switch on + enable operation" from ready: 3, then 4 on the next evaluation.
      {S::kReadyToSwitchOn, C::kEnableOperation, S::kSwitchedOn, 3},
      {S::kSwitchedOn, C::kEnableOperation, S::kOperationEnabled, 4},
      {S::kOperationEnabled, C::kSwitchOn, S::kSwitchedOn, 5},  // disable operation
      {S::kSwitchedOn, C::kShutdown, S::kReadyToSwitchOn, 6},
      {S::kReadyToSwitchOn, C::kDisableVoltage, S::kSwitchOnDisabled, 7},
      {S::kReadyToSwitchOn, C::kQuickStop, S::kSwitchOnDisabled, 7},
      {S::kOperationEnabled, C::kShutdown, S::kReadyToSwitchOn, 8},
      {S::kOperationEnabled, C::kDisableVoltage, S::kSwitchOnDisabled, 9},
      {S::kSwitchedOn, C::kDisableVoltage, S::kSwitchOnDisabled, 10},
      {S::kSwitchedOn, C::kQuickStop, S::kSwitchOnDisabled, 10},
      {S::kOperationEnabled, C::kQuickStop, S::kQuickStopActive, 11},
      {S::kQuickStopActive, C::kDisableVoltage, S::kSwitchOnDisabled, 12},
      {S::kFault, C::kFaultReset, S::kSwitchOnDisabled, 15},
      // 16 (quick stop active -> operation enabled on enable operation) exists only for the
      // quick-stop option codes 5 to 8 and is left out on purpose: the master holds a quick
      // stop until it disables the drive (controlword_toward), so enable operation in quick stop
      // active stays there (the pair is not listed, hence asserted as no transition).
  };
  int transitions = 0;
  for (S s : states) {
    for (C c : commands) {
      S expected = s;
      int number = 0;
      for (const Entry& e : table) {
        if (e.from == s && e.cmd == c) expected = e.to, number = e.number;
      }
      transitions += number != 0;
      EXPECT_EQ(to_string(transition(s, c)), to_string(expected))
          << "from " << to_string(s) << " on " << name(c)
          << (number ? " (transition " + std::to_string(number) + ")" : " (no transition)");
    }
  }
  EXPECT_EQ(transitions, 15);  // every entry of the table was looked up once
}

TEST(Cia402Table, TheMastersControlwordInEveryStateIsTheStandardsStepTowardItsGoal) {
  using S = State;
  // Enabling: the command whose transition leads toward operation enabled, in every state the
  // master can act on; a quick stop is held; fault, fault reaction and not ready get disable
  // voltage (a fault is reset by its own rising edge, not here).
  struct Step {
    S from;
    std::uint16_t enabling, disabling;
    S after_enabling;
  };
  const Step steps[] = {
      {S::kSwitchOnDisabled, controlword::kShutdown, controlword::kDisableVoltage,
       S::kReadyToSwitchOn},
      {S::kReadyToSwitchOn, controlword::kSwitchOn, controlword::kDisableVoltage, S::kSwitchedOn},
      {S::kSwitchedOn, controlword::kEnableOperation, controlword::kDisableVoltage,
       S::kOperationEnabled},
      {S::kOperationEnabled, controlword::kEnableOperation, controlword::kDisableVoltage,
       S::kOperationEnabled},
      {S::kQuickStopActive, controlword::kQuickStop, controlword::kDisableVoltage,
       S::kQuickStopActive},
      {S::kFault, controlword::kDisableVoltage, controlword::kDisableVoltage, S::kFault},
      {S::kFaultReactionActive, controlword::kDisableVoltage, controlword::kDisableVoltage,
       S::kFaultReactionActive},
      {S::kNotReadyToSwitchOn, controlword::kDisableVoltage, controlword::kDisableVoltage,
       S::kNotReadyToSwitchOn},
  };
  for (const Step& st : steps) {
    EXPECT_EQ(controlword_toward(st.from, true), st.enabling) << to_string(st.from);
    EXPECT_EQ(controlword_toward(st.from, false), st.disabling) << to_string(st.from);
    EXPECT_EQ(to_string(transition(st.from, decode_controlword(st.enabling, false))),
              to_string(st.after_enabling))
        << to_string(st.from);
    // Disabling reaches switch on disabled in one step from every state a command can leave.
    const S off = transition(st.from, decode_controlword(st.disabling, false));
    if (st.from != S::kFault && st.from != S::kFaultReactionActive &&
        st.from != S::kNotReadyToSwitchOn) {
      EXPECT_EQ(to_string(off), to_string(S::kSwitchOnDisabled)) << to_string(st.from);
    }
  }
}

TEST(Cia402Table, EveryStatuswordDecodesAsTheStandardsStateTableSays) {
  // Statusword bits 6 5 3 2 1 0 (x: either) per state:
  //   not ready 0 x 0 0 0 0, switch on disabled 1 x 0 0 0 0, ready 0 1 0 0 0 1,
  //   switched on 0 1 0 0 1 1, operation enabled 0 1 0 1 1 1, quick stop active 0 0 0 1 1 1,
  //   fault reaction active 0 x 1 1 1 1, fault 0 x 1 0 0 0.
  // Every value of those six bits, with the others (4 voltage enabled, 7 warning, 8-15) clear
  // and set.
  auto standard = [](std::uint16_t sw) {
    const int b = ((sw >> 6) & 1) << 5 | ((sw >> 5) & 1) << 4 | (sw & 0x0F);
    const int x5 = b & ~0x10;  // bit 5 masked out
    if (x5 == 0x00) return State::kNotReadyToSwitchOn;
    if (x5 == 0x20) return State::kSwitchOnDisabled;
    if (b == 0x11) return State::kReadyToSwitchOn;
    if (b == 0x13) return State::kSwitchedOn;
    if (b == 0x17) return State::kOperationEnabled;
    if (b == 0x07) return State::kQuickStopActive;
    if (x5 == 0x0F) return State::kFaultReactionActive;
    if (x5 == 0x08) return State::kFault;
    return State::kNotReadyToSwitchOn;  // reserved: the implementation's documented choice
  };
  for (std::uint16_t other : {std::uint16_t{0x0000}, std::uint16_t{0xFF90}}) {
    for (std::uint16_t bits = 0; bits < 64; ++bits) {
      const std::uint16_t sw = other | static_cast<std::uint16_t>(((bits >> 5) & 1) << 6) |
                               static_cast<std::uint16_t>(((bits >> 4) & 1) << 5) | (bits & 0x0F);
      EXPECT_EQ(to_string(decode_statusword(sw)), to_string(standard(sw)))
          << "statusword 0x" << std::hex << sw;
    }
  }
}

}  // namespace
}  // namespace seactl::hal::canopen::cia402
