#pragma once

#include <cstdint>

#include "seactl/hal/hardware_component.h"

namespace seactl::hal {

struct EmergencyStopSample {
  /// The switch is released and its circuit closed. A normally-closed emergency-stop circuit
  /// (ISO 13850, IEC 60204-1) reads open for a press, a broken wire, a pulled connector and a
  /// lost supply alike: every one of them is `released == false`.
  bool released = false;
  std::uint64_t sample = 0;  ///< advances with every new reading of the input
};

/// The operator's emergency-stop (or hand) switch, read through a digital input. Its press is a
/// quick stop within the cycle that reads it (docs/safety.md). It supplements and does not
/// replace the hardware emergency stop that removes the drive's power (its STO inputs).
class EmergencyStopInput : public HardwareComponent {
 public:
  using HardwareComponent::HardwareComponent;
  virtual HalStatus read(EmergencyStopSample& sample) = 0;
};

}  // namespace seactl::hal
