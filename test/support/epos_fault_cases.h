#pragma once
// The faults both EPOS axis tests inject into their virtual drive (epos_backend_test.cpp: the
// SRPAR's velocity axis in CSV; epos_torque_axis_test.cpp: the rotary joint in CST), with the
// loop fault each must latch and the reason the run must name.

#include <gtest/gtest.h>

#include <array>
#include <cctype>
#include <cstdint>
#include <string>

#include "seactl/loop/supervisor.h"

namespace seactl::test {

struct EposFaultCase {
  const char* fault;  ///< hal::epos::parse_virtual_epos_fault's text
  std::uint32_t expected_flag;
  const char* reason;
};

inline constexpr std::array<EposFaultCase, 8> kEposFaultCases{{
    {"drop-tpdo@1000:20", loop::kFaultStaleEncoder, "motor encoder stale"},
    {"late-tpdo@1000:1000000", loop::kFaultStaleEncoder, "motor encoder stale"},
    {"emcy@1000:0x8611", loop::kFaultDrive, "drive fault"},
    {"emcy@1200:0x2310", loop::kFaultDrive, "drive fault"},
    {"quick-stop@1000", loop::kFaultDrive, "drive fault"},
    {"bus-off@1000", loop::kFaultHal, "HAL read/write error"},
    {"power-cycle@1000", loop::kFaultHal, "HAL read/write error"},
    {"heartbeat-loss@1000", loop::kFaultHal, "HAL read/write error"},
}};

/// A stable test name per case: gtest's default prints the struct's bytes, pointers included,
/// which differ between the discovery run and the test run (ASLR), and a filter that matches
/// nothing would pass.
inline std::string epos_fault_case_name(const ::testing::TestParamInfo<EposFaultCase>& p) {
  std::string n = p.param.fault;
  for (char& c : n) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return n;
}

}  // namespace seactl::test
