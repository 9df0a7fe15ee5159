#include "seactl/loop/supervisor.h"

#include <algorithm>
#include <cmath>

namespace seactl::loop {

std::string_view fault_name(std::uint32_t f) {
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
  if (f & kStopRequested) return "stop requested";
  return "none";
}

Supervisor::Supervisor(const SupervisorLimits& limits)
    : limits_(limits),
      watchdogs_(limits.watchdogs,
                 {kFaultCurrentRms, kFaultI2t, kFaultOscillation, kFaultTracking}) {}

void Supervisor::latch(std::uint32_t flags) {
  if (flags == 0) return;
  faults_ |= flags;
  if (state_ == telemetry::SupervisorState::kRunning) {
    first_faults_ = flags;
    fault_cycle_ = cycle_;
    state_ = telemetry::SupervisorState::kStopping;
    stop_cycles_ = 0;
    quick_stop_sent_ = false;
  }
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
  watching_ = true;
  if (!std::isfinite(o.angle) || !std::isfinite(o.spring_force) ||
      !std::isfinite(o.drive.velocity)) {
    active_ |= kFaultNonFiniteMeasurement;
  } else {
    if (o.angle < limits_.angle_lower || o.angle > limits_.angle_upper) active_ |= kFaultAnkleAngle;
    if (std::abs(o.drive.velocity) > limits_.motor_speed) active_ |= kFaultMotorSpeed;
    if (std::abs(o.spring_force) > limits_.spring_force) active_ |= kFaultSpringForce;
  }
  // While it runs: a stopping loop's error says nothing of the law, and its current is the
  // stop's. The current's mean square and I2t are the motor's: they are updated always.
  const double error = limits_.tracking == SupervisorLimits::Tracking::kForce ? o.force_error
                       : limits_.tracking == SupervisorLimits::Tracking::kPosition
                           ? o.position_error
                           : 0.0;
  std::uint32_t dog = watchdogs_.observe(o.drive.current, error);
  if (state_ != telemetry::SupervisorState::kRunning) dog &= ~kFaultTracking;
  if (state_ == telemetry::SupervisorState::kRunning) watchdogs_.record_trip(dog, cycle);
  if (limits_.watchdogs.stop) active_ |= dog;
  latch(active_ | (stop_requested_ ? kStopRequested : 0u));
  stop_requested_ = false;
}

SupervisorAction Supervisor::act(double proposed, double measured_velocity) {
  SupervisorAction a;
  if (state_ == telemetry::SupervisorState::kRunning) {
    if (!std::isfinite(proposed)) {
      latch(kFaultNonFiniteCommand);
    } else if (std::abs(proposed) > limits_.command) {
      latch(kFaultCommandLimit);
    } else if (const std::uint32_t dog = watchdogs_.observe_command(proposed);
               dog != 0 && limits_.watchdogs.stop) {
      watchdogs_.record_trip(dog, cycle_);
      latch(dog);
    } else {
      watchdogs_.record_trip(dog, cycle_);
      a.command = proposed;
      return a;
    }
  }
  a.command = 0.0;  // stopping or stopped: never anything but zero
  if (state_ == telemetry::SupervisorState::kStopping) {
    if (!quick_stop_sent_) {
      a.quick_stop = true;
      quick_stop_sent_ = true;
    }
    ++stop_cycles_;
    const bool drive_dead = (faults_ & (kFaultDrive | kFaultHal)) != 0;
    const bool at_rest = std::isfinite(measured_velocity) &&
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
