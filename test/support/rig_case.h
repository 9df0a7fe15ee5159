#pragma once
// A test parameter for "both rigs": a shipped run file (relative to config/), the name gtest
// prints, and whether it is the SRPAR's (the EPOS backend's velocity axis) or the rotary
// joint's (its torque axis).
#include <ostream>

namespace seactl::test {

struct RigCase {
  const char* file;
  const char* name;
  bool srpar;
};
inline void PrintTo(const RigCase& c, std::ostream* os) { *os << c.name; }

}  // namespace seactl::test
