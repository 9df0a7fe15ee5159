#pragma once

#include <array>
#include <optional>

#include "seactl/control/discrete_filter.h"
#include "seactl/control/impedance_law.h"
#include "seactl/control/impedance_mode_detector.h"
#include "seactl/control/load_reference_model.h"
#include "seactl/control/mode_detector.h"
#include "seactl/control/rig_controller.h"
#include "seactl/control/rrdmjls_force_controller.h"
#include "seactl/control/rrdmjls_gain_table.h"
#include "seactl/control/rrdmjls_rig_force_controller.h"
#include "seactl/control/velocity_loop_inverse.h"
#include "seactl/control/virtual_wall.h"
#include "seactl/estimation/ankle_impedance_estimator.h"
#include "seactl/estimation/patient_torque_observer.h"
#include "seactl/estimation/srpar_estimator.h"
#include "seactl/model/signal_profile.h"
#include "seactl/model/srpar_platform.h"
#include "seactl/model/state_space.h"

namespace seactl {

/// Where the Markov mode theta (the gain row) comes from.
enum class ModeSource : std::uint8_t {
  kDetector,  ///< the mode detector of Eqs. 37-38
  kConstant,  ///< held at the initial mode
  /// A mode schedule known in advance (mode_schedule): what "given the true mode" means for a
  /// simulated patient whose switching is scripted; experiments use it as the reference.
  kSchedule,
};

/// What the force law tracks.
enum class ReferenceType : std::uint8_t {
  kForce,      ///< a force profile F_d(t)
  kImpedance,  ///< the impedance law of Eq. 22 around a trajectory phi_l^d(t)
};

/// Everything the SRPAR controller needs, in SI units; the configuration layer fills it.
struct SrparControllerParams {
  ControllerType type = ControllerType::kOpenLoop;
  SignalProfile open_loop_command;  ///< kOpenLoop: motor velocity [rad/s]
  double velocity_cutoff = 0.0;     ///< rate filters of the estimator [Hz]
  double output_limit = 0.0;        ///< M_u of the force laws [rad/s]
  RrDmjlsGainTable gain_table;      ///< kRrDmjls (the paper's rows, or the rig design's)
  double current_limit = 0.0;       ///< the drive's current limit [A], for anti-windup
  StateSpace hinf_filter;           ///< kHinf: discrete, force error [N] -> w_m [rad/s]
  ModeSource mode_source = ModeSource::kConstant;
  OperationMode initial_mode = OperationMode::kFixed;
  ModeDetectorParams detector;
  SignalProfile mode_schedule;  ///< kSchedule: steps of the mode number (1 fixed .. 3 passive)
  ModeDetectorKind detector_kind = ModeDetectorKind::kPaper;  ///< which detector, if kDetector
  /// Estimate the patient's ankle impedance and torque every cycle (telemetry; required by
  /// the impedance detector). Closed-loop runs from a run file always do.
  bool estimate_patient = false;
  AnkleImpedanceEstimatorParams impedance_estimator;
  PatientTorqueObserverParams torque_observer;
  ImpedanceModeDetectorParams impedance_detector;
  std::array<double, kNumOperationModes> patient_inertia{};  ///< J_h per mode, for the observer
  std::array<double, kNumOperationModes> patient_damping{};  ///< C_h per mode, for the observer
  /// K_h per mode: with J_h and C_h, the nominal ankle of the rig law's load reference
  /// (LoadReferenceModel) for a force profile.
  std::array<double, kNumOperationModes> patient_stiffness{};
  /// The fastest the patient's own torque ramps in each mode [N m/s]: with the estimate's
  /// drift_sensitivity it bounds how much of K_h-hat a drifting push can be; with K_h-hat's
  /// standard error added, the published uncertainty.
  std::array<double, kNumOperationModes> patient_torque_rate{};
  /// K_h-hat of a moving ankle is confident only while that uncertainty is at most this share of
  /// it (and the fit explains min_fit of the torque): 15 %, the stiffness goal of the
  /// mode-detection issue (README).
  double stiffness_tolerance = 0.15;
  ReferenceType reference = ReferenceType::kForce;
  SignalProfile force_reference;  ///< kForce: F_d(t) [N]
  /// kForce with the rig design's law: take the profile as a signal that arrives as it goes
  /// (as the impedance law's F_d does: its rate differenced, nothing fed forward early, no
  /// load model, no inverse of the drive's loop), not as one known ahead. The loop then runs as
  /// its design predicts it (predict_rig_loop): what `seactl verify` measures. No run file
  /// sets it.
  bool force_reference_online = false;
  ImpedanceLawParams impedance;  ///< kImpedance
  /// The prescription's virtual wall, added to F_d of either reference (margin 0: none).
  VirtualWallParams wall;
};

/// The SRPAR controller of one cycle, Fig. 3/4 of the paper: estimate -> mode detector (Eqs.
/// 37-38) -> outer law (force reference, or impedance Eq. 22) -> force law (RR-DMJLS Eq. 46 or
/// the H-infinity filter) -> command. A plain object: no I/O, no clock, and step() allocates
/// nothing; everything is sized in the constructor.
class SrparController final : public RigController {
 public:
  SrparController(const SrparPlatform& platform, const SrparControllerParams& params);

