#include "seactl/hal/sim/epos_drive_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace seactl::hal::sim {

EposDriveModel::EposDriveModel(const SrparPlatform& p)
    : h_(1.0 / p.rig_drive.current_loop_rate),
      hv_(1.0 / p.rig_drive.velocity_loop_rate),
      rad_per_count_(2.0 * std::numbers::pi / static_cast<double>(p.motor_encoder.counts_per_rev)),
      ticks_per_sample_(
          static_cast<int>(std::lround(p.sample_time * p.rig_drive.current_loop_rate))),
      velocity_divider_(static_cast<int>(
          std::lround(p.rig_drive.current_loop_rate / p.rig_drive.velocity_loop_rate))),
      kp_i_(p.rig_drive.current_kp),
      ki_i_(p.rig_drive.current_ki),
      kp_v_(p.rig_drive.velocity_kp),
      ki_v_(p.rig_drive.velocity_ki),
      alpha_v_(1.0 - std::exp(-2.0 * std::numbers::pi * p.rig_drive.velocity_filter * hv_)),
      v_max_(p.rig_drive.supply_voltage),
      i_peak_(p.drive.current_limit),
      i_rated_(p.winding.rated_current),
      tau_th_(p.winding.thermal_time_constant),
      dw_profile_(p.drive.profile_acceleration / p.rig_drive.velocity_loop_rate) {}

void EposDriveModel::reset() {
  xi_i_ = xi_v_ = i_ref_ = w_filtered_ = i2t_ = w_profiled_ = 0.0;
  have_counts_ = current_limited_ = voltage_limited_ = folded_back_ = false;
  setpoint_rate_limited_ = false;
}

void EposDriveModel::off(double current, std::int64_t counts) {
  xi_i_ = xi_v_ = i_ref_ = w_filtered_ = w_profiled_ = 0.0;
  last_counts_ = counts;
  have_counts_ = true;
  current_limited_ = voltage_limited_ = setpoint_rate_limited_ = false;
  i2t_ += (current * current - i2t_) * (h_ / tau_th_);
}

double EposDriveModel::tick(double w_set, double current, std::int64_t counts, bool velocity_tick) {
  // I2t: the winding's mean-square current, a first-order model of its heating. At the rated
  // current squared the winding sits at its rated temperature: fold back to the rated current
  // until it has cooled to 90 % of that.
  i2t_ += (current * current - i2t_) * (h_ / tau_th_);
  const double rated_sq = i_rated_ * i_rated_;
  if (i2t_ >= rated_sq) folded_back_ = true;
  if (i2t_ < 0.9 * rated_sq) folded_back_ = false;
  if (velocity_tick) {
    const double raw =
        have_counts_ ? static_cast<double>(counts - last_counts_) * rad_per_count_ / hv_ : 0.0;
    last_counts_ = counts;
    have_counts_ = true;
    w_filtered_ += alpha_v_ * (raw - w_filtered_);
    // PVM: the set-point moves toward the target by at most the profile acceleration.
    setpoint_rate_limited_ = std::abs(w_set - w_profiled_) > dw_profile_;
    w_profiled_ += std::clamp(w_set - w_profiled_, -dw_profile_, dw_profile_);
    const double e = w_profiled_ - w_filtered_;
    const double limit = folded_back_ ? i_rated_ : i_peak_;
    const double unclamped = kp_v_ * e + xi_v_;
    current_limited_ = std::abs(unclamped) > limit;
    i_ref_ = current_limited_ ? std::copysign(limit, unclamped) : unclamped;
    if (!(current_limited_ && e * unclamped > 0.0)) xi_v_ += ki_v_ * e * hv_;
  }
  const double e_i = i_ref_ - current;
  const double v = kp_i_ * e_i + xi_i_;
  voltage_limited_ = std::abs(v) > v_max_;
  if (!(voltage_limited_ && e_i * v > 0.0)) xi_i_ += ki_i_ * e_i * h_;
  return voltage_limited_ ? std::copysign(v_max_, v) : v;
}

}  // namespace seactl::hal::sim
