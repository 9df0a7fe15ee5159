#include "seactl/run/run_session.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <thread>

#include "seactl/loop/fixed_rate_executor.h"
#include "seactl/loop/loop_clock.h"
#include "seactl/loop/rig_loop.h"
#include "seactl/loop/supervisor.h"
#include "seactl/run/supervisor_limits.h"
#include "seactl/run/telemetry_runtime.h"

namespace seactl::run {
namespace {

using WallClock = std::chrono::steady_clock;

/// The signal that asked for the stop (0: none). Written by the handler, read by the loop.
std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_stop_signal(int signal) { g_stop_signal.store(signal); }

/// Every signal whose default action would end the process (or freeze it) without the safe
/// stop asks for the stop instead, in every phase of a run from the first start-up step (boot,
/// homing, the home check) to the last cycle: the terminal's (INT, QUIT, HUP), a service
/// manager's (TERM), the kernel's for a limit reached (XCPU: RLIMIT_RTTIME, a real-time loop
/// that hogged the CPU; XFSZ: the telemetry log at RLIMIT_FSIZE), the timers' (ALRM, VTALRM,
/// PROF), the user's (USR1, USR2), and the rarely sent PWR, STKFLT, SYS, TRAP when sent by
/// kill. Ignored: PIPE (a closed pipe on stdout, a telemetry peer gone: the write fails and
/// says so) and the job-control stops TSTP, TTIN, TTOU (a loop frozen with the drive enabled is
/// worse than a loop that runs on; SIGSTOP cannot be caught, and the drive's heartbeat
/// consumer is what stops the motor then). The previous dispositions come back when the run
/// ends.
class StopSignals {
 public:
  static constexpr std::array<int, 15> kStop = {SIGINT,  SIGTERM,   SIGHUP,  SIGQUIT, SIGUSR1,
                                                SIGUSR2, SIGALRM,   SIGXCPU, SIGXFSZ, SIGVTALRM,
                                                SIGPROF, SIGSTKFLT, SIGPWR,  SIGSYS,  SIGTRAP};
  static constexpr std::array<int, 4> kIgnore = {SIGPIPE, SIGTSTP, SIGTTIN, SIGTTOU};
  StopSignals() {
    g_stop_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    for (std::size_t i = 0; i < kStop.size(); ++i) sigaction(kStop[i], &sa, &old_[i]);
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    for (std::size_t i = 0; i < kIgnore.size(); ++i)
      sigaction(kIgnore[i], &ignore, &old_ignored_[i]);
  }
  ~StopSignals() {
    for (std::size_t i = 0; i < kStop.size(); ++i) sigaction(kStop[i], &old_[i], nullptr);
    for (std::size_t i = 0; i < kIgnore.size(); ++i)
      sigaction(kIgnore[i], &old_ignored_[i], nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  std::array<struct sigaction, kStop.size()> old_{};
  std::array<struct sigaction, kIgnore.size()> old_ignored_{};
};

std::string signal_text(int s) {
  const char* abbrev = sigabbrev_np(s);
  return std::string("SIG") + (abbrev ? abbrev : std::to_string(s).c_str());
}

/// configure -> activate -> enable, every component by name; returns the error, or "".
std::string start(hal::HardwareBackend& hw) {
  const auto each = [&](const char* what, hal::HalStatus (hal::HardwareComponent::*step)()) {
    for (hal::HardwareComponent* c : hw.components()) {
      const hal::HalStatus st = (c->*step)();
      if (st != hal::HalStatus::kOk) {
        const std::string detail = hw.error_detail();
        return "the HAL did not start: " + c->name() + ": " + what + " failed (" +
               std::string(hal::to_string(st)) + ")" + (detail.empty() ? "" : ": " + detail);
      }
    }
    return std::string();
  };
  std::string e = each("configure", &hal::HardwareComponent::configure);
  if (e.empty()) e = each("activate", &hal::HardwareComponent::activate);
  if (e.empty()) {
    const hal::HalStatus st = hw.drive().enable();
    if (st != hal::HalStatus::kOk) {
      const std::string detail = hw.error_detail();
      e = "the HAL did not start: " + hw.drive().name() + ": enable failed (" +
          std::string(hal::to_string(st)) + ")" + (detail.empty() ? "" : ": " + detail);
    }
  }
  return e;
}

/// What the loop thread shares with the status thread: relaxed stores each cycle.
struct SharedStatus {
  std::atomic<std::uint64_t> cycle{0};
  std::atomic<double> force_reference{0.0}, force{0.0}, angle{0.0};
  std::atomic<int> mode{1};
  std::atomic<bool> running{true};
  std::atomic<bool> done{false};
};

/// After a segment of the loop has ended: if its safe stop came from a drive power cycle and
/// the run file allows another restart, restart the hardware (configure: boot and the whole
/// SDO set-up; activate: the zero restored and the home check over hold_s; enable) and the rig
/// loop (supervisor, controller resumed from the measured pose) and return true; otherwise
/// false (a failed restart sets s.restart_failure). Runs in the session's thread, never in the
/// loop's.
bool power_cycle_restart(const config::RunConfig& rc, hal::HardwareBackend& hw, loop::RigLoop& rig,
                         const loop::Supervisor& supervisor, TelemetryRuntime& telemetry,
                         const config::EposPowerCycleRestartOptions& policy, std::uint64_t base,
                         std::uint64_t cycles, bool realtime_refused, RunSummary& s) {
  if (rc.backend != config::BackendKind::kEpos || realtime_refused || !hw.power_cycled()) {
    return false;
  }
  if (static_cast<int>(s.restarts.size()) >= policy.max_restarts) return false;
  if (g_stop_signal.load() != 0 || base >= cycles || !supervisor.stopped()) return false;
  // A power cycle shows as a HAL error (the boot-up) and the sensors going stale: any other
  // cause in the latched set is not the power cycle's, and is not restarted.
  constexpr std::uint32_t kPowerCycleFaults = loop::kFaultHal | loop::kFaultStaleEncoder |
                                              loop::kFaultStalePotentiometer |
                                              loop::kFaultStaleDrive;
  if ((supervisor.faults() & ~kPowerCycleFaults) != 0) return false;
  RestartRecord r;
  r.stop_cycle = supervisor.fault_cycle();
  r.resume_cycle = base;
  r.cause = std::string(loop::fault_name(supervisor.first_faults()));
  const auto push_event = [&](telemetry::EventKind kind, const std::string& text) {
    if (telemetry::TelemetrySink* sink = telemetry.sink()) {
      telemetry::EventSample e;
      e.cycle = base;
      e.kind = static_cast<std::uint8_t>(kind);
      std::snprintf(e.text.data(), e.text.size(), "%s", text.c_str());
      sink->push(e);  // the loop thread has ended: this thread is the ring's only producer now
    }
  };
  hw.drive().disable();
  hw.deactivate_all();
  for (hal::HardwareComponent* c : hw.components()) {
    c->mark_error();
    c->recover();
  }
  const std::string failure = start(hw);
  const std::string n =
      std::to_string(s.restarts.size() + 1) + "/" + std::to_string(policy.max_restarts);
  if (!failure.empty()) {
    s.restart_failure = "safe stop at cycle " + std::to_string(r.stop_cycle) + ": " + r.cause +
                        " (a drive power cycle); restart " + n + " refused: " + failure;
    push_event(telemetry::EventKind::kFault, "restart " + n + " refused");
    hw.drive().disable();
    return false;
  }
  rig.restart(static_cast<double>(base) * rc.sample_time(), policy.ramp);
  s.restarts.push_back(r);
  push_event(telemetry::EventKind::kInfo,
             "drive power cycle: restart " + n + " at cycle " + std::to_string(base));
  return true;
}

}  // namespace

std::unique_ptr<RigController> make_rig_controller(const config::RunConfig& rc) {
  if (rc.rig == config::RigKind::kSrpar) {
    return std::make_unique<SrparController>(rc.srpar->platform, rc.controller.srpar);
  }
  return std::make_unique<RotaryJointController>(rc.rotary->joint, rc.controller.rotary);
}

std::string stop_text(const RunSummary& s) {
  std::string t(loop::to_string(s.first_stop_kind));
  if (s.first_stop_kind == loop::StopKind::kCompliant) {
    char b[96];
    if (s.compliant_timed_out) {
      std::snprintf(b, sizeof b, ", not at rest by its timeout: then the quick stop");
    } else if (s.stop_kind != loop::StopKind::kCompliant) {
      std::snprintf(b, sizeof b, ", turned into the %s by a later fault",
                    std::string(loop::to_string(s.stop_kind)).c_str());
    } else {
      std::snprintf(b, sizeof b, ": force released, at rest %.3f s after the stop began",
                    s.compliant_release_time);
    }
    t += b;
  }
  return t;
}

RunSummary run_session(const config::RunConfig& rc, hal::HardwareBackend& backend,
                       const RunHooks& hooks) {
  RunSummary s;
  s.rig = rc.rig;
  s.backend = rc.backend;
  s.controller = rc.controller_type();
  s.clock = rc.loop.clock;
  if (rc.rotary) s.link_inertia = rc.rotary->link_inertia;
  hal::HardwareBackend& hw = hooks.decorate_backend ? hooks.decorate_backend(backend) : backend;

  // Everything that allocates or may fail happens here, before anything moves.
  const std::unique_ptr<RigController> controller = make_rig_controller(rc);
  loop::SupervisorLimits limits = supervisor_limits(rc);
  fit_controlled_stop(limits, *controller);
  loop::Supervisor supervisor(limits);
  std::array<char, 32> hash{};
  std::snprintf(hash.data(), hash.size(), "%s", rc.config_hash.c_str());
  TelemetryRuntime telemetry(rc);
  loop::RigLoop rig(hw, *controller, supervisor, telemetry.sink(), hash, rc.sample_time());
  loop::RunMetrics metrics(rc.controller_type() != ControllerType::kOpenLoop, rc.sample_time());
  if (rc.srpar) {
    // A gain-row jump the patient's Markov chain does not have (Eq. 36) is counted as forbidden.
    std::array<std::array<bool, kNumOperationModes>, kNumOperationModes> allowed{};
    for (std::size_t i = 0; i < kNumOperationModes; ++i) {
      for (std::size_t j = 0; j < kNumOperationModes; ++j) {
        allowed[i][j] =
            i == j || rc.srpar->patient.transition_matrix(static_cast<Eigen::Index>(i),
                                                          static_cast<Eigen::Index>(j)) > 0.0;
      }
    }
    metrics.set_allowed_transitions(allowed);
  }
  rig.add_observer(metrics);
  for (loop::LoopObserver* o : hooks.observers) {
    if (!rig.add_observer(*o)) throw std::invalid_argument("run_session: too many observers");
  }
  const bool realtime = rc.loop.clock == config::ClockKind::kRealtime;
  loop::MonotonicClock monotonic;
  loop::SimulatedClock simulated;
  loop::LoopClock* const clock = hooks.clock ? hooks.clock
                                 : realtime  ? static_cast<loop::LoopClock*>(&monotonic)
                                             : static_cast<loop::LoopClock*>(&simulated);
  loop::ExecutorConfig ec;
  ec.period_ns = static_cast<std::int64_t>(std::llround(1e9 / rc.loop.rate_hz));
  ec.policy = rc.loop.overrun_policy;
  ec.fault_after = rc.loop.overrun_fault_after;
  // The supervisor's stop may take its timeout, plus a cycle to disable; a controlled
  // (compliant or braking) stop first its own timeout.
  const double compliant_time = limits.compliant.available ? limits.compliant.timeout : 0.0;
  const auto stop_cycles = static_cast<std::uint64_t>(std::llround(
                               (compliant_time + rc.supervisor.stop_timeout) * rc.loop.rate_hz)) +
                           2;
  ec.fault_grace = stop_cycles;
  loop::FixedRateExecutor executor(*clock, ec);
  rig.set_executor(&executor);
  const std::uint64_t cycles = rc.cycles();

  // The signals end the run in the safe stop from here on: the start-up moves the motor too
  // (homing), and may wait for seconds (boot-up, homing, the home check).
  const StopSignals signals;
  backend.set_stop_request(&g_stop_signal);
  if (&hw != &backend) hw.set_stop_request(&g_stop_signal);
  s.stop_reason = start(hw);
  // A signal after the start-up's last step: the loop's first cycle takes the safe stop.
  if (!s.stop_reason.empty() && g_stop_signal.load() != 0) {
    // Not a failure of the rig: the start-up was asked to stop, and did (homing in the drive's
    // quick stop to rest); nothing of the loop ran.
    s.signal = g_stop_signal.load();
    s.outcome = RunOutcome::kInterrupted;
    s.stop_reason = signal_text(s.signal) +
                    " received during the start-up: drive stopped and "
                    "disabled, the loop did not run (" +
                    s.stop_reason + ")";
    hw.drive().disable();
    hw.deactivate_all();
    s.backend_report = hw.report();
    return s;
  }
  if (!s.stop_reason.empty()) {
    s.outcome = RunOutcome::kStartFailed;
    hw.drive().disable();
    hw.deactivate_all();
    s.backend_report = hw.report();  // what start-up did before it failed (the drive's steps)
    return s;
  }

  SharedStatus shared;
  loop::FixedRateExecutor::Result result;
  bool realtime_refused = false;
  std::uint64_t base = 0;  // cycles of the segments before this one (restarts)
  const auto body = [&](const loop::CycleTiming& segment_timing) {
    loop::CycleTiming t = segment_timing;
    t.cycle += base;
    if (t.cycle >= cycles || g_stop_signal.load(std::memory_order_relaxed) != 0) {
      rig.request_stop();
    }
    if (t.overrun_fault) supervisor.report(loop::kFaultOverrun);
    rig.set_overruns(executor.overruns());
    const loop::CycleVerdict v = rig.cycle(t);
    const telemetry::CycleSample& cs = rig.last_sample();
    shared.cycle.store(t.cycle, std::memory_order_relaxed);
    shared.force_reference.store(cs.force_reference, std::memory_order_relaxed);
    shared.force.store(cs.spring_force, std::memory_order_relaxed);
    shared.angle.store(cs.ankle_angle, std::memory_order_relaxed);
    shared.mode.store(cs.mode, std::memory_order_relaxed);
    shared.running.store(supervisor.running(), std::memory_order_relaxed);
    return v;
  };
  const auto run_loop = [&] {
    if (realtime) {
      loop::RealtimeRequest req;
      req.priority = rc.loop.priority;
      req.cpu = rc.loop.cpu;
      req.lock_memory = rc.loop.lock_memory;
      const loop::RealtimeReport rep = loop::enter_realtime(req);
      s.realtime_problems = rep.problems;
      if (rc.loop.realtime_required && !rep.problems.empty()) {
        realtime_refused = true;
        shared.done = true;
        return;
      }
    }
    // Bounded: the duration, then the stop sequence with its own timeout.
    if (hooks.on_loop_enter) hooks.on_loop_enter();
    result = executor.run(cycles - std::min(base, cycles) + stop_cycles + 1, body);
    if (hooks.on_loop_exit) hooks.on_loop_exit();
    hw.loop_exited();
    shared.done = true;
  };
  telemetry.start();
  const auto t0 = WallClock::now();
  const config::EposPowerCycleRestartOptions& restart_policy = rc.epos.restart_after_power_cycle;
  std::uint64_t total_cycles = 0, total_overruns = 0, total_skipped = 0;
  for (;;) {
    shared.done = false;
    if (realtime) {
      std::thread loop_thread(run_loop);
      // Awake every 10 ms for the end of the loop thread (the drive is disarmed there, in the
      // loop thread: this wait only bounds when deactivation starts), every 200 ms for the
      // live status line.
      for (int tick = 1; !shared.done.load(); ++tick) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        if (hooks.on_live_status && tick % 20 == 0) {
          LiveStatus l;
          l.time = static_cast<double>(shared.cycle.load()) * rc.sample_time();
          l.force_reference = shared.force_reference.load();
          l.spring_force = shared.force.load();
          l.angle = shared.angle.load();
          l.mode = static_cast<OperationMode>(shared.mode.load());
          l.running = shared.running.load();
          hooks.on_live_status(l);
        }
      }
      loop_thread.join();
    } else {
      run_loop();
    }
    total_cycles += result.cycles;
    total_overruns += result.overruns;
    total_skipped += result.skipped;
    base += result.cycles;
    // A drive power cycle (its boot-up in the loop) ended this segment in a safe stop: restart,
    // outside the loop thread, if the run file asks for it (README, "Power cycle in a run").
    if (!power_cycle_restart(rc, hw, rig, supervisor, telemetry, restart_policy, base, cycles,
                             realtime_refused, s)) {
      break;
    }
  }
  s.wall_time = std::chrono::duration<double>(WallClock::now() - t0).count();
  telemetry.stop();
  // Whatever happened in the loop, the drive ends disabled.
  hw.drive().disable();
  hw.deactivate_all();
  s.backend_report = hw.report();

