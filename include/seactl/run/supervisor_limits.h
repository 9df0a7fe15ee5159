#pragma once

#include "seactl/config/run_config.h"
#include "seactl/control/rig_controller.h"
#include "seactl/loop/supervisor.h"

namespace seactl::run {

/// The supervisor's limits of a run's rig.
/// SRPAR: the ankle angle and effort of the URDF (the effort over the Jacobian is the
/// spring-force limit), the drive's speed limit for both the measured speed and the command.
/// Rotary joint: the link angle, velocity and effort of the URDF (the effort bounds the spring
/// torque), the drive's torque limit for the command.
/// Both: the run file's supervisor settings.
loop::SupervisorLimits supervisor_limits(const config::RunConfig& rc);
/// The controlled stop only where `controller` can do it: release the force (the compliant
/// stop) or brake (the braking stop); otherwise every controlled stop becomes the quick stop.
void fit_controlled_stop(loop::SupervisorLimits& limits, const RigController& controller);

}  // namespace seactl::run
