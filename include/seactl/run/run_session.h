#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "seactl/config/run_config.h"
#include "seactl/control/rig_controller.h"
#include "seactl/hal/hardware_backend.h"
#include "seactl/loop/loop_clock.h"
#include "seactl/loop/loop_observer.h"
#include "seactl/loop/loop_watchdogs.h"
#include "seactl/loop/run_metrics.h"
#include "seactl/loop/supervisor.h"
#include "seactl/telemetry/telemetry_types.h"

namespace seactl::run {

/// What a terminal may show of a running rig, sampled from the loop about every 200 ms.
struct LiveStatus {
  double time = 0.0;             ///< [s]
  double force_reference = 0.0;  ///< F_d [N] / [N m]
  double spring_force = 0.0;     ///< measured F_s [N] / tau_s [N m]
  double angle = 0.0;            ///< ankle / link [rad]
  OperationMode mode = OperationMode::kFixed;
  bool running = true;  ///< false once the supervisor is stopping
};

/// How a run ended.
enum class RunOutcome : std::uint8_t {
  kCompleted,        ///< ran its duration, then the safe stop
  kInterrupted,      ///< a signal asked for the stop: safe stop completed, not a fault
  kFault,            ///< the supervisor latched a fault: safe stop, with the reason
  kStartFailed,      ///< the HAL did not start: nothing moved
  kRealtimeRefused,  ///< loop.realtime.required and the real-time set-up failed: nothing moved
};

constexpr std::string_view to_string(RunOutcome o) {
  switch (o) {
    case RunOutcome::kCompleted:
      return "completed";
    case RunOutcome::kInterrupted:
      return "interrupted";
    case RunOutcome::kFault:
      return "fault";
    case RunOutcome::kStartFailed:
      return "start failed";
    case RunOutcome::kRealtimeRefused:
      return "real time refused";
  }
  return "unknown";
}

/// A restart of the rig after a drive power cycle (epos.restart_after_power_cycle).
struct RestartRecord {
  std::uint64_t stop_cycle = 0;    ///< the cycle the power cycle's safe stop latched at
  std::uint64_t resume_cycle = 0;  ///< the loop's first cycle after the restart
  std::string cause;               ///< what the supervisor latched ("HAL read/write error")
};

/// What a run reports: the session (start-up, clock, timing, supervisor, telemetry) and the
/// figures of its cycles (measured, and ground truth when the backend is a simulator).
struct RunSummary {
  config::RigKind rig = config::RigKind::kSrpar;
  config::BackendKind backend = config::BackendKind::kSim;
  ControllerType controller = ControllerType::kOpenLoop;
  config::ClockKind clock = config::ClockKind::kSimulated;
  RunOutcome outcome = RunOutcome::kCompleted;
  std::string stop_reason;  ///< empty for kCompleted; the fault, the signal or the start error
  int signal = 0;           ///< the signal that asked for the stop (kInterrupted)
  std::uint64_t cycles = 0;
  double simulated_time = 0.0;  ///< cycles T_s [s]
  double wall_time = 0.0;       ///< [s]
  std::uint64_t overruns = 0, skipped = 0;
  telemetry::LatencyStats wake_latency, compute;
  std::string realtime_problems;  ///< what the real-time set-up did not get, one per line
  std::string supervisor;         ///< what latched the stop ("stop requested" at the end)
  std::uint32_t fault_flags = 0;
  std::uint64_t fault_cycle = 0;
  /// The stop the first fault asked for, the one done in the end (they differ when a harder
  /// fault came during a compliant stop or its timeout passed), and the compliant stop's figures.
  loop::StopKind first_stop_kind = loop::StopKind::kNone, stop_kind = loop::StopKind::kNone;
  bool compliant_timed_out = false;
  double compliant_release_time = 0.0;  ///< from the stop to rest at zero force [s]
  /// The most cycles a sensor sample went without advancing, and the limit
  /// (supervisor.stale_cycles) beyond which the supervisor stops.
  std::uint64_t longest_stale_cycles = 0;
  int stale_cycles_limit = 0;
  /// How close the run came to each watchdog's stop: the peaks, and the limits they are held to.
  loop::WatchdogPeaks watchdog_peaks;
  loop::WatchdogLimits watchdog_limits;
  std::uint64_t telemetry_published = 0, telemetry_drops = 0;
  double link_inertia = 0.0;  ///< rotary joint: J_l at the run's start [kg m^2]
  /// Rotary joint: the payload changes the run reached (time [s], J_l [kg m^2]), in order, and
  /// the J_l in force at its end.
  std::vector<PayloadChange> payload_changes;
  double link_inertia_at_end = 0.0;
  loop::RunFigures figures;
  std::string backend_report;  ///< HardwareBackend::report() after the run (EPOS: bus, PDOs)
  std::vector<RestartRecord> restarts;  ///< after drive power cycles, in order
  std::string restart_failure;          ///< why the last restart was refused (a fault then)

  bool ok() const {
    return outcome == RunOutcome::kCompleted || outcome == RunOutcome::kInterrupted;
  }
};

/// What a caller adds to a run: observers of its cycles, a live view, a test seam.
struct RunHooks {
  /// Observers of every cycle, after the session's own metrics (at most 7).
  std::vector<loop::LoopObserver*> observers;
  /// Called about every 200 ms from the session's thread during a real-time run (a terminal's
  /// status line); never from the loop thread.
  std::function<void(const LiveStatus&)> on_live_status;
  /// Tests: wraps the backend the loop sees (fault injection); returns the wrapper, which the
  /// caller owns and keeps alive for the run.
  std::function<hal::HardwareBackend&(hal::HardwareBackend&)> decorate_backend;
  /// Tests: the loop's clock instead of the one the run file names (e.g. a simulated clock the
  /// test advances to model a slow cycle). The caller owns it.
  loop::LoopClock* clock = nullptr;
  /// Tests: called in the loop's thread right before its first cycle and right after its last
  /// (e.g. to count the loop thread's heap allocations).
  std::function<void()> on_loop_enter, on_loop_exit;
};

/// The controller of a run's rig and law.
std::unique_ptr<RigController> make_rig_controller(const config::RunConfig& rc);

/// The stop a run ended in, in words: "quick stop", or "compliant stop: force released, at rest
/// 0.675 s after the stop began" (the stop reason and the summary's `stop` row).
std::string stop_text(const RunSummary& s);

/// One run on one backend, from start-up to the summary: configure, activate and enable the
/// HAL (naming the component that fails), the rig's controller and supervisor, telemetry, the
/// real-time set-up and the clock of the run file, the signals that end a run in a safe stop
/// (from the first start-up step: INT, TERM, HUP, QUIT, USR1, USR2, ALRM, XCPU, XFSZ, VTALRM,
/// PROF, STKFLT, PWR, SYS, TRAP; PIPE, TSTP, TTIN, TTOU ignored; a signal during homing ends in
/// the drive's quick stop to rest, outcome kInterrupted), the rig loop
/// on the fixed-rate executor, the safe stop at the end, and the summary. Every `seactl run`,
/// every experiment and every closed-loop test goes through here. Throws only for what start-up
/// cannot do (e.g. a telemetry URL LCM refuses), never once the loop runs.
RunSummary run_session(const config::RunConfig& rc, hal::HardwareBackend& hw,
                       const RunHooks& hooks = {});

}  // namespace seactl::run
