#include "seactl/loop/run_metrics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace seactl::loop {
namespace {

/// The mode-detection issue's goal for K_h-hat 1 s after a switch: within 15 % of K_h.
constexpr double kStiffnessGoal = 0.15;

}  // namespace

RunMetrics::RunMetrics(bool closed_loop, double sample_time)
    : closed_loop_(closed_loop), sample_time_(sample_time) {
  // 2nd-order Butterworth high-pass at 50 Hz by the bilinear transform, pre-warped.
  const double k = std::tan(std::numbers::pi * 50.0 * sample_time);
  const double norm = 1.0 / (1.0 + std::numbers::sqrt2 * k + k * k);
  b0_ = norm;
  b1_ = -2.0 * norm;
  b2_ = norm;
  a1_ = 2.0 * (k * k - 1.0) * norm;
  a2_ = (1.0 - std::numbers::sqrt2 * k + k * k) * norm;
}

void RunMetrics::on_cycle(const CycleRecord& r) noexcept {
  ++f_.cycles;
  f_.max_abs_command = std::max(f_.max_abs_command, std::abs(r.sample.command));
  f_.drive_limited_cycles += r.drive.command_limited ? 1 : 0;
  f_.max_abs_motor_velocity = std::max(f_.max_abs_motor_velocity, std::abs(r.drive.velocity));
  f_.max_abs_drive_current = std::max(f_.max_abs_drive_current, std::abs(r.drive.current));
  if (r.controlled) {
    ++f_.controlled_cycles;
    sum_current_sq_ += r.drive.current * r.drive.current;
    // The command's spectrum over the controlled cycles.
    const double u = r.sample.command;
    const double y = b0_ * u + b1_ * x1_ + b2_ * x2_ - a1_ * y1_ - a2_ * y2_;
    if (command_samples_ > 0) sum_change_sq_ += (u - x1_) * (u - x1_);
    // Skip the filter's start transient (its first 20 ms) in the power figure.
    if (command_samples_ >= 20) {
      sum_hp_sq_ += y * y;
      sum_cmd_ += u;
      sum_cmd_sq_ += u * u;
    }
    x2_ = x1_;
    x1_ = u;
    y2_ = y1_;
    y1_ = y;
    ++command_samples_;
    const RigControlOutput& c = r.control;
    f_.max_abs_spring_force = std::max(f_.max_abs_spring_force, std::abs(c.spring_force));
    if (closed_loop_) {
      const double e = c.force_reference - c.spring_force;
      sq_track_ += e * e;
      f_.law_limited_cycles += c.command_limited ? 1 : 0;
      f_.reference_limited_cycles += c.reference_limited ? 1 : 0;
      const auto m = static_cast<std::uint8_t>(c.mode);
      if (last_controller_mode_ != 0 && m != last_controller_mode_) {
        ++f_.controller_mode_changes;
        if (!allowed_[last_controller_mode_ - 1u][m - 1u]) ++f_.forbidden_mode_changes;
      }
      last_controller_mode_ = m;
      ++controller_modes_[mode_index(c.mode)];
      // The patient's estimates.
      if (c.ankle_excitation < excitation_.size()) ++excitation_[c.ankle_excitation];
      if (c.impedance_confident) {
        ++confident_cycles_;
        if (c.ankle_excitation == 1) {  // moving: a stiffness was identified
          sum_k_[mode_index(c.mode)] += c.ankle_stiffness;
          sum_c_[mode_index(c.mode)] += c.ankle_damping;
          ++confident_[mode_index(c.mode)];
        }
      }
      f_.final_ankle_stiffness = c.ankle_stiffness;
      f_.final_ankle_stiffness_uncertainty = c.ankle_stiffness_uncertainty;
      f_.final_ankle_damping = c.ankle_damping;
      sum_tau_sq_ += c.patient_torque * c.patient_torque;
      f_.max_abs_patient_torque = std::max(f_.max_abs_patient_torque, std::abs(c.patient_torque));
    }
  }
  if (r.truth == nullptr) return;
  const hal::GroundTruth& t = *r.truth;
  if (!f_.has_ground_truth) {
    f_.has_ground_truth = true;
    f_.angle_min = f_.angle_max = t.angle;
  }
  f_.true_max_abs_spring_force = std::max(f_.true_max_abs_spring_force, std::abs(t.spring_force));
  f_.angle_min = std::min(f_.angle_min, t.angle);
  f_.angle_max = std::max(f_.angle_max, t.angle);
  f_.true_max_abs_motor_velocity =
      std::max(f_.true_max_abs_motor_velocity, std::abs(t.motor_velocity));
  f_.max_abs_current = std::max(f_.max_abs_current, t.max_abs_current);
  f_.current_limited_cycles += t.current_limited ? 1 : 0;
  limited_time_ += t.current_limited_fraction;
  f_.max_i2t_load = std::max(f_.max_i2t_load, t.i2t_load);
  if (t.patient_mode != 0) {
    ++patient_modes_[t.patient_mode - 1];
    if (last_patient_mode_ != 0 && t.patient_mode != last_patient_mode_) {
      ++f_.patient_mode_changes;
    }
    last_patient_mode_ = t.patient_mode;
  }
  if (r.controlled) {
    ++truth_cycles_;
    const double e = r.control.spring_force - t.spring_force;
    sq_estimate_ += e * e;
    f_.angle_estimate_max_error =
        std::max(f_.angle_estimate_max_error, std::abs(r.control.angle - t.angle));
    if (closed_loop_ && t.patient_mode != 0) {
      agree_ += static_cast<std::uint8_t>(r.control.mode) == t.patient_mode ? 1 : 0;
      detection(r.control, t);
    }
  }
}

