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
  std::uint64_t reference_limited_cycles = 0;  ///< the outer law at its torque limit
  std::uint64_t controller_mode_changes = 0;   ///< the gain row changed
  std::array<double, kNumOperationModes> controller_mode_fraction{};
  // the patient's estimates (SRPAR closed loop; 0 where none)
  std::array<double, kNumOperationModes> mean_ankle_stiffness{};  ///< confident K_h-hat per mode
  std::array<double, kNumOperationModes> mean_ankle_damping{};    ///< confident C_h-hat per mode
  double final_ankle_stiffness = 0.0;  ///< K_h-hat at the last controlled cycle [N m/rad]
  double final_ankle_stiffness_uncertainty = 0.0;  ///< its uncertainty there [N m/rad]
  double final_ankle_damping = 0.0;           ///< C_h-hat at the last controlled cycle [N m s/rad]
  double impedance_confident_fraction = 0.0;  ///< share of controlled cycles confident
  /// Share of controlled cycles per excitation state: none, moving, locked.
  std::array<double, 3> ankle_excitation_fraction{};
  double patient_torque_rms = 0.0;           ///< tau_h-hat of the observer, RMS [N m]
  double max_abs_patient_torque = 0.0;       ///< tau_h-hat, max [N m]
  std::uint64_t forbidden_mode_changes = 0;  ///< the gain row jumped where Eq. 36 has p_ij = 0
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
  // detection against the simulated patient (closed loop with a patient)
  std::uint64_t detected_switches = 0;  ///< patient switches the controller followed
  std::uint64_t missed_switches = 0;    ///< ... it had not followed by the patient's next switch
  double mean_detection_delay = 0.0;    ///< from the patient's switch to the controller's [s]
  double max_detection_delay = 0.0;     ///< [s]
  /// Mean delay and count per mode switched into (fixed, resistive, passive) [s].
  std::array<double, kNumOperationModes> mean_detection_delay_into{};
  std::array<std::uint64_t, kNumOperationModes> detected_switches_into{};
  /// |K_h-hat - K_h| / K_h 1 s after each switch into resistive or passive (if still there).
  double stiffness_error_1s_mean = 0.0, stiffness_error_1s_max = 0.0;
  std::uint64_t stiffness_checks = 0;  ///< switches that reached their 1 s check
  /// Of them, the checks with K_h-hat within 15 % of the patient's (the goal).
  std::uint64_t stiffness_checks_within_15_percent = 0;
  /// Of them, the checks at which the estimate claimed confidence, and those of these off by
  /// more than 15 % (a confident K_h-hat that is wrong: what a user must never be shown).
  std::uint64_t stiffness_checks_confident = 0, stiffness_checks_confident_off = 0;
  /// tau_h-hat - tau_h, RMS over the controlled cycles outside the fixed mode (where the locked
  /// ankle's torque and the patient's own cannot be told apart) [N m].
  double patient_torque_rms_error = 0.0;
  double max_abs_true_patient_torque = 0.0;  ///< max |tau_h| over those cycles [N m]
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
  /// The jumps the Markov chain allows (p_ij > 0 of Eq. 36); without it every jump is allowed.
  void set_allowed_transitions(
      const std::array<std::array<bool, kNumOperationModes>, kNumOperationModes>& allowed) {
    allowed_ = allowed;
  }

 private:
  void detection(const RigControlOutput& c, const hal::GroundTruth& t) noexcept;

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
  double sample_time_ = 0.0;
  std::array<std::array<bool, kNumOperationModes>, kNumOperationModes> allowed_{
      {{true, true, true}, {true, true, true}, {true, true, true}}};
  // The patient's estimates.
  std::array<double, kNumOperationModes> sum_k_{}, sum_c_{};
  std::array<std::uint64_t, kNumOperationModes> confident_{};
  std::array<std::uint64_t, 3> excitation_{};
  std::uint64_t confident_cycles_ = 0;
  double sum_tau_sq_ = 0.0;
  // Detection.
  std::uint64_t cycle_index_ = 0;
  std::uint8_t truth_mode_ = 0;
  std::uint64_t switch_cycle_ = 0;  ///< the patient's last switch
  bool pending_ = false;            ///< not yet followed by the controller
  bool stiffness_check_pending_ = false;
  double sum_delay_ = 0.0, sum_stiffness_error_ = 0.0;
  std::array<double, kNumOperationModes> sum_delay_into_{};
  double sum_tau_err_sq_ = 0.0;
  std::uint64_t tau_cycles_ = 0;
};

}  // namespace seactl::loop
