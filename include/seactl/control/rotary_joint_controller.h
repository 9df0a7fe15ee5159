#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "seactl/control/rig_controller.h"
#include "seactl/control/sea_cascade_law.h"
#include "seactl/control/sea_tuning_rules.h"
#include "seactl/estimation/link_inertia_estimator.h"
#include "seactl/estimation/rotary_joint_estimator.h"
#include "seactl/model/braking_profile.h"
#include "seactl/model/minimum_jerk_move.h"
#include "seactl/model/rotary_joint.h"
#include "seactl/model/signal_profile.h"
#include "seactl/model/trapezoid_trajectory.h"

namespace seactl {

/// Whether the cascade's gains follow the link inertia (controller.cascade.gains).
enum class GainSchedule : std::uint8_t {
  kScheduled,  ///< the rules re-evaluated at every payload change (online scheduling)
  kFrozen,     ///< the no-payload gains all run long (the comparison of Sec. 4's experiments)
};

/// The link-inertia estimate driving the schedule (beyond the paper; controller.cascade.
/// inertia_estimate): once confident, J_l of the gains follows it at a bounded rate, inside the
/// tuning rules' box.
struct InertiaScheduleParams {
  bool enabled = false;
  LinkInertiaEstimatorParams estimator;
  double min_change = 0.05;  ///< relative J_l-hat change that starts a re-schedule
  double rate = 1.0;         ///< [kg m^2/s] fastest change of the gains' J_l
};

/// The PD-PI cascade's settings on the rotary joint (controller.cascade of a run file).
struct RotaryCascadeParams {
  static constexpr std::size_t kMaxPayloadChanges = 8;
  int velocity_crossover = 3;  ///< w_dv-hat, Tables 1-8 (Sec. 4 uses 3)
  /// J_l the gains are first computed for [kg m^2]: the run's link inertia, or (frozen gains)
  /// the link's own without payload.
  double gain_link_inertia = 0.0;
  /// J_l of the run at t = 0 (what the spring-torque reference J_l q_d'' uses) [kg m^2].
  double link_inertia = 0.0;
  GainSchedule gains = GainSchedule::kScheduled;
  std::array<PayloadChange, kMaxPayloadChanges> payload_schedule{};  ///< times increasing
  std::size_t num_payload_changes = 0;
  TrapezoidTrajectoryParams trajectory;
  /// In place of the trajectory when not kZero: q_d(t) is this profile and d q_d its derivative,
  /// the velocity feedforward (seactl verify's multisine about the trajectory's first waypoint).
  SignalProfile position_reference;
  /// The braking stop's largest deceleration [rad/s^2] (supervisor.braking_stop.deceleration);
  /// 0: the trajectory's max_acceleration.
  double braking_deceleration = 0.0;
  SeaCascadeParams law;
  InertiaScheduleParams inertia_estimate;
};

/// Everything the rotary joint's controller needs; the configuration layer fills it.
struct RotaryJointControllerParams {
  ControllerType type = ControllerType::kOpenLoop;
  SignalProfile open_loop_command;  ///< kOpenLoop: motor torque [N m]
  double velocity_cutoff = 0.0;     ///< rate filters of the estimator [Hz]
  RotaryCascadeParams cascade;      ///< kCascade
};

/// The FourByThree joint's controller on the one rig loop: the open-loop torque profile, or the
/// PD-PI cascade of Ghidini et al. (Fig. 2) with its gains from the tuning rules (Eqs. 17-18),
/// rescheduled online when the link inertia changes. Either way it estimates the link angle, the
/// spring torque and the rates, which the supervisor's limits apply to.
///
/// The cascade: the link position from the link encoder, the motor velocity from the motor
/// encoder (through the estimator's filter), the planner's trapezoid as reference and velocity
/// feedforward, the motor torque as command (saturated at the joint's max torque). At a payload
/// change the rules are evaluated in step() for the new J_l (arithmetic, no allocation) and the
/// law switches bumplessly. The output's force_reference is the spring torque the planned motion
/// needs, J_l q_d''.
class RotaryJointController final : public RigController {
 public:
  /// Throws std::invalid_argument if the cascade's inputs are outside the tuning rules' box.
  RotaryJointController(const RotaryJoint& joint, const RotaryJointControllerParams& params);

  void reset() override;
  /// The cascade brakes (the braking stop): from the reference where it was, on the braking
  /// deceleration (BrakingProfile), then held at rest. Open loop cannot.
  bool can_brake() const override { return law_.has_value(); }
  void set_braking(bool braking) override { braking_ = braking; }
  const RigControlOutput& step(const RigReadings& in) override;
  const RigControlOutput& output() const override { return out_; }
  ControllerType type() const override { return params_.type; }

  const RotaryJointEstimate& estimate() const { return estimator_.last(); }
  /// kCascade only (nullptr otherwise).
  const SeaCascadeLaw* cascade() const { return law_ ? &*law_ : nullptr; }
  /// J_l the gains in use were computed for [kg m^2].
  double gain_link_inertia() const { return gain_jl_; }
  /// Gain updates so far (payload changes taken), and the ones the rules refused.
  std::uint32_t gain_updates() const { return updates_; }
  std::uint32_t refused_updates() const { return refused_; }
  TuningStatus last_tuning_status() const { return last_status_; }
  /// kCascade: the link-inertia estimate (updated every step, used when enabled).
  const LinkInertiaEstimate& inertia_estimate() const { return inertia_.estimate(); }

 private:
  RotaryJointLinearModel model(double link_inertia) const;
  void follow_estimate(const LinkInertiaEstimate& e) noexcept;

  RotaryJoint joint_;
  RotaryJointControllerParams params_;
  RotaryJointEstimator estimator_;
  std::optional<SeaCascadeLaw> law_;
  LinkInertiaEstimator inertia_;
  bool following_ = false;
  TrapezoidTrajectory trajectory_;
  /// The approach from the link's pose at the first step to the trajectory's (MinimumJerkMove
  /// within the trajectory's limits); the trajectory runs `approach_.duration()` late after it.
  bool started_ = false;
  MinimumJerkMove approach_;
  bool braking_ = false, brake_started_ = false;
  BrakingProfile brake_;
  TrajectorySample last_reference_;
  CascadeGains initial_gains_;
  std::size_t next_change_ = 0;
  double jl_ = 0.0, gain_jl_ = 0.0;
  std::uint32_t updates_ = 0, refused_ = 0;
  TuningStatus last_status_ = TuningStatus::kOk;
  RigControlOutput out_;
};

}  // namespace seactl
