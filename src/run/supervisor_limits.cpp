#include "seactl/run/supervisor_limits.h"

#include <cmath>

namespace seactl::run {

loop::SupervisorLimits supervisor_limits(const config::RunConfig& rc) {
  loop::SupervisorLimits l;
  if (rc.rig == config::RigKind::kSrpar) {
    const config::SrparRig& r = *rc.srpar;
    l.angle_lower = r.ankle.lower;
    l.angle_upper = r.ankle.upper;
    l.spring_force = r.ankle.effort / r.platform.jacobian;
    l.motor_speed = r.platform.drive.max_speed;
    l.command = r.platform.drive.max_speed;
  } else {
    const config::RotaryRig& r = *rc.rotary;
    l.angle_lower = r.urdf_joint.lower;
    l.angle_upper = r.urdf_joint.upper;
    l.spring_force = r.urdf_joint.effort;
    l.motor_speed = r.urdf_joint.velocity;
    l.command = r.joint.max_torque;
  }
  l.stale_cycles = rc.supervisor.stale_cycles;
  l.stop_timeout_cycles =
      static_cast<int>(std::lround(rc.supervisor.stop_timeout * rc.loop.rate_hz));
  l.standstill_velocity = rc.supervisor.standstill_velocity;
  return l;
}

}  // namespace seactl::run
