#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "seactl/config/config_node.h"
#include "seactl/config/config_trace.h"
#include "seactl/config/epos_options.h"
#include "seactl/config/rig_config.h"
#include "seactl/control/rig_controller.h"
#include "seactl/control/rotary_joint_controller.h"
#include "seactl/control/srpar_controller.h"
#include "seactl/loop/fixed_rate_executor.h"
#include "seactl/model/signal_profile.h"

namespace seactl::config {

/// Reads a SignalProfile from a mapping such as {type: sine, amplitude: 60, frequency: 0.5}.
/// Every number is two-sided: values, offsets and amplitudes within +-max_abs [unit] (`limit`
/// names that bound in the error: "the drive's max_torque (40 N m)"), frequencies below the
/// Nyquist frequency of `sample_time`, phases within +-2 pi, times from 0 to 30 days. Steps take
/// `transition_time` [s] (SignalProfile::transition_time), `step_transition` if not given.
SignalProfile parse_signal_profile(const Node& node, const std::string& unit, double max_abs,
                                   const std::string& limit, double sample_time,
                                   double step_transition = 0.0);

/// The default transition of a reference's steps (force reference, ankle trajectory) [s]: a
/// sharp step has no derivative, so the force law's feedforward sees none and the step goes
/// through the regulator's feedback, which overshoots (issue 21: 10.6-16.8 % at 100 N on the rig
/// design). Blended over this time (minimum jerk, its rate fed forward), measured by
/// ForceStepsOnTheRigDesign: see test/experiments/rig_design_test.cpp.
inline constexpr double kReferenceStepTransition = 0.05;

/// The loop's time source.
enum class ClockKind : std::uint8_t {
  kRealtime,   ///< CLOCK_MONOTONIC absolute deadlines, real-time thread
  kSimulated,  ///< simulated time: as fast as the CPU allows, bit-identical runs
};

/// Which HAL backend a run drives.
enum class BackendKind : std::uint8_t {
  kSim,   ///< the simulated plant of the rig
  kEpos,  ///< a maxon EPOS over CANopen (the `epos:` section); `sim:` is then the virtual drive's
          ///< plant
};

constexpr std::string_view to_string(ClockKind c) {
  return c == ClockKind::kRealtime ? "realtime" : "simulated";
}
constexpr std::string_view to_string(BackendKind b) {
  return b == BackendKind::kSim ? "sim" : "epos";
}
constexpr std::string_view to_string(RigKind r) {
  return r == RigKind::kSrpar ? "srpar" : "fourbythree_joint";
}
constexpr std::string_view to_string(loop::OverrunPolicy p) {
  switch (p) {
    case loop::OverrunPolicy::kCatchUp:
      return "catch_up";
    case loop::OverrunPolicy::kSkip:
      return "skip";
    case loop::OverrunPolicy::kFault:
      return "fault";
  }
  return "unknown";
}

struct LoopSpec {
  double rate_hz = 0.0;   ///< the control loop rate; must match the platform's sample time
  double duration = 0.0;  ///< run length [s]
  ClockKind clock = ClockKind::kSimulated;
  // realtime clock only
  int priority = 0;  ///< SCHED_FIFO priority (0: none)
  int cpu = -1;      ///< CPU to pin the loop thread to (-1: none)
  bool lock_memory = false;
  bool realtime_required = false;  ///< refuse to run without SCHED_FIFO and mlockall
  loop::OverrunPolicy overrun_policy = loop::OverrunPolicy::kCatchUp;
  int overrun_fault_after = 0;
};

/// The watchdogs of a loop that misbehaves (supervisor.watchdogs, every key optional): the
/// defaults and their reasons are in run_config.cpp and the README ("Supervisor").
struct WatchdogSpec {
  /// stop (a trip is a safe stop), or report (the trip is only recorded: the paper's idealized
  /// drive, backend sim, nothing else).
  bool stop = true;
  double current_window = 1.0;              ///< [s]
  std::optional<double> current_rms_limit;  ///< [A]; default: twice the motor's rated current
  double i2t_limit = 0.8;                   ///< of the rated current squared
  double oscillation_cutoff = 50.0;         ///< [Hz]
  double oscillation_window = 0.2;          ///< [s]
  double oscillation_share = 0.2;           ///< [-]
  std::optional<double> oscillation_floor;  ///< [rad/s] / [N m]; default: 1 % of the command limit
  std::optional<double> tracking_bound;     ///< [N] / [rad]; default: per rig (run_config.cpp)
  double tracking_time = 0.5;               ///< [s]
};

/// The compliant stop (supervisor.compliant_stop, SRPAR only; every key optional).
struct CompliantStopSpec {
  double ramp_time = 0.5;    ///< F_d's half-cosine ramp to zero [s]
  double timeout = 3.0;      ///< from the fault to the quick stop if not at rest by then [s]
  double rest_force = 10.0;  ///< |F_s| below which the spring has let go [N]
};

/// The braking stop (supervisor.braking_stop, rotary joint only; every key optional).
struct BrakingStopSpec {
  double timeout = 2.0;         ///< from the fault to the quick stop if not at rest by then [s]
  double rest_velocity = 0.05;  ///< |link velocity| below which the link is at rest [rad/s]
  /// The brake's largest deceleration [rad/s^2]; default: the trajectory's max_acceleration.
  std::optional<double> deceleration;
};

/// The supervisor's own settings; its limits come from the URDF and the platform.
struct SupervisorSpec {
  int stale_cycles = 0;
  double stop_timeout = 0.0;         ///< [s]
  double standstill_velocity = 0.0;  ///< [rad/s]
  WatchdogSpec watchdogs;
  CompliantStopSpec compliant_stop;
  BrakingStopSpec braking_stop;
};

/// Telemetry over LCM.
struct TelemetrySpec {
  bool enabled = false;
  std::string url;               ///< e.g. udpm://239.255.76.67:7667?ttl=0, file://x.lcmlog?mode=w
  std::string channel_prefix;    ///< e.g. SEACTL_
  bool accept_commands = false;  ///< LCM commands are refused unless this is true
};

/// The controller of a run: the typed parameters of the rig's controller, and the files they
/// came from (for the configuration hash and the reports).
struct ControllerSpec {
  SrparControllerParams srpar;           ///< SRPAR rig
  RotaryJointControllerParams rotary;    ///< rotary joint
  std::filesystem::path rrdmjls_design;  ///< kRrDmjls
  std::filesystem::path rrdmjls_gains;
  std::filesystem::path hinf_filter;  ///< kHinf
  std::filesystem::path hinf_source;  ///< kHinf: the continuous controller the filter names
  /// kCascade: controller.cascade.payload_schedule, and the payload files it names.
  std::vector<PayloadChange> payload_changes;
  std::vector<std::filesystem::path> payload_files;
};

/// A run file composes a platform, a patient or payload, a backend and a controller.
struct RunConfig {
  std::filesystem::path file;
  /// Hash of the text of the run file and of every file it names (status telemetry, logs).
  std::string config_hash;
  /// Hash of what the simulated plant is made of: the platform (or joint), patient (or payload)
  /// and URDF files and the sim section. A virtual drive names it (its 0x1008) and the EPOS
  /// master refuses a virtual drive that simulates another plant than its run file's.
  std::string plant_hash;
  /// Every file the run reads: the run file, the platform (or joint), the patient (or payloads),
  /// the URDF, the controller's gain table and design or its filter and the filter's source,
  /// the drive's device description. A telemetry log may be none of them (by device and inode).
  std::vector<std::filesystem::path> input_files;
  /// Values loaded but implausible for their unit (a stiffness in N m/deg?): `seactl run` and
  /// `check-config` print them; they do not stop a run.
  std::vector<ConfigWarning> warnings;
  RigKind rig = RigKind::kSrpar;
  std::optional<SrparRig> srpar;
  std::optional<RotaryRig> rotary;
  LoopSpec loop;
  SupervisorSpec supervisor;
  TelemetrySpec telemetry;
  BackendKind backend = BackendKind::kSim;
  SimOptions sim;
  EposOptions epos;  ///< backend kEpos
  ControllerSpec controller;

  double sample_time() const { return 1.0 / loop.rate_hz; }
  ControllerType controller_type() const {
    return rig == RigKind::kSrpar ? controller.srpar.type : controller.rotary.type;
  }
  /// Cycles the run lasts: duration times rate.
  std::uint64_t cycles() const;
};

/// Loads a run file and every file it names, validating all of it. Throws ConfigError.
RunConfig load_run_config(const std::filesystem::path& file);

}  // namespace seactl::config
