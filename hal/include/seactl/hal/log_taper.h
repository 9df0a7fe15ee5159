#pragma once

namespace seactl::hal {

/// Calibration of a logarithmic (audio-taper) slide potentiometer measuring spring deflection.
///
/// Wiper position u = 1/2 + x / travel in [0, 1] for deflection x; voltage
///   V = V_s (b^u - 1) / (b - 1),
/// the usual exponential model of a log taper with base b > 1 (b -> 1 is linear). The inverse,
///   u = log_b(1 + V (b - 1) / V_s),
/// is what the reader applies. Pure arithmetic: real-time safe.
class LogTaperCalibration {
 public:
  LogTaperCalibration(double supply_voltage, double travel, double taper_base);

  double supply_voltage() const { return supply_voltage_; }
  double travel() const { return travel_; }
  double taper_base() const { return base_; }

  double deflection_to_voltage(double deflection) const;
  double voltage_to_deflection(double voltage) const;
  /// dV/dx at deflection x [V/m]: the sensitivity, lowest at the low end of the taper.
  double sensitivity(double deflection) const;

 private:
  double supply_voltage_;
  double travel_;
  double base_;
  double log_base_;
};

}  // namespace seactl::hal
