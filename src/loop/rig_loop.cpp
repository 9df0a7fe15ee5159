#include "seactl/loop/rig_loop.h"

#include <cstdio>

namespace seactl::loop {

RigLoop::RigLoop(hal::HardwareBackend& hw, RigController& controller, Supervisor& supervisor,
                 telemetry::TelemetrySink* sink, const std::array<char, 32>& config_hash,
                 double sample_time)
    : hw_(hw),
      controller_(controller),
      supervisor_(supervisor),
      sink_(sink),
      config_hash_(config_hash),
      ts_(sample_time),
      last_mode_(controller.output().mode) {}

bool RigLoop::reset() {
  if (!supervisor_.reset()) return false;
  controller_.reset();  // a fresh start: no integral wound up while stopped
  return true;
}

bool RigLoop::restart(double time, double ramp) {
  if (!supervisor_.restart_after_hardware_restart()) return false;
  controller_.resume(time, ramp);
  reported_faults_ = 0;
  return true;
}

bool RigLoop::add_observer(LoopObserver& o) {
  if (num_observers_ == kMaxObservers) return false;
  observers_[num_observers_++] = &o;
  return true;
}

void RigLoop::event(const CycleTiming& t, telemetry::EventKind kind, std::int32_t code,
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

void RigLoop::status(const CycleTiming& t) {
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

CycleVerdict RigLoop::cycle(const CycleTiming& t) {
  // Read: every sensor the rig has, then the drive.
  hal::EncoderSample enc, link;
  hal::PotentiometerSample pot;
  SupervisorObservation o;
  o.encoder_status = hw_.motor_encoder().read(enc);
  o.encoder_sample = enc.sample;
  if (hal::PotentiometerReader* p = hw_.spring_potentiometer()) {
    o.has_potentiometer = true;
    o.potentiometer_status = p->read(pot);
    o.potentiometer_sample = pot.sample;
  }
  if (hal::EncoderReader* l = hw_.link_encoder()) {
    o.has_link_encoder = true;
    o.link_encoder_status = l->read(link);
    o.link_encoder_sample = link.sample;
  }
  if (hal::EmergencyStopInput* e = hw_.emergency_stop_input()) {
    hal::EmergencyStopSample es;
    o.has_emergency_stop = true;
    o.emergency_stop_status = e->read(es);
    o.emergency_stop_released = es.released;
    o.emergency_stop_sample = es.sample;
  }
  o.drive_status = hw_.drive().read(drive_);
  o.drive = drive_;
  const hal::GroundTruth* truth = hw_.ground_truth();
  if (truth) truth_ = *truth;  // the truth at the instant the sensors were sampled

  // Control, whenever every read succeeded: the estimate feeds the supervisor's limits even
  // while it stops (so that a reset() sees the rig as it is now); only a running supervisor lets
  // the command through. A failed read never reaches the controller. Time is the cycle index
  // times T_s: exact on any clock, and what the references are defined over.
  const bool reads_ok =
      o.encoder_status == hal::HalStatus::kOk && o.potentiometer_status == hal::HalStatus::kOk &&
      o.link_encoder_status == hal::HalStatus::kOk && o.drive_status == hal::HalStatus::kOk;
  double proposed = 0.0, feedforward = 0.0;
  if (reads_ok) {
    const RigReadings in{static_cast<double>(t.cycle) * ts_,
                         enc.angle,
                         drive_.velocity,
                         pot.deflection,
                         link.angle,
                         drive_.current,
                         enc.sample != last_encoder_sample_,
                         pot.sample != last_potentiometer_sample_,
                         link.sample != last_link_sample_};
    last_encoder_sample_ = enc.sample;
    last_potentiometer_sample_ = pot.sample;
    last_link_sample_ = link.sample;
    // A compliant stop under way scales the force reference (1 otherwise).
    const ForceRelease release = supervisor_.force_release();
    controller_.set_force_release(release.scale, release.scale_rate);
    controller_.set_braking(supervisor_.braking());
    const RigControlOutput& c = controller_.step(in);
    proposed = c.command;
    feedforward = c.command_feedforward;
    o.angle = c.angle;
    o.velocity = c.velocity;
    o.spring_force = c.spring_force;
    o.force_error = c.force_reference - c.spring_force;
    o.position_error = c.desired_angle - c.angle;
  } else {
    o.angle = sample_.ankle_angle;
    o.velocity = sample_.ankle_velocity;
    o.spring_force = sample_.spring_force;
  }
  // Supervise, then act: the drive never gets anything but the supervisor's command.
  supervisor_.observe(t.cycle, o);
  const SupervisorAction a = supervisor_.act(proposed, drive_.velocity, feedforward);
  // The controller's command is what reaches the drive this cycle (not a stop's zero).
  const bool controlled = supervisor_.running();

  // Write, then sync.
  if (hw_.drive().write({a.command}) != hal::HalStatus::kOk && supervisor_.running()) {
    supervisor_.report(kFaultHal);
  }
  if (a.quick_stop) hw_.drive().quick_stop();
  if (a.disable) hw_.drive().disable();
  hw_.sync();

  // Publish.
  const RigControlOutput& c = controller_.output();
  sample_.time_ns = t.deadline_ns;
  sample_.cycle = t.cycle;
  sample_.mode = static_cast<std::uint8_t>(c.mode);
  sample_.supervisor_state = static_cast<std::uint8_t>(supervisor_.state());
  sample_.fault_flags = supervisor_.faults();
  sample_.force_reference = c.force_reference;
  sample_.spring_force = c.spring_force;
  sample_.ankle_angle = c.angle;
  sample_.ankle_velocity = c.velocity;
  sample_.desired_angle = c.desired_angle;
  sample_.motor_angle = enc.angle;
  sample_.motor_velocity = drive_.velocity;
  sample_.command = a.command;
  sample_.motor_current = drive_.current;
  sample_.potentiometer_voltage = pot.voltage;
  sample_.encoder_counts = enc.counts;
  sample_.wake_latency_ns = static_cast<std::int32_t>(t.wake_latency_ns);
  sample_.compute_ns = static_cast<std::int32_t>(t.last_compute_ns);
  sample_.ankle_stiffness = c.ankle_stiffness;
  sample_.ankle_damping = c.ankle_damping;
  sample_.ankle_stiffness_bound = c.ankle_stiffness_bound;
  sample_.ankle_stiffness_uncertainty = c.ankle_stiffness_uncertainty;
  sample_.impedance_fit = c.impedance_fit;
  sample_.patient_torque = c.patient_torque;
  sample_.ankle_excitation = c.ankle_excitation;
  sample_.impedance_confident = c.impedance_confident ? 1 : 0;
  // The rig by what it measures: the SRPAR's spring potentiometer, the joint's link encoder.
  sample_.rig = hw_.spring_potentiometer() ? telemetry::kRigSrpar : telemetry::kRigRotary;
  sample_.link_inertia = c.link_inertia;
  sample_.gain_link_inertia = c.gain_link_inertia;
  sample_.link_inertia_estimate = c.link_inertia_estimate;
  sample_.link_inertia_confident = c.link_inertia_confident ? 1 : 0;
  sample_.wall_torque = c.wall_torque;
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
    std::snprintf(text, sizeof text, "safe stop (%s): %s",
                  to_string(supervisor_.stop_kind()).data(), fault_name(new_faults).data());
    event(t, telemetry::EventKind::kFault, static_cast<std::int32_t>(new_faults), text);
    reported_faults_ |= new_faults;
  }
  if (t.cycle % 100 == 0) status(t);
  const CycleRecord record{t, sample_, c, drive_, truth ? &truth_ : nullptr, controlled};
  for (std::size_t i = 0; i < num_observers_; ++i) observers_[i]->on_cycle(record);
  return supervisor_.stopped() ? CycleVerdict::kStop : CycleVerdict::kContinue;
}

}  // namespace seactl::loop
