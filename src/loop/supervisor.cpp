#include "seactl/loop/supervisor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace seactl::loop {

std::string_view fault_name(std::uint32_t f) {
  if (f & kFaultEmergencyStop) return "emergency stop pressed (or its circuit open)";
  if (f & kFaultStaleEmergencyStop) return "emergency-stop input stale";
  if (f & kFaultAnkleAngle) return "angle outside its limits";
  if (f & kFaultMotorSpeed) return "motor speed above its limit";
  if (f & kFaultSpringForce) return "spring force above its limit";
  if (f & kFaultStaleEncoder) return "motor encoder stale";
  if (f & kFaultStalePotentiometer) return "potentiometer stale";
  if (f & kFaultStaleLinkEncoder) return "link encoder stale";
  if (f & kFaultStaleDrive) return "drive status stale";
  if (f & kFaultNonFiniteCommand) return "non-finite command";
  if (f & kFaultCommandLimit) return "command above its limit";
  if (f & kFaultDrive) return "drive fault";
  if (f & kFaultHal) return "HAL read/write error";
  if (f & kFaultSensorRange) return "sensor at its rail";
  if (f & kFaultNonFiniteMeasurement) return "non-finite measurement";
  if (f & kFaultOverrun) return "deadline overruns";
  if (f & kFaultCurrentRms) return "motor current RMS above its limit";
  if (f & kFaultI2t) return "motor I2t near the drive's fold-back";
  if (f & kFaultOscillation) return "command oscillating (limit cycle)";
  if (f & kFaultTracking) return "tracking error beyond its bound";
  if (f & kFaultRangeOfMotion) return "angle outside the prescribed range of motion";
  if (f & kFaultInteractionTorque) return "interaction torque above the prescribed maximum";
  if (f & kFaultAnkleSpeed) return "speed above the prescribed maximum";
  if (f & kStopRequested) return "stop requested";
  return "none";
}

std::string_view to_string(StopKind k) {
  switch (k) {
    case StopKind::kNone:
      return "none";
    case StopKind::kCompliant:
      return "compliant stop";
    case StopKind::kBraking:
      return "braking stop";
    case StopKind::kQuick:
      return "quick stop";
    case StopKind::kDisable:
      return "disable";
  }
  return "unknown";
}

