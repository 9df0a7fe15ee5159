#pragma once

#include <array>
#include <cmath>
#include <numbers>

namespace seactl {

/// The fourth-order Butterworth high-pass at f_c, sampled at T_s: two second-order sections
/// s^2 / (s^2 + (w_c / Q) s + w_c^2) with Q = 1 / (2 cos(pi/8)) and 1 / (2 cos(3 pi/8)), by the
/// bilinear transform with w_c prewarped, K = tan(pi f_c T_s) (f_c below the Nyquist
/// frequency), each in direct form I. Fixed size, no allocation: the loop watchdog's
/// oscillation detector runs it at 1 kHz; the patient identification runs it over a record.
class ButterworthHighPass4 {
 public:
  ButterworthHighPass4() = default;
  ButterworthHighPass4(double cutoff, double sample_time) {
    const double k = std::tan(std::numbers::pi * cutoff * sample_time);
    const double q[2] = {0.5 / std::cos(std::numbers::pi / 8.0),
                         0.5 / std::cos(3.0 * std::numbers::pi / 8.0)};
    for (int i = 0; i < 2; ++i) {
      Section& f = sections_[static_cast<std::size_t>(i)];
      const double n = 1.0 / (1.0 + k / q[i] + k * k);
      f.b0 = n;
      f.b1 = -2.0 * n;
      f.b2 = n;
      f.a1 = 2.0 * (k * k - 1.0) * n;
      f.a2 = (1.0 - k / q[i] + k * k) * n;
    }
  }
  double step(double u) { return sections_[1].step(sections_[0].step(u)); }
  /// At rest: past inputs and outputs 0.
  void reset() {
    for (Section& f : sections_) f.x1 = f.x2 = f.y1 = f.y2 = 0.0;
  }

 private:
  struct Section {
    double b0 = 0.0, b1 = 0.0, b2 = 0.0, a1 = 0.0, a2 = 0.0;
    double x1 = 0.0, x2 = 0.0, y1 = 0.0, y2 = 0.0;
    double step(double u) {
      const double y = b0 * u + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
      x2 = x1;
      x1 = u;
      y2 = y1;
      y1 = y;
      return y;
    }
  };
  std::array<Section, 2> sections_{};
};

}  // namespace seactl
