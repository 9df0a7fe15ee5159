#pragma once

#include <cmath>
#include <cstdint>

#include "seactl/config/rig_config.h"
#include "seactl/hal/emergency_stop_input.h"
#include "seactl/hal/encoder_reader.h"
#include "seactl/hal/potentiometer_reader.h"

namespace seactl::hal::sim {

/// An encoder whose counts the simulated plant sets once per sample.
class SimEncoder final : public EncoderReader {
 public:
  using EncoderReader::EncoderReader;

  HalStatus read(EncoderSample& s) override {
    if (!active()) return HalStatus::kNotActive;
    s = latest_;
    return HalStatus::kOk;
  }

  /// Measures `angle`: quantized to counts (floor, as a counter does), or exact if !quantize.
  void measure(double angle, bool quantize, std::uint64_t sample) {
    const double c = angle / radians_per_count();
    latest_.counts = static_cast<std::int64_t>(std::floor(c));
    latest_.angle = quantize ? static_cast<double>(latest_.counts) * radians_per_count() : angle;
    latest_.sample = sample;
  }

 private:
  EncoderSample latest_;
};

/// A potentiometer read by an ADC of `adc_bits` over [0, V_s], whose input voltage the simulated
/// plant sets once per sample.
class SimPotentiometer final : public PotentiometerReader {
 public:
  SimPotentiometer(std::string name, const LogTaperCalibration& cal, int adc_bits)
      : PotentiometerReader(std::move(name), cal),
        full_scale_code_(static_cast<double>((std::int64_t{1} << adc_bits) - 1)) {}

  HalStatus read(PotentiometerSample& s) override {
    if (!active()) return HalStatus::kNotActive;
    s = latest_;
    return at_rail_ ? HalStatus::kOutOfRange : HalStatus::kOk;
  }

  /// The wiper sits at `voltage` (noise already added); the ADC clips and quantizes it.
  void measure(double voltage, bool quantize, std::uint64_t sample) {
    const double vs = calibration().supply_voltage();
    double code = voltage / vs * full_scale_code_;
    if (quantize) code = std::round(code);
    at_rail_ = code <= 0.0 || code >= full_scale_code_;
    code = std::fmin(std::fmax(code, 0.0), full_scale_code_);
    latest_.voltage = code / full_scale_code_ * vs;
    latest_.deflection = calibration().voltage_to_deflection(latest_.voltage);
    latest_.sample = sample;
  }

 private:
  double full_scale_code_;
  bool at_rail_ = false;
  PotentiometerSample latest_;
};

/// The operator's emergency-stop switch of sim.emergency_stop: released until its press_at, read
/// every sample until its lost_at (then its sample stops advancing, as a lost input's would).
class SimEmergencyStop final : public EmergencyStopInput {
 public:
  SimEmergencyStop(std::string name, const config::SimEmergencyStopOptions& o)
      : EmergencyStopInput(std::move(name)), o_(o) {}

  HalStatus read(EmergencyStopSample& s) override {
    if (!active()) return HalStatus::kNotActive;
    s = latest_;
    return HalStatus::kOk;
  }

  /// The input at time `t` [s] of the loop (sample `sample`): not delayed, a digital input is
  /// sampled with the cycle.
  void measure(double t, std::uint64_t sample) {
    if (t >= o_.lost_at - 1e-12) return;
    latest_.released = t < o_.press_at - 1e-12;
    latest_.sample = sample;
  }

 private:
  config::SimEmergencyStopOptions o_;
  EmergencyStopSample latest_;
};

}  // namespace seactl::hal::sim
