#pragma once

#include <cstdint>
#include <numbers>

#include "seactl/hal/hardware_component.h"

namespace seactl::hal {

struct EncoderSample {
  std::int64_t counts = 0;  ///< accumulated counts since activation
  double angle = 0.0;       ///< counts * radians_per_count() [rad]
  std::uint64_t sample = 0;
};

/// An incremental or absolute encoder read as counts with a fixed scale.
class EncoderReader : public HardwareComponent {
 public:
  EncoderReader(std::string name, std::int64_t counts_per_rev)
      : HardwareComponent(std::move(name)), counts_per_rev_(counts_per_rev) {}

  std::int64_t counts_per_rev() const { return counts_per_rev_; }
  double radians_per_count() const {
    return 2.0 * std::numbers::pi / static_cast<double>(counts_per_rev_);
  }

  virtual HalStatus read(EncoderSample& sample) = 0;

 private:
  std::int64_t counts_per_rev_;
};

}  // namespace seactl::hal
