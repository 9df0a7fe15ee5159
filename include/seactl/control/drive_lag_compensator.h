#pragma once

#include <array>
#include <complex>
#include <numbers>

namespace seactl {

/// A drive's closed velocity loop after its transport delay, as `seactl identify` fits it:
///   w_m / u = K w_n^2 / (s^2 + 2 zeta w_n s + w_n^2),  w_n = 2 pi natural_frequency.
struct DriveLagModel {
  double gain = 0.0;               ///< K [-]
  double natural_frequency = 0.0;  ///< w_n / 2 pi [Hz]
  double damping = 0.0;            ///< zeta [-]
  /// How much later than the command the lag follows a slow one: 2 zeta / w_n [s].
  double lag_delay() const noexcept {
    return 2.0 * damping / (2.0 * std::numbers::pi * natural_frequency);
  }
};

/// A measured drive and the drive a force design was made for: the command goes through
/// DriveLagCompensator(measured, target) before it is sent.
struct DriveCompensation {
  DriveLagModel measured;
  DriveLagModel target;
};

/// A command prefilter that makes a measured drive answer as a target drive does: with the
/// command held over each sample (the drive's zero-order hold),
///   C(z) = G_target(z) / G_measured(z),
/// G(z) the exact ZOH discretization of a DriveLagModel. Then the measured drive driven through
/// C reproduces the target drive at every sample instant (between them the two differ: the
/// spring, integrating the velocity, sees 1e-6 to 1e-4 of the loop's response), and a force
/// design made for the target runs on a rig whose drive is tuned otherwise. Issue 21: the
/// velocity loop x 0.3 (21 Hz instead of 117 Hz) tracked 2.094 N with a robust design for its
/// own lag, and 1.003 N through this prefilter with the design for the modelled drive, at
/// 1.34 and 1.38 A rms.
///
/// Each G(z) of a second-order lag is n1 (z - z0) / (z^2 + d1 z + d0) (relative degree one in
/// z), so C is a ratio of cubics; its poles are the target's poles and the measured lag's
/// sampling zero z0. That zero is real and negative and goes to -1 as w_n T_s goes to 0
/// (Astrom, Hagander and Sternby 1984): inverted, it rings at the Nyquist frequency with
/// |z0|^k. The constructor refuses a measured lag whose |z0| is above max_sampling_zero (a drive
/// too slow against the sample rate to be inverted without that ringing), and models it names
/// as not positive; it allocates. step() is plain arithmetic.
class DriveLagCompensator {
 public:
  static constexpr int kOrder = 3;
  /// The largest |z0| accepted: ringing that decays to 1 % within 44 samples.
  static constexpr double kMaxSamplingZero = 0.9;

  /// Throws std::invalid_argument naming the model and the field that is wrong.
  DriveLagCompensator(const DriveLagModel& measured, const DriveLagModel& target,
                      double sample_time);

  /// At rest under a constant command u: every past input u, every past output C(1) u.
  void reset(double u) noexcept;
  /// One sample: the command to send for the command u meant for the target drive.
  double step(double u) noexcept;

  /// C(e^{j 2 pi f T_s}).
  std::complex<double> frequency_response(double frequency_hz) const noexcept;
  /// The measured lag's sampling zero z0 (a pole of C).
  double sampling_zero() const noexcept { return sampling_zero_; }
  /// b_0 .. b_3 and a_0 = 1, a_1 .. a_3 of C(z) = sum b_i z^-i / sum a_i z^-i.
  const std::array<double, kOrder + 1>& numerator() const noexcept { return b_; }
  const std::array<double, kOrder + 1>& denominator() const noexcept { return a_; }

 private:
  std::array<double, kOrder + 1> b_{}, a_{};
  std::array<double, kOrder> past_in_{}, past_out_{};  // [0]: the last sample
  double sample_time_ = 0.0;
  double sampling_zero_ = 0.0;
};

}  // namespace seactl