namespace {

// Issue 22, item 3: each fault's stop, and why. The compliant stop needs the force sensing
// (potentiometer fresh and in range) and the force law (finite, within its limits, not
// buzzing) to be trustworthy; where either is in doubt the quick stop is the only safe one.
constexpr FaultStopRule kFaultStops[] = {
    {kStopRequested, StopKind::kCompliant,
     "an operator's stop, a signal or the end of the run: nothing is wrong, so the ankle is "
     "released first instead of held by a loaded spring",
     StopKind::kBraking,
     "the rotary joint: nothing is wrong, so its cascade brings the payload to rest on the "
     "trajectory's deceleration before the torque goes off (the torque drive's own quick stop only "
     "removes the torque, and the joint coasts on)"},
    {kFaultSpringForce, StopKind::kCompliant,
     "an interaction force above its limit with the force sensing healthy (a spasm, a push): "
     "releasing the spring lowers it, a quick stop would hold the spring loaded against the "
     "ankle",
     StopKind::kQuick,
     "the rotary joint: a spring torque above its limit is the link pushed on (a collision, a "
     "payload caught): the torque goes off, so that the spring unwinds instead of the cascade "
     "pushing on toward its reference"},
    {kFaultRangeOfMotion, StopKind::kCompliant,
     "the ankle past the prescribed range of motion, inside the device's travel, with the force "
     "sensing healthy: releasing the spring lets the ankle back without a loaded spring holding "
     "it at its edge; the URDF limits beyond stay guarded by the quick stop",
     StopKind::kBraking,
     "the rotary joint: the link past its prescribed range, inside the device's, with its sensing "
     "healthy: braked to rest on the cascade before the device's edge, where torque off would let "
     "it coast on"},
    {kFaultInteractionTorque, StopKind::kCompliant,
     "the interaction torque J F_s above the prescribed maximum with the force sensing healthy: "
     "releasing the spring lowers it, a quick stop would hold the spring loaded against the "
     "ankle",
     StopKind::kQuick,
     "the rotary joint: the spring torque above the prescribed maximum is the link pushed on: the "
     "torque goes off, so that the spring unwinds"},
    {kFaultAnkleSpeed, StopKind::kCompliant,
     "the ankle faster than prescribed with the force sensing healthy: the force law is what "
     "drives the plate, so releasing it takes away what accelerates the ankle; a quick stop "
     "would stop the motor against a moving ankle and load the spring with its momentum",
     StopKind::kBraking,
     "the rotary joint: the link faster than prescribed with its sensing healthy: braked on the "
     "cascade, where torque off would let it coast on at that speed"},
    {kFaultAnkleAngle, StopKind::kQuick,
     "the platform beyond its travel (the URDF limits): yielding to the ankle would let it run "
     "on into the end stop",
     StopKind::kQuick, ""},
    {kFaultMotorSpeed, StopKind::kQuick, "a motor running away: stopped on the drive's ramp",
     StopKind::kQuick, ""},
    {kFaultStaleEncoder, StopKind::kQuick, "the motor position is not measured: no law can run",
     StopKind::kQuick, ""},
    {kFaultStalePotentiometer, StopKind::kQuick,
     "the spring force is not measured: no force law can run", StopKind::kQuick, ""},
    {kFaultStaleLinkEncoder, StopKind::kQuick, "the link position is not measured: no law can run",
     StopKind::kQuick, ""},
    {kFaultStaleDrive, StopKind::kQuick,
     "the drive's status is not fresh: its velocity and current are unknown", StopKind::kQuick, ""},
    {kFaultSensorRange, StopKind::kQuick,
     "a sensor at its rail: what it reads is not the quantity any more", StopKind::kQuick, ""},
    {kFaultNonFiniteMeasurement, StopKind::kQuick, "a measurement is not a number",
     StopKind::kQuick, ""},
    {kFaultNonFiniteCommand, StopKind::kQuick,
     "the law's output is not a number: the law cannot be trusted", StopKind::kQuick, ""},
    {kFaultCommandLimit, StopKind::kQuick,
     "the law asked for more than the drive may do: the law cannot be trusted", StopKind::kQuick,
     ""},
    {kFaultOverrun, StopKind::kQuick,
     "the loop lost its timing: a law on late samples cannot be trusted", StopKind::kQuick, ""},
    {kFaultCurrentRms, StopKind::kQuick,
     "the loop draws too much current: running the law on would go on doing so", StopKind::kQuick,
     ""},
    {kFaultI2t, StopKind::kQuick,
     "the winding near the drive's thermal fold-back: the law must stop loading it",
     StopKind::kQuick, ""},
    {kFaultOscillation, StopKind::kQuick,
     "the command in a limit cycle: the law itself buzzes, releasing through it would too",
     StopKind::kQuick, ""},
    {kFaultTracking, StopKind::kQuick,
     "the law lost its reference: it cannot be trusted to release the force either",
     StopKind::kQuick, ""},
    {kFaultEmergencyStop, StopKind::kQuick,
     "the operator's switch (or its circuit broken): the stop a person asks for by hand is the "
     "drive's, at once, whatever the law or the patient is doing",
     StopKind::kQuick, ""},
    {kFaultStaleEmergencyStop, StopKind::kQuick,
     "the emergency-stop switch is not read any more: a press would go unseen", StopKind::kQuick,
     ""},
    {kFaultDrive, StopKind::kDisable,
     "the drive reports a fault: it stops on its own fault reaction, and is disabled at once",
     StopKind::kDisable, ""},
    {kFaultHal, StopKind::kDisable,
     "a read or write to the hardware failed: the drive may not hear a quick stop, so it is "
     "disabled at once (and its heartbeat consumer stops it if it hears nothing)",
     StopKind::kDisable, ""},
};

}  // namespace

std::span<const FaultStopRule> fault_stop_table() { return kFaultStops; }

