#include "seactl/control/drive_lag_compensator.h"

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include "seactl/model/linear_discretization.h"

namespace seactl {

namespace {

/// G(z) = (n1 z + n0) / (z^2 + d1 z + d0): the exact ZOH discretization of
/// x1' = x2, x2' = -w^2 x1 - 2 zeta w x2 + w^2 u, y = K x1. With A, B discrete,
/// G(z) = C adj(zI - A) B / det(zI - A), C = [K 0]:
///   n1 = K B_1,  n0 = K (a_12 B_2 - a_22 B_1),  d1 = -tr A,  d0 = det A.
struct SecondOrderZoh {
  double n1, n0, d1, d0;
};

std::string text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

void require(bool ok, const char* which, const char* field, const std::string& expected) {
  if (!ok) {
    throw std::invalid_argument(std::string("drive lag compensator: the ") + which + " drive's " +
                                field + " must be " + expected);
  }
}

SecondOrderZoh discretize(const DriveLagModel& m, const char* which, double ts) {
  require(std::isfinite(m.gain) && m.gain > 0.0, which, "gain", "positive and finite");
  require(std::isfinite(m.natural_frequency) && m.natural_frequency > 0.0, which,
          "natural_frequency", "positive and finite [Hz]");
  require(std::isfinite(m.damping) && m.damping > 0.0, which, "damping",
          "positive and finite (a stable lag)");
  const double w = 2.0 * std::numbers::pi * m.natural_frequency;
  Eigen::MatrixXd a(2, 2), b(2, 1);
  a << 0.0, 1.0, -w * w, -2.0 * m.damping * w;
  b << 0.0, w * w;
  const DiscreteLinearSystem z = zoh_discretize(a, b, ts);
  return {m.gain * z.bd(0, 0), m.gain * (z.ad(0, 1) * z.bd(1, 0) - z.ad(1, 1) * z.bd(0, 0)),
          -(z.ad(0, 0) + z.ad(1, 1)), z.ad(0, 0) * z.ad(1, 1) - z.ad(0, 1) * z.ad(1, 0)};
}

}  // namespace

DriveLagCompensator::DriveLagCompensator(const DriveLagModel& measured, const DriveLagModel& target,
                                         double sample_time)
    : sample_time_(sample_time) {
  if (!(std::isfinite(sample_time) && sample_time > 0.0)) {
    throw std::invalid_argument("drive lag compensator: the sample time must be positive");
  }
  const SecondOrderZoh gm = discretize(measured, "measured", sample_time);
  const SecondOrderZoh gt = discretize(target, "target", sample_time);
  sampling_zero_ = -gm.n0 / gm.n1;
  if (!(std::abs(sampling_zero_) <= kMaxSamplingZero)) {
    throw std::invalid_argument(
        "drive lag compensator: the measured drive (" + text(measured.natural_frequency) +
        " Hz, zeta " + text(measured.damping) + ") has its sampling zero at " +
        text(sampling_zero_) + ", beyond +-" + text(kMaxSamplingZero) +
        ": inverted it would ring at the Nyquist frequency (retune the drive's velocity loop)");
  }
  // C(z) = (t1 z + t0)(z^2 + m1 z + m0) / ((n1 z + n0)(z^2 + p1 z + p0)), in z^-1 and
  // normalized by n1.
  const double num[4] = {gt.n1, gt.n1 * gm.d1 + gt.n0, gt.n1 * gm.d0 + gt.n0 * gm.d1,
                         gt.n0 * gm.d0};
  const double den[4] = {gm.n1, gm.n1 * gt.d1 + gm.n0, gm.n1 * gt.d0 + gm.n0 * gt.d1,
                         gm.n0 * gt.d0};
  for (int i = 0; i <= kOrder; ++i) {
    b_[static_cast<std::size_t>(i)] = num[i] / den[0];
    a_[static_cast<std::size_t>(i)] = den[i] / den[0];
  }
  reset(0.0);
}

void DriveLagCompensator::reset(double u) noexcept {
  double sb = 0.0, sa = 0.0;
  for (int i = 0; i <= kOrder; ++i) {
    sb += b_[static_cast<std::size_t>(i)];
    sa += a_[static_cast<std::size_t>(i)];
  }
  past_in_.fill(u);
  past_out_.fill(u * sb / sa);
}

double DriveLagCompensator::step(double u) noexcept {
  double y = b_[0] * u;
  for (std::size_t i = 1; i <= kOrder; ++i) {
    y += b_[i] * past_in_[i - 1] - a_[i] * past_out_[i - 1];
  }
  for (std::size_t i = kOrder - 1; i > 0; --i) {
    past_in_[i] = past_in_[i - 1];
    past_out_[i] = past_out_[i - 1];
  }
  past_in_[0] = u;
  past_out_[0] = y;
  return y;
}

std::complex<double> DriveLagCompensator::frequency_response(double frequency_hz) const noexcept {
  const std::complex<double> zi =
      std::polar(1.0, -2.0 * std::numbers::pi * frequency_hz * sample_time_);  // z^-1
  std::complex<double> n = 0.0, d = 0.0, p = 1.0;
  for (std::size_t i = 0; i <= kOrder; ++i) {
    n += b_[i] * p;
    d += a_[i] * p;
    p *= zi;
  }
  return n / d;
}

}  // namespace seactl
