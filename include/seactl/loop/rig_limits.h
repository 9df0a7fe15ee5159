#pragma once

#include "seactl/config/run_config.h"
#include "seactl/loop/supervisor.h"

namespace seactl::loop {

/// The SRPAR supervisor's limits: the ankle angle and effort of the URDF (the effort over the
/// Jacobian is the spring-force limit), the drive's speed limit for both the measured speed and
/// the command, and the run file's supervisor settings.
SupervisorLimits srpar_supervisor_limits(const config::RunConfig& rc);

}  // namespace seactl::loop