StopKind stop_for(std::uint32_t flags, bool controlled_stop_available, bool braking) {
  StopKind k = StopKind::kNone;
  std::uint32_t known = 0;
  for (const FaultStopRule& r : kFaultStops) {
    known |= r.flag;
    if (flags & r.flag) k = std::max(k, braking ? r.braking_stop : r.stop);
  }
  if (flags & ~known) k = std::max(k, StopKind::kQuick);  // a flag with no rule: the quick stop
  if ((k == StopKind::kCompliant || k == StopKind::kBraking) && !controlled_stop_available) {
    k = StopKind::kQuick;
  }
  return k;
}

Supervisor::Supervisor(const SupervisorLimits& limits)
    : limits_(limits),
      watchdogs_(limits.watchdogs,
                 {kFaultCurrentRms, kFaultI2t, kFaultOscillation, kFaultTracking}) {}

void Supervisor::latch(std::uint32_t flags) {
  if (flags == 0) return;
  faults_ |= flags;
  const StopKind wanted = stop_for(flags, limits_.compliant.available, limits_.compliant.braking);
  if (state_ == telemetry::SupervisorState::kRunning) {
    first_faults_ = flags;
    fault_cycle_ = cycle_;
    first_stop_kind_ = stop_kind_ = wanted;
    stop_cycles_ = 0;
    rest_cycles_ = 0;
    quick_stop_sent_ = false;
    quick_stop_cycle_ = cycle_;
    state_ = wanted == StopKind::kCompliant || wanted == StopKind::kBraking
                 ? telemetry::SupervisorState::kReleasing
                 : telemetry::SupervisorState::kStopping;
  } else if (state_ == telemetry::SupervisorState::kReleasing && wanted > stop_kind_) {
    stop_kind_ = wanted;  // a harder fault during the release: its stop, from now
    begin_quick_stop();
  } else if (state_ == telemetry::SupervisorState::kStopping && wanted > stop_kind_) {
    stop_kind_ = wanted;  // e.g. the drive faults during the quick stop: disable
  }
}

void Supervisor::begin_quick_stop() {
  quick_stop_cycle_ = cycle_;
  state_ = telemetry::SupervisorState::kStopping;
  stop_cycles_ = 0;
  quick_stop_sent_ = false;
}

ForceRelease Supervisor::force_release() const {
  // Once the quick stop has begun nothing is asked of the law: its reference, which telemetry
  // publishes, is scaled to zero like its command (a compliant release's scale came back to 1
  // here and the log showed the impedance law's full F_d, -85 N, in the stop's last cycles).
  if (state_ == telemetry::SupervisorState::kStopping ||
      state_ == telemetry::SupervisorState::kStopped) {
    return {0.0, 0.0};
  }
  if (state_ != telemetry::SupervisorState::kReleasing || stop_kind_ == StopKind::kBraking) {
    return {};
  }
  const double t = static_cast<double>(stop_cycles_) * limits_.watchdogs.sample_time;
  const double T = limits_.compliant.ramp_time;
  if (t >= T) return {0.0, 0.0};
  constexpr double kPi = std::numbers::pi;
  return {0.5 * (1.0 + std::cos(kPi * t / T)), -0.5 * kPi / T * std::sin(kPi * t / T)};
}

void Supervisor::watch(std::uint64_t cycle, std::uint64_t sample, std::uint64_t& last_sample,
                       std::uint64_t& last_advance, std::uint32_t flag) {
  if (!watching_ || sample != last_sample) {
    if (watching_ && cycle > last_advance + 1) {
      longest_stale_ = std::max<std::uint64_t>(longest_stale_, cycle - last_advance - 1);
    }
    last_sample = sample;
    last_advance = cycle;
  } else if (cycle - last_advance > static_cast<std::uint64_t>(limits_.stale_cycles)) {
    active_ |= flag;
  }
}

