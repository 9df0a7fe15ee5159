#include "seactl/estimation/ankle_impedance_estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "seactl/estimation/forgetting_gain.h"

namespace seactl {
namespace {

/// The factor a = L D L' of a symmetric positive definite 3x3 a (L unit lower triangular),
/// written out: no pivoting is needed (a is a covariance plus a positive diagonal), and no square
/// root (three divisions for the pivots' reciprocals, once), so that one factor solves several
/// right-hand sides. `ok` is false if rounding left a pivot that is not positive.
struct Spd3Factor {
  double i0 = 0.0, i1 = 0.0, i2 = 0.0, l10 = 0.0, l20 = 0.0, l21 = 0.0;
  bool ok = false;

  explicit Spd3Factor(const Eigen::Matrix3d& a) noexcept {
    const double d0 = a(0, 0);
    if (!(d0 > 0.0)) return;
    i0 = 1.0 / d0;
    l10 = a(1, 0) * i0;
    l20 = a(2, 0) * i0;
    const double d1 = a(1, 1) - l10 * a(1, 0);
    if (!(d1 > 0.0)) return;
    i1 = 1.0 / d1;
    l21 = (a(2, 1) - l20 * a(1, 0)) * i1;
    const double d2 = a(2, 2) - l20 * a(2, 0) - l21 * l21 * d1;
    if (!(d2 > 0.0)) return;
    i2 = 1.0 / d2;
    ok = std::isfinite(i0 + i1 + i2 + l10 + l20 + l21);
  }

  /// (a^-1)_00 = sum_j (L^-1 e_0)_j^2 / d_j (the factor must be ok).
  double inverse_00() const noexcept {
    const double u1 = -l10;
    const double u2 = -l20 - l21 * u1;
    return i0 + u1 * u1 * i1 + u2 * u2 * i2;
  }

