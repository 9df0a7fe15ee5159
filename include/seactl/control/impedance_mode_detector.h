#pragma once

#include <Eigen/Core>
#include <array>

#include "seactl/control/mode_dwell_filter.h"
#include "seactl/estimation/ankle_impedance_estimator.h"
#include "seactl/model/operation_mode.h"

namespace seactl {

/// Which detector chooses the Markov mode (the run file's controller.mode.detector).
enum class ModeDetectorKind : std::uint8_t {
  kPaper,      ///< Eqs. 37-38 on the filtered |w_l| and |phi_l|, Table 1's thresholds
  kImpedance,  ///< the ankle's estimated impedance (Sec. 5.2's future work), this class
};

/// Everything the impedance detector needs; the bounds follow from the patient's own
/// per-mode stiffnesses, so a patient file with other impedances needs no retuning.
struct ImpedanceModeDetectorParams {
  std::array<double, kNumOperationModes> stiffness{};        ///< K_h per mode [N m/rad]
  std::array<double, kNumOperationModes> damping{};          ///< C_h per mode [N m s/rad]
  std::array<double, kNumOperationModes> inertia{};          ///< J_h per mode [kg m^2]
  Eigen::Matrix3d transition = Eigen::Matrix3d::Identity();  ///< P of Eq. 36 (jumps allowed)
  double dwell_time = 0.0;  ///< a new mode must persist this long before it is taken [s]
  /// [N m] the standard deviation of a right model's residual (torque quantization, unmodelled
  /// dynamics): the scale of the likelihood ratio.
  double residual_noise = 0.0;
  /// The log-likelihood ratio a new mode's model must gather over the current one's (Page's
  /// CUSUM) before it is taken: the detector's hysteresis.
  double threshold = 0.0;
  /// [s] memory of each model's own offset (the patient's torque as that model explains it):
  /// the estimator's memory.
  double offset_memory = 0.0;
  /// A candidate's offset, restarted, must have seen this many samples before its residual is
  /// taken for a prediction: the correlation time of the estimator's state-variable filter,
  /// 1 / (zeta w_c) (23 samples at 10 Hz), over which its filtered signals hardly change, so
  /// that a residual about a younger offset is small for any model.
  int min_offset_samples = 1;
  /// A sample adds to the CUSUM of a softer ankle only where the two models' predictions about
  /// the memory's mean differ by at least evidence_gate residual_noise: below it the sample
  /// cannot tell them apart, and what it adds is the patient's drift, not evidence (0: every
  /// sample counts).
  double evidence_gate = 0.0;
  double sample_time = 0.0;  ///< T_s [s]
};

/// Classifies the operation mode from the ankle-impedance estimator's data.
///
///   locked ankle (loaded, no motion)  -> fixed
///   moving: a change test between the modes' ankles (K_h, C_h, J_h of the patient file). Each
///   model m explains the foot's torque up to an offset of its own (the patient's torque as m
///   sees it), r_m = y - theta_m' v, tracked as b_m, the exponentially weighted mean of r_m over
///   offset_memory; its residual is e_m = r_m - b_m (b_m before this sample takes it in).
///   Each sample feeds Page's CUSUM of the Gaussian log-likelihood ratio of every allowed mode
///   j against the current one,
///     S_j = max(0, S_j + (e_cur^2 - e_j^2) / (2 sigma^2)),
///   and mode j is taken when S_j exceeds the threshold. When S_j is at 0 (no change since),
///   b_j restarts: CUSUM's estimate of the change time is its last zero, so after a change b_j
///   holds only data in which model j can be right. (Tracked over the memory instead, b_j
///   carried what model j had failed to explain before the change: at a passive -> resistive
///   switch with the ankle 0.07 rad out, (K_r - K_p) phi = 12.6 N m, which it forgot over
///   0.3-0.4 s.) A restarted b_j counts only after min_offset_samples, the filter's correlation
///   time: about a younger mean the residual of a 10 Hz-filtered signal is a near one-step
///   difference, small for any model. At a switch the new mode's offset restarts too (it held
///   data from before the change time and the filter's tail of the previous ankle), and the
///   detector holds until it is ready: no flip back on that tail. A sample whose two models
///   predict within evidence_gate sigma of each other (|(theta_cur - theta_j)' dv| about the
///   estimator's mean) adds nothing to the evidence for a softer ankle j: at a turning point of
///   a resistive ankle the patient's own drifting torque, not the ankle's impedance, is what
///   moves it, and the softer model explains a drift d tau with (K_v + K_p) / (K_h + K_v) of
///   it. The gate is one-sided because the drift is: it never favours the stiffer model, and a
///   resistive ankle moves too little to open a two-sided gate (stuck in a false passive spell
///   for 1.35 s on one seed).
///   Leaving the fixed mode (whose locked ankle no angle sensor can model) takes the allowed
///   mode with the best likelihood on the estimator's centred data at once.
///   otherwise (no excitation)         -> the mode is kept, the sums are held
/// Why a change test and not the fitted K_h-hat: right after a switch the memory holds both
/// ankles, and a one-model fit of mixed data is neither (resistive after passive it read
/// K_h-hat ~ 3 for 0.5 s: the transient is a single exponential along which stiffness and
/// damping cannot be told apart), and a comparison of the models' residual variances over the
/// memory waits until the new, smaller motion outweighs the old, larger one (0.3-0.6 s). The
/// CUSUM clamps at zero, so the evidence for the new mode starts to add up at the switch.
/// A candidate must persist for dwell_time, and only jumps the Markov chain allows (p_ij > 0,
/// Eq. 36) are taken. Arithmetic only; validate with check() before constructing.
class ImpedanceModeDetector {
 public:
  static const char* check(const ImpedanceModeDetectorParams& p);

  ImpedanceModeDetector(const ImpedanceModeDetectorParams& p, OperationMode initial);
  void reset(OperationMode initial);
  OperationMode step(const AnkleImpedanceEstimator& estimator) noexcept;

  OperationMode mode() const { return dwell_.mode(); }
  OperationMode candidate() const { return dwell_.candidate(); }
  bool changed() const { return dwell_.changed(); }
  /// The CUSUM of each mode against the current one (0 for the current).
  const std::array<double, kNumOperationModes>& evidence() const { return cusum_; }

 private:
  OperationMode classify(const AnkleImpedanceEstimator& estimator) noexcept;
  void track_offsets(const AnkleImpedanceEstimator& estimator) noexcept;

  ImpedanceModeDetectorParams p_;
  ModeDwellFilter dwell_;                            ///< Eq. 36's allowed jumps and the dwell time
  std::array<double, kNumOperationModes> cusum_{};   ///< S_j of each mode against the current
  double offset_forgetting_ = 0.0;                   ///< exp(-T_s / offset_memory)
  std::array<double, kNumOperationModes> offset_{};  ///< b_m
  std::array<double, kNumOperationModes> offset_weight_{};  ///< 0: b_m restarts
  std::array<int, kNumOperationModes> offset_samples_{};    ///< samples in b_m since its restart
  std::array<double, kNumOperationModes> residual_{};       ///< e_m of this sample
  std::array<bool, kNumOperationModes> offset_ready_{};     ///< e_m is a prediction
};

}  // namespace seactl