void Supervisor::observe(std::uint64_t cycle, const SupervisorObservation& o) {
  cycle_ = cycle;
  active_ = 0;
  using hal::HalStatus;
  const auto bad = [](HalStatus s) { return s != HalStatus::kOk; };
  if (bad(o.encoder_status)) active_ |= kFaultHal;
  if (o.has_potentiometer) {
    if (o.potentiometer_status == HalStatus::kOutOfRange) {
      active_ |= kFaultSensorRange;
    } else if (bad(o.potentiometer_status)) {
      active_ |= kFaultHal;
    }
  }
  if (o.has_link_encoder && bad(o.link_encoder_status)) active_ |= kFaultHal;
  if (o.has_emergency_stop) {
    // Judged first and on its own: a press stops the rig in this cycle whatever else is wrong.
    if (bad(o.emergency_stop_status)) {
      active_ |= kFaultHal;
    } else if (!o.emergency_stop_released) {
      active_ |= kFaultEmergencyStop;
    }
  }
  if (o.drive_status == HalStatus::kDeviceFault || o.drive.state == hal::DriveState::kFault) {
    active_ |= kFaultDrive;
  } else if (bad(o.drive_status)) {
    active_ |= kFaultHal;
  }
  watch(cycle, o.encoder_sample, enc_sample_, enc_advance_, kFaultStaleEncoder);
  if (o.has_potentiometer) {
    watch(cycle, o.potentiometer_sample, pot_sample_, pot_advance_, kFaultStalePotentiometer);
  }
  if (o.has_link_encoder) {
    watch(cycle, o.link_encoder_sample, link_sample_, link_advance_, kFaultStaleLinkEncoder);
  }
  watch(cycle, o.drive.sample, drv_sample_, drv_advance_, kFaultStaleDrive);
  if (o.has_emergency_stop) {
    watch(cycle, o.emergency_stop_sample, estop_sample_, estop_advance_, kFaultStaleEmergencyStop);
  }
  watching_ = true;
  if (!std::isfinite(o.angle) || !std::isfinite(o.spring_force) ||
      !std::isfinite(o.drive.velocity) || !std::isfinite(o.velocity)) {
    active_ |= kFaultNonFiniteMeasurement;
  } else {
    if (o.angle < limits_.angle_lower || o.angle > limits_.angle_upper) active_ |= kFaultAnkleAngle;
    if (std::abs(o.drive.velocity) > limits_.motor_speed) active_ |= kFaultMotorSpeed;
    if (std::abs(o.spring_force) > limits_.spring_force) active_ |= kFaultSpringForce;
    // The prescription's (infinite without one).
    const PrescriptionLimits& rx = limits_.prescription;
    if (o.angle < rx.angle_lower || o.angle > rx.angle_upper) active_ |= kFaultRangeOfMotion;
    if (std::abs(o.spring_force) > rx.spring_force) active_ |= kFaultInteractionTorque;
    if (std::abs(o.velocity) > rx.ankle_speed) active_ |= kFaultAnkleSpeed;
  }
  // While it runs: a stopping loop's error says nothing of the law, and its current is the
  // stop's. The current's mean square and I2t are the motor's: they are updated always.
  const double error = limits_.tracking == SupervisorLimits::Tracking::kForce ? o.force_error
                       : limits_.tracking == SupervisorLimits::Tracking::kPosition
                           ? o.position_error
                           : 0.0;
  spring_force_ = o.spring_force;
  velocity_ = std::isfinite(o.velocity) ? o.velocity : std::numeric_limits<double>::infinity();
  std::uint32_t dog = watchdogs_.observe(o.drive.current, error);
  if (state_ != telemetry::SupervisorState::kRunning) dog &= ~kFaultTracking;
  if (state_ == telemetry::SupervisorState::kRunning) watchdogs_.record_trip(dog, cycle);
  if (limits_.watchdogs.stop) active_ |= dog;
  latch(active_ | (stop_requested_ ? kStopRequested : 0u));
  stop_requested_ = false;
}

std::uint32_t Supervisor::check_command(double proposed, double feedforward) {
  if (!std::isfinite(proposed)) return kFaultNonFiniteCommand;
  if (std::abs(proposed) > limits_.command) return kFaultCommandLimit;
  // The watchdog looks for a limit cycle: feedback. A non-finite feedforward counts whole.
  const double feedback = std::isfinite(feedforward) ? proposed - feedforward : proposed;
  const std::uint32_t dog = watchdogs_.observe_command(feedback);
  if (state_ == telemetry::SupervisorState::kRunning) watchdogs_.record_trip(dog, cycle_);
  return limits_.watchdogs.stop ? dog : 0u;
}