  s.cycles = total_cycles;
  s.simulated_time = static_cast<double>(s.cycles) * rc.sample_time();
  if (rc.rotary) {
    // The payloads the run reached (the controller schedules on the same time, cycle k T_s).
    s.link_inertia_at_end = s.link_inertia;
    for (const PayloadChange& c : rc.rotary->payload_changes) {
      if (c.time > s.simulated_time) break;
      s.payload_changes.push_back(c);
      s.link_inertia_at_end = c.link_inertia;
    }
  }
  s.overruns = total_overruns;
  s.skipped = total_skipped;
  s.wake_latency = executor.wake_latency().stats();
  s.compute = executor.compute_time().stats();
  s.telemetry_published = telemetry.published();
  s.telemetry_drops = telemetry.drops();
  s.figures = metrics.figures();
  s.fault_flags = supervisor.faults();
  s.fault_cycle = supervisor.fault_cycle();
  s.longest_stale_cycles = supervisor.longest_stale();
  s.stale_cycles_limit = rc.supervisor.stale_cycles;
  s.watchdog_peaks = supervisor.watchdog_peaks();
  s.watchdog_limits = supervisor.limits().watchdogs;
  const std::uint32_t first = supervisor.first_faults();
  s.supervisor = std::string(loop::fault_name(first));
  s.stop_kind = supervisor.stop_kind();
  s.first_stop_kind = supervisor.first_stop_kind();
  s.compliant_timed_out = supervisor.compliant_timed_out();
  s.compliant_release_time = supervisor.compliant_release_time();
  s.signal = g_stop_signal.load();
  if (realtime_refused) {
    s.outcome = RunOutcome::kRealtimeRefused;
    s.stop_reason = "real time required (loop.realtime.required) but not available";
  } else if (!s.restart_failure.empty()) {
    s.outcome = RunOutcome::kFault;
    s.stop_reason = s.restart_failure;
  } else if (first != loop::kStopRequested) {
    s.outcome = RunOutcome::kFault;
    s.stop_reason = "safe stop at cycle " + std::to_string(s.fault_cycle) + " (" + stop_text(s) +
                    "): " + s.supervisor;
    if (!supervisor.stopped()) s.stop_reason += " (stop timed out; drive disabled)";
    if (hw.power_cycled() && restart_policy.max_restarts > 0) {
      s.stop_reason += " (a drive power cycle; epos.restart_after_power_cycle.max_restarts = " +
                       std::to_string(restart_policy.max_restarts) + " used up)";
    }
  } else if (s.signal != 0 && supervisor.fault_cycle() < cycles) {
    s.outcome = RunOutcome::kInterrupted;
    s.stop_reason = signal_text(s.signal) + " received: safe stop completed (" + stop_text(s) + ")";
  } else {
    s.outcome = RunOutcome::kCompleted;
  }
  return s;
}

}  // namespace seactl::run
