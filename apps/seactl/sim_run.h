#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "seactl/config/run_config.h"
#include "seactl/telemetry/telemetry_types.h"

namespace seactl::apps {

/// What a run reports: enough to see at a glance that the rig did what it was told.
struct RunSummary {
  std::string rig;
  std::string backend;
  std::string controller;
  std::uint64_t cycles = 0;
  double simulated_time = 0.0;   ///< [s]
  double wall_time = 0.0;        ///< [s]
  double max_abs_command = 0.0;  ///< rad/s or N m
  std::uint64_t command_limited_cycles = 0;
  std::uint64_t hal_errors = 0;
  std::string stop_reason;
  bool interrupted = false;  ///< SIGINT/SIGTERM: safe stop, not a fault
  // The loop (SRPAR)
  std::string clock;
  std::uint64_t overruns = 0, skipped = 0;
  telemetry::LatencyStats wake_latency, compute;
  std::string supervisor;  ///< what latched the stop
  std::uint64_t telemetry_published = 0, telemetry_drops = 0;
  // SRPAR
  double max_abs_spring_force = 0.0;       ///< true F_s [N]
  double force_estimate_rms_error = 0.0;   ///< estimate from the sensors vs truth [N]
  double force_tracking_rms_error = 0.0;   ///< F_d - F_s (measured) [N], closed loop
  std::uint64_t force_limited_cycles = 0;  ///< the force law at M_u
  double detector_agreement = 0.0;  ///< share of cycles the detector named the patient's mode
  double ankle_angle_min = 0.0, ankle_angle_max = 0.0;  ///< true phi_l [rad]
  double max_abs_motor_velocity = 0.0;                  ///< [rad/s]
  double max_abs_current = 0.0;                         ///< [A]
  std::uint64_t current_limited_cycles = 0;
  std::array<double, 3> mode_fraction{};  ///< time share of fixed, resistive, passive
  std::uint64_t mode_changes = 0;
  // Rotary joint
  double link_inertia = 0.0;
  double link_angle_min = 0.0, link_angle_max = 0.0;
  double max_abs_spring_torque = 0.0;
  double link_angle_estimate_max_error = 0.0;
};

/// Runs the configured rig against its simulated plant, open loop, as fast as the CPU allows.
/// Returns false (with summary.stop_reason) if the HAL refused to start or failed mid-run.
bool run_simulation(const config::RunConfig& config, RunSummary& summary);

std::string summary_text(const RunSummary& s);
std::string summary_json(const RunSummary& s);

}  // namespace seactl::apps
