#pragma once

#include <cstdint>

#include "seactl/hal/hardware_component.h"
#include "seactl/hal/log_taper.h"

namespace seactl::hal {

struct PotentiometerSample {
  double voltage = 0.0;     ///< wiper voltage as the ADC saw it [V]
  double deflection = 0.0;  ///< spring deflection through the calibration [m]
  std::uint64_t sample = 0;
};

/// A potentiometer read through an ADC, with the calibration that turns voltage into deflection.
/// read() returns kOutOfRange when the ADC sits at a rail (the deflection is then unknown).
class PotentiometerReader : public HardwareComponent {
 public:
  PotentiometerReader(std::string name, const LogTaperCalibration& calibration)
      : HardwareComponent(std::move(name)), calibration_(calibration) {}

  const LogTaperCalibration& calibration() const { return calibration_; }
  virtual HalStatus read(PotentiometerSample& sample) = 0;

 private:
  LogTaperCalibration calibration_;
};

}  // namespace seactl::hal
