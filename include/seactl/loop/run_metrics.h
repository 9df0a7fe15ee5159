#pragma once

#include <array>
#include <cstdint>

#include "seactl/loop/loop_observer.h"
#include "seactl/model/operation_mode.h"

namespace seactl::loop {

/// The figures of a run, from the loop's samples. `measured` figures come from what the loop
/// read and wrote, on any backend; `truth` figures exist only when the backend is a simulator
/// (has_ground_truth) and say so wherever they are printed.
struct RunFigures {
  std::uint64_t cycles = 0;             ///< every cycle the loop ran, stop sequence included
  std::uint64_t controlled_cycles = 0;  ///< cycles the controller ran (supervisor running)
  // measured
  double max_abs_command = 0.0;            ///< written to the drive [rad/s] or [N m]
  std::uint64_t drive_limited_cycles = 0;  ///< the drive reported the command beyond its limit
  double max_abs_motor_velocity = 0.0;     ///< as the drive measured it [rad/s]
  double max_abs_drive_current = 0.0;      ///< as the drive reported it [A]
  double rms_drive_current = 0.0;          ///< over the controlled cycles [A]
  double command_change_rms = 0.0;         ///< RMS of the command sample-to-sample change
  /// Share of the command variance above 50 Hz (2nd-order Butterworth high-pass): what buzzes
  /// the motor through the belt and the ballscrew.
  double command_power_above_50hz = 0.0;
  double max_abs_spring_force = 0.0;           ///< measured F_s [N] / tau_s [N m]
  double force_tracking_rms_error = 0.0;       ///< F_d - F_s (measured), closed loop [N]
  std::uint64_t law_limited_cycles = 0;        ///< the force law at its output limit M_u
  std::uint64_t reference_limited_cycles = 0;  ///< the impedance law at the URDF effort
  std::uint64_t controller_mode_changes = 0;   ///< the gain row changed
  std::array<double, kNumOperationModes> controller_mode_fraction{};
  // ground truth (simulator only)
  bool has_ground_truth = false;
  double true_max_abs_spring_force = 0.0;
  double force_estimate_rms_error = 0.0;    ///< measured F_s vs true [N]
  double angle_estimate_max_error = 0.0;    ///< measured ankle / link angle vs true [rad]
  double detector_agreement = 0.0;          ///< share of controlled cycles mode == patient's
  double angle_min = 0.0, angle_max = 0.0;  ///< true ankle / link angle [rad]
  double true_max_abs_motor_velocity = 0.0;
  double max_abs_current = 0.0;              ///< true, max over every integration sub-step [A]
  std::uint64_t current_limited_cycles = 0;  ///< the drive at its current limit in the sample
  double current_limited_time = 0.0;         ///< share of the run's time at the current limit
  double max_i2t_load = 0.0;  ///< the drive's I2t state at its highest (1: fold-back)
  std::array<double, kNumOperationModes> patient_mode_fraction{};
  std::uint64_t patient_mode_changes = 0;  ///< the simulated patient changed mode
};

/// Accumulates RunFigures from every cycle. Arithmetic only: real-time safe.
class RunMetrics final : public LoopObserver {
 public:
  /// `closed_loop`: track F_d - F_s and the detector (not meaningful for open-loop runs).
  /// `sample_time`: the loop's T_s [s], for the command's spectrum.
  RunMetrics(bool closed_loop, double sample_time);

  void on_cycle(const CycleRecord& r) noexcept override;
  /// The figures so far (RMS values and fractions computed on the call).
  RunFigures figures() const;

 private:
  bool closed_loop_;
  RunFigures f_;
  // 50 Hz high-pass of the command (bilinear, pre-warped) and its input/output history.
  double b0_ = 0.0, b1_ = 0.0, b2_ = 0.0, a1_ = 0.0, a2_ = 0.0;
  double x1_ = 0.0, x2_ = 0.0, y1_ = 0.0, y2_ = 0.0;
  double sum_cmd_ = 0.0, sum_cmd_sq_ = 0.0, sum_hp_sq_ = 0.0, sum_change_sq_ = 0.0;
  double sum_current_sq_ = 0.0, limited_time_ = 0.0;
  std::uint64_t command_samples_ = 0;
  double sq_track_ = 0.0, sq_estimate_ = 0.0;
  std::uint64_t truth_cycles_ = 0, agree_ = 0;
  std::array<std::uint64_t, kNumOperationModes> controller_modes_{}, patient_modes_{};
  std::uint8_t last_controller_mode_ = 0, last_patient_mode_ = 0;
};

}  // namespace seactl::loop