void RunMetrics::detection(const RigControlOutput& c, const hal::GroundTruth& t) noexcept {
  const std::uint64_t k = cycle_index_++;
  if (k > 0 && t.patient_mode != truth_mode_) {
    if (pending_) ++f_.missed_switches;
    switch_cycle_ = k;
    pending_ = true;
    stiffness_check_pending_ = t.patient_mode != static_cast<std::uint8_t>(OperationMode::kFixed);
  }
  truth_mode_ = t.patient_mode;
  if (pending_ && static_cast<std::uint8_t>(c.mode) == t.patient_mode) {
    const double delay = static_cast<double>(k - switch_cycle_) * sample_time_;
    ++f_.detected_switches;
    sum_delay_ += delay;
    sum_delay_into_[t.patient_mode - 1u] += delay;
    ++f_.detected_switches_into[t.patient_mode - 1u];
    f_.max_detection_delay = std::max(f_.max_detection_delay, delay);
    pending_ = false;
  }
  if (stiffness_check_pending_ &&
      static_cast<double>(k - switch_cycle_) * sample_time_ >= 1.0 - 1e-9) {
    const double err = std::abs(c.ankle_stiffness - t.patient_stiffness) / t.patient_stiffness;
    sum_stiffness_error_ += err;
    f_.stiffness_error_1s_max = std::max(f_.stiffness_error_1s_max, err);
    ++f_.stiffness_checks;
    const bool within = err <= kStiffnessGoal;
    if (within) ++f_.stiffness_checks_within_15_percent;
    if (c.impedance_confident) {
      ++f_.stiffness_checks_confident;
      if (!within) ++f_.stiffness_checks_confident_off;
    }
    stiffness_check_pending_ = false;
  }
  if (t.patient_mode != static_cast<std::uint8_t>(OperationMode::kFixed)) {
    const double e = c.patient_torque - t.disturbance_torque;
    sum_tau_err_sq_ += e * e;
    ++tau_cycles_;
    f_.max_abs_true_patient_torque =
        std::max(f_.max_abs_true_patient_torque, std::abs(t.disturbance_torque));
  }
}

RunFigures RunMetrics::figures() const {
  RunFigures f = f_;
  const auto share = [](std::uint64_t n, std::uint64_t d) {
    return d > 0 ? static_cast<double>(n) / static_cast<double>(d) : 0.0;
  };
  f.force_tracking_rms_error = f.controlled_cycles > 0
                                   ? std::sqrt(sq_track_ / static_cast<double>(f.controlled_cycles))
                                   : 0.0;
  f.force_estimate_rms_error =
      truth_cycles_ > 0 ? std::sqrt(sq_estimate_ / static_cast<double>(truth_cycles_)) : 0.0;
  f.detector_agreement = share(agree_, truth_cycles_);
  f.current_limited_time = f.cycles > 0 ? limited_time_ / static_cast<double>(f.cycles) : 0.0;
  if (f.controlled_cycles > 0) {
    f.rms_drive_current = std::sqrt(sum_current_sq_ / static_cast<double>(f.controlled_cycles));
  }
  if (command_samples_ > 1) {
    f.command_change_rms = std::sqrt(sum_change_sq_ / static_cast<double>(command_samples_ - 1));
  }
  if (command_samples_ > 20) {
    const double n = static_cast<double>(command_samples_ - 20);
    const double variance = sum_cmd_sq_ / n - (sum_cmd_ / n) * (sum_cmd_ / n);
    f.command_power_above_50hz = variance > 0.0 ? std::min(1.0, sum_hp_sq_ / n / variance) : 0.0;
  }
  const auto mean = [](double sum, std::uint64_t n) {
    return n > 0 ? sum / static_cast<double>(n) : 0.0;
  };
  f.impedance_confident_fraction = share(confident_cycles_, f.controlled_cycles);
  for (std::size_t i = 0; i < excitation_.size(); ++i) {
    f.ankle_excitation_fraction[i] = share(excitation_[i], f.controlled_cycles);
  }
  f.patient_torque_rms = std::sqrt(mean(sum_tau_sq_, f.controlled_cycles));
  f.mean_detection_delay = mean(sum_delay_, f.detected_switches);
  for (std::size_t i = 0; i < kNumOperationModes; ++i) {
    f.mean_detection_delay_into[i] = mean(sum_delay_into_[i], f.detected_switches_into[i]);
  }
  f.stiffness_error_1s_mean = mean(sum_stiffness_error_, f.stiffness_checks);
  f.patient_torque_rms_error = std::sqrt(mean(sum_tau_err_sq_, tau_cycles_));
  for (std::size_t i = 0; i < kNumOperationModes; ++i) {
    f.mean_ankle_stiffness[i] = mean(sum_k_[i], confident_[i]);
    f.mean_ankle_damping[i] = mean(sum_c_[i], confident_[i]);
    f.controller_mode_fraction[i] = share(controller_modes_[i], f.controlled_cycles);
    f.patient_mode_fraction[i] = share(patient_modes_[i], f.cycles);
  }
  return f;
}

}  // namespace seactl::loop
