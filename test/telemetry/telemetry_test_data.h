#pragma once
// Deterministic, field-distinguishing telemetry for the LCM tests.
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "seactl/telemetry/telemetry_types.h"

namespace seactl::telemetry::test {

inline CycleSample make_sample(std::uint64_t k) {
  CycleSample s;
  const double x = static_cast<double>(k);
  s.time_ns = 1'000'000'000'000LL + static_cast<std::int64_t>(k) * 1'000'000;
  s.cycle = k;
  s.mode = static_cast<std::uint8_t>(1 + k % 3);
  s.supervisor_state = static_cast<std::uint8_t>(k % 4);
  s.fault_flags =
      static_cast<std::uint32_t>(0x80000001u ^ static_cast<std::uint32_t>(k));  // bit 31 too
  s.force_reference = 10.0 + 0.25 * x;
  s.spring_force = -3.5 + 1e-3 * x;
  s.ankle_angle = 0.125 * x;
  s.ankle_velocity = -0.0625 * x;
  s.desired_angle = 1.0 / (1.0 + x);
  s.motor_angle = 1e6 + x;
  s.motor_velocity = -1e-9 * x;
  s.command = 3.0 * x - 7.0;
  s.motor_current = -2.5 + 0.01 * x;
  s.potentiometer_voltage = 2.5 + 1e-4 * x;
  s.encoder_counts = -static_cast<std::int64_t>(k) * 1000003;  // sign and width survive
  s.wake_latency_ns = static_cast<std::int32_t>(1000 + k);
  s.compute_ns = -static_cast<std::int32_t>(k);  // sign survives
  s.ankle_stiffness = 200.0 + x;
  s.ankle_damping = 5.0 - 1e-3 * x;
  s.ankle_stiffness_bound = 1e5 * (1.0 + x);
  s.ankle_stiffness_uncertainty = 30.0 * (1.0 + x);
  s.impedance_fit = 1.0 / (2.0 + x);
  s.patient_torque = -1.5 + 0.125 * x;
  s.ankle_excitation = static_cast<std::uint8_t>(k % 3);
  s.impedance_confident = static_cast<std::uint8_t>(k % 2);
  s.rig = static_cast<std::uint8_t>(1 + k % 2);
  s.link_inertia = 0.5 + 1e-3 * x;
  s.gain_link_inertia = 0.75 - 1e-4 * x;
  s.link_inertia_estimate = 2.0 / (1.0 + x);
  s.link_inertia_confident = static_cast<std::uint8_t>((k / 2) % 2);
  s.wall_torque = -0.75 + 0.0625 * x;
  return s;
}

inline StatusSample make_status(std::uint64_t k) {
  StatusSample st;
  st.time_ns = 5'000'000'000LL + static_cast<std::int64_t>(k) * 100'000'000;
  st.cycles = 100 * k + 1;
  st.overruns = k + 2;
  st.sample_drops = k + 3;
  st.event_drops = k + 4;
  st.wake_latency = {static_cast<std::int64_t>(10 + k), static_cast<std::int64_t>(20 + k),
                     static_cast<std::int64_t>(30 + k), static_cast<std::int64_t>(40 + k)};
  st.compute = {static_cast<std::int64_t>(50 + k), static_cast<std::int64_t>(60 + k),
                static_cast<std::int64_t>(70 + k), static_cast<std::int64_t>(80 + k)};
  st.supervisor_state = static_cast<std::uint8_t>(k % 4);
  st.fault_flags = 0xF0000000u | static_cast<std::uint32_t>(k);
  std::snprintf(st.config_hash.data(), st.config_hash.size(), "%016llx%015llx",
                static_cast<unsigned long long>(0xdeadbeefcafef00dULL + k),
                static_cast<unsigned long long>(k));  // 31 characters + NUL: the full array
  return st;
}

inline EventSample make_event(std::uint64_t k) {
  EventSample e;
  e.time_ns = 7'000'000'000LL + static_cast<std::int64_t>(k);
  e.cycle = 1000 * k;
  e.kind = static_cast<std::uint8_t>(k % 4);
  e.code = static_cast<std::int32_t>(k) - 2;
  std::snprintf(e.text.data(), e.text.size(), "event %llu: mode change to %d",
                static_cast<unsigned long long>(k), static_cast<int>(1 + k % 3));
  return e;
}

}  // namespace seactl::telemetry::test
