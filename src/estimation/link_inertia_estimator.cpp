#include "seactl/estimation/link_inertia_estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace seactl {
namespace {
constexpr double kZeta = 0.7;
// The covariance in (kg m^2)^2 per (N m)^2 of residual: 1 / sum of q''^2. The initial J_l (the
// payload file's) is trusted as much as 0.25 s of a 2 rad/s^2 acceleration (1 / (250 * 4)); at
// rest the forgetting may inflate it tenfold at most, so that the first samples of a new motion
// cannot throw the estimate about.
constexpr double kCovInitial = 1e-3;
constexpr double kCovMax = 1e-2;
}  // namespace

LinkInertiaEstimator::LinkInertiaEstimator(const LinkInertiaEstimatorParams& p)
    : p_(p),
      deflection_rate_(p.sample_time > 0.0 ? p.sample_time : 1.0,
                       std::numeric_limits<double>::infinity()) {
  if (!(p.sample_time > 0.0) || !(p.spring_stiffness > 0.0) || !(p.memory > p.sample_time) ||
      !(p.filter_cutoff > 0.0) || !(p.initial_inertia > 0.0) ||
      2.0 * std::numbers::pi * p.filter_cutoff * p.sample_time > 0.2) {
    throw std::invalid_argument(
        "LinkInertiaEstimator: positive T_s, k, J_l, memory > T_s, filter well below Nyquist");
  }
  lambda_ = 1.0 - p.sample_time / p.memory;
  window_ = std::exp(-p.sample_time / std::max(p.check_window, p.sample_time));
  wf_ = 2.0 * std::numbers::pi * p.filter_cutoff;
  reset();
}

void LinkInertiaEstimator::reset() {
  q_ = tau_ = Svf{};
  deflection_rate_.reset();
  started_ = false;
  theta_hat_ = p_.initial_inertia;
  cov_ = kCovInitial;
  res2_ = y2_ = phi2_ = 0.0;
  e_ = LinkInertiaEstimate{};
  e_.inertia = theta_hat_;
}

void LinkInertiaEstimator::filter(Svf& f, double u) const noexcept {
  // Semi-implicit Euler of y'' = w^2 (u - y) - 2 zeta w y' (stable for w T_s < 0.2).
  f.ddy = wf_ * wf_ * (u - f.y) - 2.0 * kZeta * wf_ * f.dy;
  f.dy += p_.sample_time * f.ddy;
  f.y += p_.sample_time * f.dy;
}

const LinkInertiaEstimate& LinkInertiaEstimator::update(double theta, double q,
                                                        bool is_new) noexcept {
  if (!started_) {
    // Start the filters at rest on the first sample: no transient from zero.
    q_ = Svf{q, 0.0, 0.0};
    started_ = true;
  }
  // The spring torque on the link, through the backlash's dead zone.
  const double d = theta - q, half = 0.5 * p_.backlash;
  const double rate = deflection_rate_.update(d, is_new);
  double tau = 0.0;
  if (d > half || d < -half) {
    tau = p_.spring_stiffness * (d > half ? d - half : d + half) + p_.spring_damping * rate;
  }
  filter(q_, q);
  filter(tau_, tau);
  const double phi = q_.ddy, y = tau_.y;
  // The check of the current estimate on this sample (before it learns from it).
  const double err = y - phi * theta_hat_;
  res2_ = window_ * res2_ + (1.0 - window_) * err * err;
  y2_ = window_ * y2_ + (1.0 - window_) * y * y;
  phi2_ = window_ * phi2_ + (1.0 - window_) * phi * phi;
  // Scalar RLS with forgetting.
  const double gain = cov_ * phi / (lambda_ + phi * phi * cov_);
  theta_hat_ += gain * err;
  cov_ = std::min((cov_ - gain * phi * cov_) / lambda_, kCovMax);
  e_.inertia = theta_hat_;
  e_.excitation = std::sqrt(phi2_);
  e_.residual = y2_ > 0.0 ? std::sqrt(res2_ / y2_) : 1.0;
  e_.confident = e_.excitation >= p_.min_acceleration && e_.residual < p_.confident_residual &&
                 theta_hat_ > 0.0;
  return e_;
}

}  // namespace seactl
