#include "seactl/run/supervisor_limits.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace seactl::run {
namespace {

// Defaults of the watchdogs that depend on the rig (the reasons in the README, "Supervisor").
constexpr double kDefaultForceTrackingShare = 0.25;     // of the spring-force limit [N]
constexpr double kDefaultPositionTrackingBound = 0.2;   // [rad] of link position error
constexpr double kDefaultOscillationFloorShare = 0.01;  // of the command limit
constexpr double kDefaultCurrentRmsFactor = 2.0;        // of the rated current

}  // namespace

loop::SupervisorLimits supervisor_limits(const config::RunConfig& rc) {
  loop::SupervisorLimits l;
  if (rc.rig == config::RigKind::kSrpar) {
    const config::SrparRig& r = *rc.srpar;
    l.angle_lower = r.ankle.lower;
    l.angle_upper = r.ankle.upper;
    l.spring_force = r.ankle.effort / r.platform.jacobian;
    l.motor_speed = r.platform.drive.max_speed;
    l.command = r.platform.drive.max_speed;
    // The therapist's limits (checked at load to lie inside the device's above). The interaction
    // torque is the spring's, J F_s: the one torque between plate and foot the rig measures (the
    // observer's tau_h-hat is a model's estimate, and the plate's own inertia, 1.3e-3 kg m^2,
    // adds under 1e-3 N m at a therapy's accelerations).
    const config::Prescription& rx = r.prescription;
    l.prescription.angle_lower = rx.angle_lower;
    l.prescription.angle_upper = rx.angle_upper;
    l.prescription.spring_force = rx.max_interaction_torque / r.platform.jacobian;
    l.prescription.ankle_speed = rx.max_ankle_speed;
  } else {
    const config::RotaryRig& r = *rc.rotary;
    l.angle_lower = r.urdf_joint.lower;
    l.angle_upper = r.urdf_joint.upper;
    l.spring_force = r.urdf_joint.effort;
    l.motor_speed = r.urdf_joint.velocity;
    l.command = r.joint.max_torque;
    // The task's limits (checked at load inside the device's, with the braking distance from
    // the prescribed speed between the range's edge and the URDF's). The spring torque is the
    // measured one, k (theta - q): the torque the link is pushed with, as the joint sees it.
    const config::RotaryPrescription& rx = r.prescription;
    l.prescription.angle_lower = rx.angle_lower;
    l.prescription.angle_upper = rx.angle_upper;
    l.prescription.spring_force = rx.max_spring_torque;
    l.prescription.ankle_speed = rx.max_link_speed;
  }
  // The watchdogs of a misbehaving loop (loop_watchdogs.h; README, "Supervisor").
  const config::WatchdogSpec& w = rc.supervisor.watchdogs;
  loop::WatchdogLimits& d = l.watchdogs;
  d.sample_time = rc.sample_time();
  d.stop = w.stop;
  if (rc.rig == config::RigKind::kSrpar) {
    const config::SrparRig& r = *rc.srpar;
    d.rated_current = r.platform.winding.rated_current;
    d.thermal_time_constant = r.platform.winding.thermal_time_constant;
    d.tracking_bound = w.tracking_bound.value_or(kDefaultForceTrackingShare * l.spring_force);
  } else {
    const RotaryJoint& j = rc.rotary->joint;
    d.rated_current = j.motor_rated_torque / j.motor_torque_constant;
    d.thermal_time_constant = j.motor_thermal_time_constant;
    d.tracking_bound = w.tracking_bound.value_or(kDefaultPositionTrackingBound);
  }
  d.current_window = w.current_window;
  // Twice the rated current over a second: a gross fault (a stall, a buzz). What the winding
  // can take between that and its rating is the I2t watchdog's: the paper's 100 N force chirps
  // on the rig design reach 6.7-8.1 A RMS over a second (1.15-1.41 x rated) within the drive's
  // thermal budget, and the passive one's I2t reaches 0.8 (the I2t watchdog's limit).
  d.current_rms_limit = w.current_rms_limit.value_or(kDefaultCurrentRmsFactor * d.rated_current);
  d.i2t_limit = w.i2t_limit;
  d.oscillation_cutoff = w.oscillation_cutoff;
  d.oscillation_window = w.oscillation_window;
  d.oscillation_share = w.oscillation_share;
  d.oscillation_floor = w.oscillation_floor.value_or(kDefaultOscillationFloorShare * l.command);
  d.tracking_time = w.tracking_time;
  l.tracking = rc.controller_type() == ControllerType::kOpenLoop
                   ? loop::SupervisorLimits::Tracking::kNone
               : rc.rig == config::RigKind::kSrpar ? loop::SupervisorLimits::Tracking::kForce
                                                   : loop::SupervisorLimits::Tracking::kPosition;
  if (l.tracking == loop::SupervisorLimits::Tracking::kNone) d.tracking_bound = 0.0;
  l.stale_cycles = rc.supervisor.stale_cycles;
  l.stop_timeout_cycles =
      static_cast<int>(std::lround(rc.supervisor.stop_timeout * rc.loop.rate_hz));
  l.standstill_velocity = rc.supervisor.standstill_velocity;
  // The controlled stop: the SRPAR's compliant stop where the controller can release the force,
  // the rotary joint's braking stop where its cascade can brake (run_session asks the
  // controller; an SRPAR force law and the cascade can, open loop cannot).
  const config::CompliantStopSpec& c = rc.supervisor.compliant_stop;
  l.compliant.available = rc.controller_type() != ControllerType::kOpenLoop;
  l.compliant.braking = rc.rig == config::RigKind::kRotaryJoint;
  l.compliant.ramp_time = c.ramp_time;
  l.compliant.timeout = l.compliant.braking ? rc.supervisor.braking_stop.timeout : c.timeout;
  l.compliant.rest_force = c.rest_force;
  l.compliant.rest_velocity = rc.supervisor.braking_stop.rest_velocity;
  if (rc.rotary) {
    // At rest for a quarter period of the link on its spring, 2 pi sqrt(J_l / k) / 4, with the
    // heaviest payload the run mounts (0.05 s with the 0.5 kg disk, 0.07 s with the 5 kg one).
    const config::RotaryRig& r = *rc.rotary;
    double jl = r.link_inertia;
    for (const PayloadChange& change : r.payload_changes) {
      jl = std::max(jl, change.link_inertia);
    }
    l.compliant.rest_dwell = 0.5 * std::numbers::pi * std::sqrt(jl / r.joint.spring_stiffness);
  }
  return l;
}

void fit_controlled_stop(loop::SupervisorLimits& limits, const RigController& controller) {
  limits.compliant.available =
      limits.compliant.available &&
      (limits.compliant.braking ? controller.can_brake() : controller.can_release_force());
}

}  // namespace seactl::run
