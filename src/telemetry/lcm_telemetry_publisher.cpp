#include "seactl/telemetry/lcm_telemetry_publisher.h"

#include <cstring>
#include <lcm/lcm-cpp.hpp>
#include <stdexcept>

#include "seactl_lcm/cycle_sample_t.hpp"
#include "seactl_lcm/event_t.hpp"
#include "seactl_lcm/status_t.hpp"

namespace seactl::telemetry {
namespace {

template <std::size_t N>
std::string to_string(const std::array<char, N>& text) {
  // NUL-terminated by contract; never read past the array if it is not.
  return std::string(text.data(), strnlen(text.data(), N));
}

seactl_lcm::latency_stats_t to_lcm(const LatencyStats& l) {
  seactl_lcm::latency_stats_t out;
  out.p50 = l.p50;
  out.p99 = l.p99;
  out.p999 = l.p999;
  out.max = l.max;
  return out;
}

}  // namespace

LcmTelemetryPublisher::LcmTelemetryPublisher(const std::string& url,
                                             const std::string& channel_prefix)
    : url_(url),
      sample_channel_(channel_prefix + "SAMPLE"),
      status_channel_(channel_prefix + "STATUS"),
      event_channel_(channel_prefix + "EVENT"),
      lcm_(std::make_unique<lcm::LCM>(url)) {
  if (!lcm_->good()) {
    throw std::runtime_error("LcmTelemetryPublisher: cannot initialise LCM with URL \"" + url +
                             "\"");
  }
}

LcmTelemetryPublisher::~LcmTelemetryPublisher() = default;

seactl_lcm::cycle_sample_t LcmTelemetryPublisher::to_lcm(const CycleSample& s) {
  seactl_lcm::cycle_sample_t out;
  out.time_ns = s.time_ns;
  out.cycle = static_cast<std::int64_t>(s.cycle);
  out.mode = s.mode;
  out.supervisor_state = s.supervisor_state;
  out.fault_flags = static_cast<std::int64_t>(s.fault_flags);
  out.force_reference = s.force_reference;
  out.spring_force = s.spring_force;
  out.ankle_angle = s.ankle_angle;
  out.ankle_velocity = s.ankle_velocity;
  out.desired_angle = s.desired_angle;
  out.motor_angle = s.motor_angle;
  out.motor_velocity = s.motor_velocity;
  out.command = s.command;
  out.motor_current = s.motor_current;
  out.potentiometer_voltage = s.potentiometer_voltage;
  out.encoder_counts = s.encoder_counts;
  out.wake_latency_ns = s.wake_latency_ns;
  out.compute_ns = s.compute_ns;
  out.ankle_stiffness = s.ankle_stiffness;
  out.ankle_damping = s.ankle_damping;
  out.ankle_stiffness_bound = s.ankle_stiffness_bound;
  out.ankle_stiffness_uncertainty = s.ankle_stiffness_uncertainty;
  out.impedance_fit = s.impedance_fit;
  out.patient_torque = s.patient_torque;
  out.ankle_excitation = static_cast<std::int8_t>(s.ankle_excitation);
  out.impedance_confident = static_cast<std::int8_t>(s.impedance_confident);
  out.rig = static_cast<std::int8_t>(s.rig);
  out.link_inertia = s.link_inertia;
  out.gain_link_inertia = s.gain_link_inertia;
  out.link_inertia_estimate = s.link_inertia_estimate;
  out.link_inertia_confident = static_cast<std::int8_t>(s.link_inertia_confident);
  out.wall_torque = s.wall_torque;
  return out;
}

seactl_lcm::status_t LcmTelemetryPublisher::to_lcm(const StatusSample& s) {
  seactl_lcm::status_t out;
  out.time_ns = s.time_ns;
  out.cycles = static_cast<std::int64_t>(s.cycles);
  out.overruns = static_cast<std::int64_t>(s.overruns);
  out.sample_drops = static_cast<std::int64_t>(s.sample_drops);
  out.event_drops = static_cast<std::int64_t>(s.event_drops);
  out.wake_latency = telemetry::to_lcm(s.wake_latency);
  out.compute = telemetry::to_lcm(s.compute);
  out.supervisor_state = s.supervisor_state;
  out.fault_flags = static_cast<std::int64_t>(s.fault_flags);
  out.config_hash = to_string(s.config_hash);
  return out;
}

seactl_lcm::event_t LcmTelemetryPublisher::to_lcm(const EventSample& e) {
  seactl_lcm::event_t out;
  out.time_ns = e.time_ns;
  out.cycle = static_cast<std::int64_t>(e.cycle);
  out.kind = e.kind;
  out.code = e.code;
  out.text = to_string(e.text);
  return out;
}

void LcmTelemetryPublisher::publish(const CycleSample& s) {
  const auto msg = to_lcm(s);
  if (lcm_->publish(sample_channel_, &msg) != 0) failures_.fetch_add(1, std::memory_order_relaxed);
}

void LcmTelemetryPublisher::publish(const StatusSample& s) {
  const auto msg = to_lcm(s);
  if (lcm_->publish(status_channel_, &msg) != 0) failures_.fetch_add(1, std::memory_order_relaxed);
}

void LcmTelemetryPublisher::publish(const EventSample& e) {
  const auto msg = to_lcm(e);
  if (lcm_->publish(event_channel_, &msg) != 0) failures_.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace seactl::telemetry
