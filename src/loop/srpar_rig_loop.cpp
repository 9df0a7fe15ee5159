#include "seactl/loop/srpar_rig_loop.h"

#include <cstdio>
#include <cstring>

namespace seactl::loop {

SrparRigLoop::SrparRigLoop(hal::HardwareBackend& hw, SrparController& controller,
                           Supervisor& supervisor, telemetry::TelemetrySink* sink,
                           const std::array<char, 32>& config_hash)
    : hw_(hw),
      controller_(controller),
      supervisor_(supervisor),
      sink_(sink),
      config_hash_(config_hash),
      last_mode_(controller.output().mode) {}

void SrparRigLoop::event(const CycleTiming& t, telemetry::EventKind kind, std::int32_t code,
                         const char* text) {
  if (!sink_) return;
  telemetry::EventSample e;
  e.time_ns = t.deadline_ns;
  e.cycle = t.cycle;
  e.kind = static_cast<std::uint8_t>(kind);
  e.code = code;
  std::snprintf(e.text.data(), e.text.size(), "%s", text);
  sink_->push(e);
}

void SrparRigLoop::status(const CycleTiming& t) {
  if (!sink_) return;
  telemetry::StatusSample s;
  s.time_ns = t.deadline_ns;
  s.cycles = t.cycle + 1;
  s.overruns = overruns_;
  s.sample_drops = sink_->sample_drops();
  s.event_drops = sink_->event_drops();
  if (executor_) {
    s.wake_latency = executor_->wake_latency().stats();
    s.compute = executor_->compute_time().stats();
  }
  s.supervisor_state = static_cast<std::uint8_t>(supervisor_.state());
  s.fault_flags = supervisor_.faults();
  s.config_hash = config_hash_;
  sink_->push(s);
}

CycleVerdict SrparRigLoop::cycle(const CycleTiming& t) {
  if (start_time_ns_ < 0.0) start_time_ns_ = static_cast<double>(t.deadline_ns);
  // HAL read.
  hal::EncoderSample enc;
  hal::PotentiometerSample pot;
  hal::DriveStatus drive;
  SupervisorObservation o;
  o.encoder_status = hw_.motor_encoder().read(enc);
  o.encoder_sample = enc.sample;
  hal::PotentiometerReader* p = hw_.spring_potentiometer();
  o.has_potentiometer = p != nullptr;
  if (p) {
    o.potentiometer_status = p->read(pot);
    o.potentiometer_sample = pot.sample;
  }
  o.drive_status = hw_.drive().read(drive);
  o.drive = drive;

  // Controller (its estimate feeds the supervisor's limits), only while running.
  const double time_s = (static_cast<double>(t.deadline_ns) - start_time_ns_) * 1e-9;
  double proposed = 0.0;
  if (supervisor_.running()) {
    const SrparControlOutput& c = controller_.step({time_s, enc.angle, pot.deflection});
    proposed = c.command;
    o.angle = c.estimate.ankle_angle;
    o.spring_force = c.estimate.spring_force;
  } else {
    o.angle = sample_.ankle_angle;
    o.spring_force = sample_.spring_force;
  }
  supervisor_.observe(t.cycle, o);
  const SupervisorAction a = supervisor_.act(proposed, drive.velocity);

  // HAL write: never anything but the supervisor's command.
  if (hw_.drive().write({a.command}) != hal::HalStatus::kOk && supervisor_.running()) {
    supervisor_.report(kFaultHal);
  }
  if (a.quick_stop) hw_.drive().quick_stop();
  if (a.disable) hw_.drive().disable();
  hw_.sync();

  // Telemetry.
  const SrparControlOutput& c = controller_.output();
  sample_.time_ns = t.deadline_ns;
  sample_.cycle = t.cycle;
  sample_.mode = static_cast<std::uint8_t>(c.mode);
  sample_.supervisor_state = static_cast<std::uint8_t>(supervisor_.state());
  sample_.fault_flags = supervisor_.faults();
  sample_.force_reference = c.force_reference;
  sample_.spring_force = c.estimate.spring_force;
  sample_.ankle_angle = c.estimate.ankle_angle;
  sample_.ankle_velocity = c.estimate.ankle_velocity;
  sample_.desired_angle = c.desired_angle;
  sample_.motor_angle = enc.angle;
  sample_.motor_velocity = drive.velocity;
  sample_.command = a.command;
  sample_.wake_latency_ns = static_cast<std::int32_t>(t.wake_latency_ns);
  sample_.compute_ns = static_cast<std::int32_t>(t.last_compute_ns);
  if (sink_) sink_->push(sample_);
  if (c.mode != last_mode_) {
    char text[96];
    std::snprintf(text, sizeof text, "mode %s -> %s", mode_name(last_mode_).data(),
                  mode_name(c.mode).data());
    event(t, telemetry::EventKind::kModeChange, static_cast<std::int32_t>(c.mode), text);
    last_mode_ = c.mode;
  }
  const std::uint32_t new_faults = supervisor_.faults() & ~reported_faults_;
  if (new_faults) {
    char text[96];
    std::snprintf(text, sizeof text, "safe stop: %s", fault_name(new_faults).data());
    event(t, telemetry::EventKind::kFault, static_cast<std::int32_t>(new_faults), text);
    reported_faults_ |= new_faults;
  }
  if (t.cycle % 100 == 0) status(t);
  return supervisor_.stopped() ? CycleVerdict::kStop : CycleVerdict::kContinue;
}

}  // namespace seactl::loop
