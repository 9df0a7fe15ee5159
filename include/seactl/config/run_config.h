#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "seactl/config/config_node.h"
#include "seactl/config/patient.h"
#include "seactl/config/rotary_joint.h"
#include "seactl/config/srpar_platform.h"
#include "seactl/config/urdf_model.h"
#include "seactl/control/discrete_filter.h"
#include "seactl/control/rrdmjls_gain_table.h"
#include "seactl/model/operation_mode.h"
#include "seactl/model/signal_profile.h"

namespace seactl::config {

/// Reads a SignalProfile from a mapping such as {type: sine, amplitude: 60, frequency: 0.5}.
SignalProfile parse_signal_profile(const Node& node, const std::string& unit);

/// The SRPAR rig: platform, its URDF ankle joint, and the patient strapped to it.
struct SrparRig {
  SrparPlatform platform;
  UrdfJoint ankle;
  Patient patient;
};

/// The FourByThree joint with its payload; link_inertia = URDF link axis inertia + payload.
struct RotaryRig {
  RotaryJoint joint;
  UrdfJoint urdf_joint;
  Payload payload;
  double link_inertia = 0.0;  ///< J_l [kg m^2]
};

struct LoopSpec {
  double rate_hz = 0.0;   ///< the control loop rate; must match the platform's sample time
  double duration = 0.0;  ///< run length [s]
  std::string clock;      ///< "realtime" (CLOCK_MONOTONIC deadlines) or "simulated"
  // realtime clock only
  int priority = 0;  ///< SCHED_FIFO priority (0: none)
  int cpu = -1;      ///< CPU to pin the loop thread to (-1: none)
  bool lock_memory = false;
  bool realtime_required = false;  ///< refuse to run without SCHED_FIFO and mlockall
  std::string overrun_policy;      ///< "catch_up", "skip" or "fault"
  int overrun_fault_after = 0;
};

/// The supervisor's own settings; its limits come from the URDF and the platform.
struct SupervisorSpec {
  int stale_cycles = 0;
  double stop_timeout = 0.0;         ///< [s]
  double standstill_velocity = 0.0;  ///< [rad/s]
};

/// Telemetry over LCM.
struct TelemetrySpec {
  bool enabled = false;
  std::string url;               ///< e.g. udpm://239.255.76.67:7667?ttl=0, file://x.lcmlog?mode=w
  std::string channel_prefix;    ///< e.g. SEACTL_
  bool accept_commands = false;  ///< LCM commands are refused unless this is true
};

/// How the simulated patient switches between operation modes.
struct ModeSwitching {
  enum class Type { kSchedule, kMarkov };
  Type type = Type::kSchedule;
  /// kSchedule: mode i from times[i] on; times strictly increasing, times[0] == 0.
  std::vector<double> times;
  std::vector<OperationMode> modes;
  /// kMarkov: the patient's transition matrix is applied once every `markov_period` seconds.
  OperationMode initial_mode = OperationMode::kPassive;
  double markov_period = 0.0;
};

/// Options of the simulated-plant backend.
struct SimOptions {
  std::uint64_t seed = 0;
  int substeps = 0;                  ///< integration sub-steps per sample
  ModeSwitching mode_switching;      ///< SRPAR only
  SignalProfile disturbance_torque;  ///< tau_h (SRPAR) or external link torque (rotary) [N m]
  bool quantize = true;              ///< encoder counts and ADC quantization
  double potentiometer_noise = 0.0;  ///< ADC input noise, standard deviation [V]
  int measurement_delay = 0;         ///< 0 or 1 sample of sensor delay
  bool coulomb_friction = true;      ///< rotary joint: C_m on/off
  bool backlash = true;              ///< rotary joint: backlash on/off
};

/// The controller of a run. SRPAR: open loop, or a force law (RR-DMJLS or H-infinity) under a
/// force reference or the impedance law of Eq. 22, with the gain row chosen by the mode detector
/// or held. The rotary joint: open loop until the PD-PI cascade lands.
struct ControllerSpec {
  std::string type;              ///< "open_loop", "rrdmjls", "hinf"
  SignalProfile command;         ///< open_loop: motor velocity [rad/s] (SRPAR) or torque [N m]
  double velocity_cutoff = 0.0;  ///< estimator rate filter [Hz]
  double output_limit = 0.0;     ///< M_u [rad/s] of the force laws
  // rrdmjls
  std::filesystem::path rrdmjls_design;
  std::filesystem::path rrdmjls_gains;
  RrDmjlsGainTable gain_table;
  // hinf
  std::filesystem::path hinf_filter;
  DiscreteFilterFile filter;
  // gain row / Markov mode
  std::string mode_source;  ///< "detector" or "constant"
  OperationMode initial_mode = OperationMode::kFixed;
  // outer loop
  std::string reference;          ///< "force" or "impedance"
  SignalProfile force_reference;  ///< [N]
  SignalProfile trajectory;       ///< desired ankle angle [rad]
};

/// A run file composes a platform, a patient or payload, a backend and a controller.
struct RunConfig {
  std::filesystem::path file;
  /// Hash of the text of the run file and of every file it names (status telemetry, logs).
  std::string config_hash;
  std::optional<SrparRig> srpar;
  std::optional<RotaryRig> rotary;
  LoopSpec loop;
  SupervisorSpec supervisor;
  TelemetrySpec telemetry;
  std::string backend;  ///< "sim" (the EPOS CANopen backend comes later)
  SimOptions sim;
  ControllerSpec controller;

  double sample_time() const { return 1.0 / loop.rate_hz; }
};

/// Loads a run file and every file it names, validating all of it. Throws ConfigError.
RunConfig load_run_config(const std::filesystem::path& file);

}  // namespace seactl::config
