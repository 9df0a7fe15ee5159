#include "seactl/control/rrdmjls_rig_force_controller.h"

#include <algorithm>
#include <cmath>

namespace seactl {

RrDmjlsRigForceController::RrDmjlsRigForceController(const RrDmjlsRigForceControllerParams& p)
    : p_(p) {
  if (p_.rows.compensation) {
    compensator_.emplace(p_.rows.compensation->measured, p_.rows.compensation->target,
                         p_.sample_time);
  }
}

void RrDmjlsRigForceController::reset() {
  x_prior_.setZero();
  x_post_.setZero();
  x_int_ = 0.0;
  z_.fill(0.0);
  u_.fill(0.0);
  v_z_.setZero();
  v_u_.setZero();
  if (compensator_) compensator_->reset(0.0);
  compensation_ = 0.0;
  started_ = false;
  limited_ = false;
  held_ = false;
}

double RrDmjlsRigForceController::feedback(const RrDmjlsRigRows::Mode& m, double e_f,
                                           double s_l) const {
  double v = m.k[0] * s_l + m.k[1] * e_f;
  for (int j = 0; j < p_.rows.delay; ++j) {
    v += m.k[static_cast<std::size_t>(3 + j)] * z_[static_cast<std::size_t>(j)];
  }
  for (int j = 0; j < p_.rows.drive_states; ++j) {
    v += m.k[static_cast<std::size_t>(3 + p_.rows.delay + j)] * v_z_(j);
  }
  return v;  // without the integral term
}

double RrDmjlsRigForceController::step(double f_d, double f_d_rate, const SrparRigMeasurement& y,
                                       OperationMode mode, double load_rate_reference) {
  const RrDmjlsRigRows::Mode& m = p_.rows.mode(mode);
  if (!started_) {
    // Start from the measurement, at rest: s_l = 0, phi_l from the spring's deflection.
    const double rn_over_ks = m.c(1, 1);  // rho N_p / K_s
    const double rn_j = m.c(1, 2);        // rho N_p J
    x_prior_ << 0.0, y.spring_force, (y.motor_angle - rn_over_ks * y.spring_force) / rn_j, 0.0;
    mode_ = mode;
    started_ = true;
  }
  const Eigen::Vector2d meas(y.spring_force, y.motor_angle);
  x_post_ = x_prior_ + m.l * (meas - m.c * x_prior_);
  const double e_f = x_post_(1) - f_d;
  const double s_l = x_post_(0) - load_rate_reference;
  if (mode != mode_) {
    // Bumpless transfer: the new row gives the command the old one would have.
    const RrDmjlsRigRows::Mode& old = p_.rows.mode(mode_);
    const double u_old = feedback(old, e_f, s_l) + old.k[2] * x_int_;
    x_int_ = (u_old - feedback(m, e_f, s_l)) / m.k[2];
    mode_ = mode;
  }
  const double u_r = f_d_rate / p_.rows.velocity_source_gain;
  const double u_raw = u_r + feedback(m, e_f, s_l) + m.k[2] * x_int_;
  const double u = std::clamp(u_raw, -p_.output_limit, p_.output_limit);
  limited_ = u != u_raw;
  double sent = u;
  if (compensator_) {
    const double compensated = compensator_->step(u);
    sent = std::clamp(compensated, -p_.output_limit, p_.output_limit);
    limited_ = limited_ || sent != compensated;
  }
  compensation_ = sent - u;
  // Anti-windup: hold the integral while a limit binds and the error would push further.
  const double dx = -p_.sample_time * e_f;
  const bool current_bound =
      std::abs(y.motor_current) >= p_.anti_windup_fraction * p_.current_limit;
  held_ = (limited_ || current_bound) && m.k[2] * dx * u_raw > 0.0;
  if (!held_) x_int_ += dx;
  // Shift the command history; the plant sees u_{k-D} during this sample.
  // Only entries 0..D are read: the table's own delay, not the longest a table may have.
  for (int j = p_.rows.delay; j > 0; --j) {
    z_[static_cast<std::size_t>(j)] = z_[static_cast<std::size_t>(j - 1)];
    u_[static_cast<std::size_t>(j)] = u_[static_cast<std::size_t>(j - 1)];
  }
  z_[0] = u - u_r;
  u_[0] = u;
  const auto d = static_cast<std::size_t>(p_.rows.delay);
  x_prior_ = m.a * x_post_ + m.b * u_[d];
  if (p_.rows.drive_states > 0) {
    // The lag's states at k (before their update) enter the prediction of k + 1.
    x_prior_ += m.a_v * v_u_;
    v_u_ = p_.rows.drive_a * v_u_ + p_.rows.drive_b * u_[d];
    v_z_ = p_.rows.drive_a * v_z_ + p_.rows.drive_b * z_[d];
  }
  return sent;
}

}  // namespace seactl