  void reset() override;
  /// reset(), then the reference starts from the measured pose: phi_l^d = (1 - b) phi_l0 +
  /// b phi_l^d(t) (impedance) or F_d = (1 - b) F_s0 + b F_d(t) (force), with
  /// b = (1 - cos(pi (t - time) / ramp)) / 2 going 0 -> 1 with zero slope at both ends, so that
  /// neither the reference nor its rate jumps.
  void resume(double time, double ramp) override;
  const RigControlOutput& step(const RigReadings& in) override;
  /// The force laws release (F_d scaled by s, its rate by the product rule); open loop cannot.
  bool can_release_force() const override { return params_.type != ControllerType::kOpenLoop; }
  void set_force_release(double scale, double scale_rate) override {
    release_scale_ = scale;
    release_rate_ = scale_rate;
  }
  const RigControlOutput& output() const override { return out_; }
  ControllerType type() const override { return params_.type; }

  /// The estimator's view of this cycle (all of Eq. 20's measured state).
  const SrparEstimate& estimate() const { return estimator_.last(); }
  const ModeDetector& detector() const { return detector_; }
  /// The rig design's force law, if it runs (its Kalman estimate, integral state).
  const RrDmjlsRigForceController* rig_force_law() const {
    return rrdmjls_rig_ ? &*rrdmjls_rig_ : nullptr;
  }
  /// The patient's ankle as estimated (nullptr unless params.estimate_patient).
  const AnkleImpedanceEstimator* impedance_estimator() const {
    return impedance_estimator_ ? &*impedance_estimator_ : nullptr;
  }

 private:
  SrparControllerParams params_;
  SrparEstimator estimator_;
  ModeDetector detector_;
  std::optional<AnkleImpedanceEstimator> impedance_estimator_;
  std::optional<PatientTorqueObserver> torque_observer_;
  std::optional<ImpedanceModeDetector> impedance_detector_;
  std::optional<ImpedanceLaw> impedance_;
  std::optional<RrDmjlsForceController> rrdmjls_;
  std::optional<RrDmjlsRigForceController> rrdmjls_rig_;
  double ts_;
  double previous_reference_ = 0.0;
  /// (D + the drive lag's delay) T_s [s]: how far ahead a force profile's rate is fed forward
  /// (see step() and the constructor).
  double feedforward_preview_ = 0.0;
  /// The rig law's load reference for a force profile (the patient file's nominal ankle), and
  /// the measured force it counts from (the load at rest there when the run starts).
  std::optional<LoadReferenceModel> load_reference_;
  double load_reference_origin_ = 0.0;
  std::optional<VelocityLoopInverse> velocity_loop_inverse_;
  double motor_to_nut_ = 0.0;                                  ///< rho N_p [rad/m]
  double damping_force_ = 0.0, previous_damping_force_ = 0.0;  // F_d's B_v term [N]
  double release_scale_ = 1.0, release_rate_ = 0.0;            // the compliant stop's s, ds/dt
  bool first_step_ = true;
  // resume(): the blend from the measured pose.
  bool blending_ = false, have_pose_ = false;
  double blend_start_ = 0.0, blend_ramp_ = 0.0, pose_angle_ = 0.0, pose_force_ = 0.0;
  std::optional<DiscreteFilter> hinf_;
  VirtualWall wall_;
  double inv_jacobian_;  // 1 / J [rad/m]
  RigControlOutput out_;

  /// The patient's estimates and the Markov mode of this cycle.
  OperationMode select_mode(const SrparEstimate& e, double time);
  /// How far the patient's drifting push and the sensor's noise can have moved K_h-hat, with
  /// `mode` the mode the controller runs [N m/rad].
  double stiffness_uncertainty(const AnkleImpedanceEstimate& a, OperationMode mode) const noexcept;
};

}  // namespace seactl
