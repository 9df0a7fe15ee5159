#include "seactl/loop/rig_limits.h"

#include <cmath>

namespace seactl::loop {

SupervisorLimits srpar_supervisor_limits(const config::RunConfig& rc) {
  const config::SrparRig& r = *rc.srpar;
  SupervisorLimits l;
  l.angle_lower = r.ankle.lower;
  l.angle_upper = r.ankle.upper;
  l.spring_force = r.ankle.effort / r.platform.jacobian;
  l.motor_speed = r.platform.drive.max_speed;
  l.command = r.platform.drive.max_speed;
  l.stale_cycles = rc.supervisor.stale_cycles;
  l.stop_timeout_cycles =
      static_cast<int>(std::lround(rc.supervisor.stop_timeout * rc.loop.rate_hz));
  l.standstill_velocity = rc.supervisor.standstill_velocity;
  return l;
}

}  // namespace seactl::loop