SupervisorAction Supervisor::act(double proposed, double measured_velocity, double feedforward) {
  SupervisorAction a;
  if (state_ == telemetry::SupervisorState::kRunning) {
    if (const std::uint32_t bad = check_command(proposed, feedforward)) {
      latch(bad);
    } else {
      a.command = proposed;
      return a;
    }
  }
  if (state_ == telemetry::SupervisorState::kReleasing) {
    // The compliant stop: the law's command (its reference scaled by force_release()) goes on
    // through every check of a running loop; a check that fails turns it into the quick stop.
    // The braking stop likewise: the cascade's command on its braking reference. At rest: the
    // link's velocity below rest_velocity and the motor's below standstill (whatever torque the
    // spring then holds, the quick stop's torque off lets it unwind from rest).
    if (const std::uint32_t bad = check_command(proposed, feedforward)) {
      latch(bad);
    } else {
      ++stop_cycles_;
      const double t = static_cast<double>(stop_cycles_) * limits_.watchdogs.sample_time;
      const bool motor_at_rest = std::isfinite(measured_velocity) &&
                                 std::abs(measured_velocity) < limits_.standstill_velocity;
      const bool link_at_rest =
          motor_at_rest && std::abs(velocity_) < limits_.compliant.rest_velocity;
      rest_cycles_ = link_at_rest ? rest_cycles_ + 1 : 0;
      const bool released =
          stop_kind_ == StopKind::kBraking
              ? link_at_rest && static_cast<double>(rest_cycles_) * limits_.watchdogs.sample_time >=
                                    limits_.compliant.rest_dwell
              : t >= limits_.compliant.ramp_time &&
                    std::abs(spring_force_) < limits_.compliant.rest_force && motor_at_rest;
      if (released) {
        release_time_ = t;
        begin_quick_stop();  // from rest at zero force: the drive's stop, then disable
      } else if (t >= limits_.compliant.timeout) {
        compliant_timed_out_ = true;
        stop_kind_ = StopKind::kQuick;
        begin_quick_stop();
      } else {
        a.command = proposed;
        return a;
      }
    }
  }
  a.command = 0.0;  // stopping or stopped: never anything but zero
  if (state_ == telemetry::SupervisorState::kStopping) {
    // The quick stop reaches the drive on its own: a drive that is told "quick stop" and
    // "disable voltage" in the same cycle sees only the last (the controlword of that SYNC) and
    // leaves operation enabled for switch on disabled, its motor let go at once. So even from
    // rest the drive passes through quick stop active, and the disable comes a cycle later at
    // the earliest (a drive that is dead is disabled at once).
    const bool first_stop_cycle = !quick_stop_sent_;
    if (first_stop_cycle) {
      a.quick_stop = true;
      quick_stop_sent_ = true;
    }
    ++stop_cycles_;
    const bool drive_dead = stop_kind_ == StopKind::kDisable;
    const bool at_rest = !first_stop_cycle && std::isfinite(measured_velocity) &&
                         std::abs(measured_velocity) < limits_.standstill_velocity;
    if (drive_dead || at_rest ||
        stop_cycles_ > static_cast<std::uint64_t>(limits_.stop_timeout_cycles)) {
      a.disable = true;
      state_ = telemetry::SupervisorState::kStopped;
    }
  } else if (state_ == telemetry::SupervisorState::kStopped) {
    a.disable = true;
  }
  return a;
}

bool Supervisor::reset() {
  if (state_ != telemetry::SupervisorState::kStopped) return false;
  if (active_ != 0) return false;
  state_ = telemetry::SupervisorState::kRunning;
  faults_ = first_faults_ = 0;
  stop_kind_ = first_stop_kind_ = StopKind::kNone;
  compliant_timed_out_ = false;
  release_time_ = 0.0;
  watching_ = false;
  watchdogs_.restart();
  return true;
}

bool Supervisor::restart_after_hardware_restart() {
  if (state_ != telemetry::SupervisorState::kStopped) return false;
  active_ = 0;
  return reset();
}

}  // namespace seactl::loop
