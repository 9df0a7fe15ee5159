#pragma once

#include <array>
#include <cstdint>

namespace seactl::telemetry {

/// What the supervisor is doing (telemetry enum; values are stable on the wire).
enum class SupervisorState : std::uint8_t {
  kStarting = 0,
  kRunning = 1,
  kStopping = 2,  ///< safe stop in progress (zero command, then quick stop / disable)
  kStopped = 3,   ///< latched safe stop: needs an explicit reset
  /// Compliant stop in progress: the force law runs on, its reference ramped to zero, until
  /// the rig is at rest at zero force (then the quick stop from rest, and disable).
  kReleasing = 4,
};

/// Per-cycle sample, pushed by the real-time thread. Plain, fixed-size, trivially copyable.
struct CycleSample {
  std::int64_t time_ns = 0;  ///< CLOCK_MONOTONIC (or simulated) time of the cycle's deadline
  std::uint64_t cycle = 0;
  std::uint8_t mode = 0;  ///< the controller's Markov mode (1 fixed, 2 resistive, 3 passive)
  std::uint8_t supervisor_state = 0;
  std::uint32_t fault_flags = 0;       ///< bit set of FaultFlag
  double force_reference = 0.0;        ///< F_d [N] (SRPAR) or desired torque [N m]
  double spring_force = 0.0;           ///< measured F_s [N] (SRPAR) or spring torque [N m]
  double ankle_angle = 0.0;            ///< phi_l [rad] (SRPAR) or link angle q [rad]
  double ankle_velocity = 0.0;         ///< [rad/s]
  double desired_angle = 0.0;          ///< [rad]
  double motor_angle = 0.0;            ///< [rad]
  double motor_velocity = 0.0;         ///< [rad/s], as the drive reports it
  double command = 0.0;                ///< what was written to the drive [rad/s] or [N m]
  double motor_current = 0.0;          ///< [A], as the drive reports it
  double potentiometer_voltage = 0.0;  ///< raw [V] at the ADC (SRPAR; 0 without one)
  std::int64_t encoder_counts = 0;     ///< raw motor encoder counts since activation
  std::int32_t wake_latency_ns = 0;    ///< this cycle's wake-up latency
  std::int32_t compute_ns = 0;         ///< this cycle's compute time
  // The patient as the SRPAR controller estimates it (0 on the rotary joint).
  double ankle_stiffness = 0.0;        ///< K_h-hat [N m/rad]
  double ankle_damping = 0.0;          ///< C_h-hat [N m s/rad]
  double ankle_stiffness_bound = 0.0;  ///< sigma_tau / sigma_phi [N m/rad]
  /// how far the patient's drifting push and the sensor's noise can have moved K_h-hat [N m/rad]
  double ankle_stiffness_uncertainty = 0.0;
  double impedance_fit = 0.0;         ///< share of the torque variance the fit explains
  double patient_torque = 0.0;        ///< tau_h-hat of the disturbance observer [N m]
  std::uint8_t ankle_excitation = 0;  ///< 0 none, 1 moving, 2 locked
  std::uint8_t impedance_confident = 0;
  /// Which rig the log is of (the tools pick their layout from it): kRigSrpar, kRigRotary.
  std::uint8_t rig = 0;
  // The rotary joint's link inertia (0 on the SRPAR) [kg m^2].
  double link_inertia = 0.0;           ///< J_l of the payload in place (the schedule)
  double gain_link_inertia = 0.0;      ///< J_l the cascade's gains are tuned for
  double link_inertia_estimate = 0.0;  ///< J_l-hat
  std::uint8_t link_inertia_confident = 0;
  double wall_torque = 0.0;  ///< SRPAR: the virtual wall's tau_w in F_d [N m] (0 between walls)
};
constexpr std::uint8_t kRigSrpar = 1;
constexpr std::uint8_t kRigRotary = 2;

/// Latency percentiles of one quantity [ns].
struct LatencyStats {
  std::int64_t p50 = 0, p99 = 0, p999 = 0, max = 0;
};

/// 10 Hz status.
struct StatusSample {
  std::int64_t time_ns = 0;
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;
  std::uint64_t sample_drops = 0;  ///< telemetry samples the ring could not take
  std::uint64_t event_drops = 0;
  LatencyStats wake_latency;
  LatencyStats compute;
  std::uint8_t supervisor_state = 0;
  std::uint32_t fault_flags = 0;
  std::array<char, 32> config_hash{};  ///< NUL-terminated
};

enum class EventKind : std::uint8_t { kInfo = 0, kFault = 1, kModeChange = 2, kGainChange = 3 };

/// An event: a fault, a mode change, a gain change.
struct EventSample {
  std::int64_t time_ns = 0;
  std::uint64_t cycle = 0;
  std::uint8_t kind = 0;        ///< EventKind
  std::int32_t code = 0;        ///< FaultFlag bit for faults, new mode for mode changes
  std::array<char, 96> text{};  ///< NUL-terminated, human-readable
};

}  // namespace seactl::telemetry
