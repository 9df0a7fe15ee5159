#pragma once

#include "seactl/control/rig_controller.h"
#include "seactl/estimation/rotary_joint_estimator.h"
#include "seactl/model/rotary_joint.h"
#include "seactl/model/signal_profile.h"

namespace seactl {

/// Everything the rotary joint's controller needs; the configuration layer fills it.
struct RotaryJointControllerParams {
  ControllerType type = ControllerType::kOpenLoop;
  SignalProfile open_loop_command;  ///< kOpenLoop: motor torque [N m]
  double velocity_cutoff = 0.0;     ///< rate filters of the estimator [Hz]
};

/// The FourByThree joint's controller on the one rig loop. Today it runs the open-loop torque
/// profile (the PD-PI cascade of the second paper joins it here); either way it estimates the
/// link angle, the spring torque and the rates, which the supervisor's limits apply to.
class RotaryJointController final : public RigController {
 public:
  RotaryJointController(const RotaryJoint& joint, const RotaryJointControllerParams& params);

  void reset() override;
  const RigControlOutput& step(const RigReadings& in) override;
  const RigControlOutput& output() const override { return out_; }
  ControllerType type() const override { return params_.type; }

  const RotaryJointEstimate& estimate() const { return estimator_.last(); }

 private:
  RotaryJointControllerParams params_;
  RotaryJointEstimator estimator_;
  RigControlOutput out_;
};

}  // namespace seactl