  /// x = a^-1 b; false, and x untouched, if the factor failed or the result is not finite.
  bool solve(const Eigen::Vector3d& b, Eigen::Vector3d& x) const noexcept {
    if (!ok) return false;
    const double z1 = b(1) - l10 * b(0);
    const double z2 = b(2) - l20 * b(0) - l21 * z1;
    const double x2 = z2 * i2;
    const double x1 = z1 * i1 - l21 * x2;
    const double x0 = b(0) * i0 - l10 * x1 - l20 * x2;
    if (!std::isfinite(x0 + x1 + x2)) return false;
    x << x0, x1, x2;
    return true;
  }
};

}  // namespace

const char* AnkleImpedanceEstimator::check(const AnkleImpedanceEstimatorParams& p) {
  if (!(p.sample_time > 0.0) || !std::isfinite(p.sample_time)) return "sample_time > 0";
  if (!(p.jacobian > 0.0) || !std::isfinite(p.jacobian)) return "jacobian > 0";
  if (!(p.platform_inertia >= 0.0) || !(p.platform_damping >= 0.0)) {
    return "platform inertia and damping >= 0";
  }
  if (!StateVariableFilter::valid(p.filter_cutoff, p.sample_time)) {
    return "filter_cutoff > 0 with 2 pi f T_s <= 0.2";
  }
  if (!(p.memory >= 10.0 * p.sample_time) || !std::isfinite(p.memory)) {
    return "memory >= 10 T_s";
  }
  if (!(p.angle_noise > 0.0) || !(p.excitation_angle > p.angle_noise) ||
      !std::isfinite(p.excitation_angle)) {
    return "0 < angle_noise < excitation_angle";
  }
  if (!(p.load_torque > 0.0) || !std::isfinite(p.load_torque)) return "load_torque > 0";
  if (!(p.spring_stiffness >= 0.0) || !std::isfinite(p.spring_stiffness) ||
      !(p.angle_error >= 0.0) || !std::isfinite(p.angle_error)) {
    return "spring_stiffness and angle_error >= 0";
  }
  if (!(p.locked_stiffness > 0.0) || !std::isfinite(p.locked_stiffness)) {
    return "locked_stiffness > 0";
  }
  if (!(p.min_fit > 0.0 && p.min_fit < 1.0)) return "min_fit in (0, 1)";
  if (!(p.initial_stiffness >= 0.0) || !(p.initial_damping >= 0.0) || !(p.initial_inertia >= 0.0) ||
      !std::isfinite(p.initial_stiffness) || !std::isfinite(p.initial_damping) ||
      !std::isfinite(p.initial_inertia)) {
    return "initial stiffness, damping and inertia >= 0";
  }
  return nullptr;
}

AnkleImpedanceEstimator::AnkleImpedanceEstimator(const AnkleImpedanceEstimatorParams& p) : p_(p) {
  if (const char* why = check(p)) {
    throw std::invalid_argument(std::string("AnkleImpedanceEstimator: expected ") + why);
  }
  lambda_ = std::exp(-p.sample_time / p.memory);
  // The memory holds (1 + lambda) / (1 - lambda) samples' worth of weight (the sum of the
  // weights squared against their sum), but the filtered signals are correlated over the
  // state-variable filter's 1 / (zeta w_c): that many samples make one independent one.
  inverse_independent_samples_ =
      1.0 / std::max(1.0, (1.0 + lambda_) / (1.0 - lambda_) * StateVariableFilter::kZeta * 2.0 *
                              std::numbers::pi * p.filter_cutoff * p.sample_time);
  phi_ = StateVariableFilter(p.filter_cutoff, p.sample_time);
  tau_ = StateVariableFilter(p.filter_cutoff, p.sample_time);
  // The filtered white angle error's covariance: the sum of the outer products of the filter's
  // response to a unit impulse, times the error's variance (the filter is stable: 2 pi f T_s
  // <= 0.2, zeta 0.7; 200 time constants is more than enough).
  StateVariableFilter f(p.filter_cutoff, p.sample_time);
  f.reset(0.0);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  const int n = static_cast<int>(std::ceil(200.0 / (2.0 * std::numbers::pi * p.filter_cutoff *
                                                    StateVariableFilter::kZeta * p.sample_time)));
  for (int k = 0; k < n; ++k) {
    f.update(k == 0 ? 1.0 : 0.0);
    const Eigen::Vector3d r(f.y(), f.dy(), f.ddy());
    cov += r * r.transpose();
  }
  cov *= p.angle_error * p.angle_error;
  const Eigen::Vector3d c(p.spring_stiffness * p.jacobian * p.jacobian, p.platform_damping,
                          p.platform_inertia);
  noise_vv_ = cov;
  noise_vy_ = -(cov * c);
  for (int i = 0; i < 3; ++i) {
    noise_cap_(i) = cov(i, i) > 0.0 ? 0.5 / cov(i, i) : std::numeric_limits<double>::infinity();
  }
  reset();
}

void AnkleImpedanceEstimator::reset() {
  started_ = false;
  m_v_.setZero();
  m_y_ = 0.0;
  s_vv_.setZero();
  s_vy_.setZero();
  s_yy_ = 0.0;
  dv_.setZero();
  dy_ = 0.0;
  s_vt_.setZero();
  time_from_mean_ = 0.0;
  drift_.setZero();
  v_.setZero();
  y_ = 0.0;
  weight_ = 0.0;
  theta_ << p_.initial_stiffness, p_.initial_damping, p_.initial_inertia;
  const double n = p_.angle_noise, t = p_.memory;
  reg_ << n * n, (n / t) * (n / t), (n / (t * t)) * (n / (t * t));
  e_ = AnkleImpedanceEstimate{};
  e_.stiffness = p_.initial_stiffness;
  e_.damping = p_.initial_damping;
  e_.inertia = p_.initial_inertia;
}

const AnkleImpedanceEstimate& AnkleImpedanceEstimator::update(double spring_force,
                                                              double ankle_angle) noexcept {
  const double torque = p_.jacobian * spring_force;
  if (!started_) {
    phi_.reset(ankle_angle);
    tau_.reset(torque);
    started_ = true;
  }
  phi_.update(ankle_angle);
  tau_.update(torque);
  const Eigen::Vector3d v(phi_.y(), phi_.dy(), phi_.ddy());
  const double y = tau_.y() - p_.platform_inertia * v(2) - p_.platform_damping * v(1);
  v_ = v;
  y_ = y;

  // Weighted moments, normalised by the weight so far (the first samples are not biased
  // towards zero); Welford-style centred (co)variances with exponential weights.
  const double g = advance_forgetting_gain(lambda_, weight_);
  const Eigen::Vector3d dv = v - m_v_;
  const double dy = y - m_y_;
  dv_ = dv;
  dy_ = dy;
  m_v_ += g * dv;
  m_y_ += g * dy;
  const double h = 1.0 - g;
  // The symmetric rank-one update on the lower triangle, mirrored (the solve reads both).
  for (int j = 0; j < 3; ++j) {
    for (int i = j; i < 3; ++i) s_vv_(i, j) = h * (s_vv_(i, j) + g * dv(i) * dv(j));
  }
  s_vv_(0, 1) = s_vv_(1, 0);
  s_vv_(0, 2) = s_vv_(2, 0);
  s_vv_(1, 2) = s_vv_(2, 1);
  s_vy_ = h * (s_vy_ + g * dv * dy);
  s_yy_ = h * (s_yy_ + g * dy * dy);
  // The sample time t as one more (centred) variable: time_from_mean = t - mean t before this
  // sample, so
  // that s_vt is the covariance of v with t over the memory (what a ramp d t in y would add to
  // s_vy, times d). After the update the mean moves by g lag; the next sample is T_s later.
  s_vt_ = h * (s_vt_ + g * time_from_mean_ * dv);
  time_from_mean_ = h * time_from_mean_ + p_.sample_time;

  e_.angle_spread = std::sqrt(std::max(s_vv_(0, 0), 0.0));
  e_.torque_spread = std::sqrt(std::max(s_yy_, 0.0));
  e_.stiffness_bound = e_.torque_spread / std::max(e_.angle_spread, p_.angle_noise);

  if (e_.angle_spread >= p_.excitation_angle) {
    e_.excitation = AnkleExcitation::kMoving;
    // (C_vv + G) theta = C_vy + G theta_prev: a weakly excited direction keeps its value.
    // Less the noise's share (errors in the variables, see the class note), at most half of any
    // direction's measured variance.
    double s = 1.0;
    for (int i = 0; i < 3; ++i) s = std::min(s, s_vv_(i, i) * noise_cap_(i));
    Eigen::Matrix3d a = s_vv_ - s * noise_vv_;
    a.diagonal() += reg_;
    const Eigen::Vector3d b = s_vy_ - s * noise_vy_ + reg_.cwiseProduct(theta_);
    const Spd3Factor chol(a);
    chol.solve(b, theta_);  // a rounding failure keeps the previous estimate
    // A patient's torque that ramps at d adds d s_vt to the right-hand side, and d times the
    // previous estimate's own sensitivity through the regularization's pull, so the estimate
    // moves by d q with q = a^-1 (s_vt + G q_prev): the drift sensitivity (see the class note;
    // exact, as the fit is linear in y and the noise's share depends on the angle alone).
    const Eigen::Vector3d rhs = s_vt_ + reg_.cwiseProduct(drift_);
    chol.solve(rhs, drift_);
    e_.drift_sensitivity = drift_(0);
    const double res = residual_variance(theta_(0), theta_(1), theta_(2));
    e_.fit = s_yy_ > 0.0 ? std::clamp(1.0 - res / s_yy_, 0.0, 1.0) : 0.0;
    // K-hat's standard error: the residual variance times the first diagonal element of the
    // inverse moment matrix (the angle's variance left once phi', phi'' and the offset have
    // explained what they can), over the memory's independent samples.
    if (chol.ok) {
      e_.stiffness_standard_error =
          std::sqrt(std::max(res, 0.0) * chol.inverse_00() * inverse_independent_samples_);
    }
    e_.confident = e_.fit >= p_.min_fit && theta_(0) > 0.0;
  } else if (e_.torque_spread >= p_.load_torque && e_.stiffness_bound >= p_.locked_stiffness) {
    e_.excitation = AnkleExcitation::kLocked;
    e_.fit = 0.0;
    e_.confident = true;
  } else {
    e_.excitation = AnkleExcitation::kNone;
    e_.confident = false;
  }
  e_.stiffness = theta_(0);
  e_.damping = theta_(1);
  e_.inertia = theta_(2);
  e_.torque_offset = m_y_ - theta_.dot(m_v_);
  return e_;
}

}  // namespace seactl
