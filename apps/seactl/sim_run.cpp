#include "sim_run.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <sstream>
#include <thread>

#include "json_writer.h"
#include "seactl/control/srpar_controller.h"
#include "seactl/hal/sim/rotary_sim_backend.h"
#include "seactl/hal/sim/srpar_sim_backend.h"
#include "seactl/loop/fixed_rate_executor.h"
#include "seactl/loop/rig_limits.h"
#include "seactl/loop/srpar_rig_loop.h"
#include "telemetry_runtime.h"

namespace seactl::apps {
namespace {

using Clock = std::chrono::steady_clock;

bool start(hal::HardwareBackend& hw, RunSummary& s) {
  if (hw.configure_all() != hal::HalStatus::kOk || hw.activate_all() != hal::HalStatus::kOk ||
      hw.drive().enable() != hal::HalStatus::kOk) {
    s.stop_reason = "the HAL backend did not start";
    return false;
  }
  return true;
}

void stop(hal::HardwareBackend& hw) {
  hw.drive().disable();
  hw.deactivate_all();
}

std::atomic<bool> g_stop_requested{false};

extern "C" void on_stop_signal(int) { g_stop_requested.store(true); }

/// What the loop thread shares with the terminal: written with relaxed stores each cycle.
struct LiveStatus {
  std::atomic<std::uint64_t> cycle{0};
  std::atomic<double> force_reference{0.0}, force{0.0}, angle{0.0};
  std::atomic<int> mode{0}, state{0};
  std::atomic<bool> done{false};
};

bool run_srpar(const config::RunConfig& rc, RunSummary& s) {
  hal::sim::SrparSimBackend hw(*rc.srpar, rc.sim);
  SrparController controller(*rc.srpar, rc.controller);
  loop::Supervisor supervisor(loop::srpar_supervisor_limits(rc));
  std::array<char, 32> hash{};
  std::snprintf(hash.data(), hash.size(), "%s", rc.config_hash.c_str());
  TelemetryRuntime telemetry(rc);
  loop::SrparRigLoop rig(hw, controller, supervisor, telemetry.sink(), hash);
  if (!start(hw, s)) return false;

  const bool realtime = rc.loop.clock == "realtime";
  loop::MonotonicClock monotonic;
  loop::SimulatedClock simulated;
  loop::LoopClock* const clock = realtime ? static_cast<loop::LoopClock*>(&monotonic)
                                          : static_cast<loop::LoopClock*>(&simulated);
  loop::ExecutorConfig ec;
  ec.period_ns = static_cast<std::int64_t>(std::llround(1e9 / rc.loop.rate_hz));
  ec.policy = rc.loop.overrun_policy == "skip"    ? loop::OverrunPolicy::kSkip
              : rc.loop.overrun_policy == "fault" ? loop::OverrunPolicy::kFault
                                                  : loop::OverrunPolicy::kCatchUp;
  ec.fault_after = rc.loop.overrun_fault_after;
  loop::FixedRateExecutor executor(*clock, ec);
  rig.set_executor(&executor);

  const auto cycles = static_cast<std::uint64_t>(std::llround(rc.loop.duration * rc.loop.rate_hz));
  const bool closed_loop = rc.controller.type != "open_loop";
  std::array<std::uint64_t, 3> mode_samples{};
  OperationMode last_mode = hw.mode();
  double sq_err = 0.0, sq_track = 0.0;
  std::uint64_t detector_agrees = 0, measured = 0;
  s.ankle_angle_min = s.ankle_angle_max = hw.plant().ankle_angle();
  LiveStatus live;
  loop::FixedRateExecutor::Result result;
  std::string realtime_problems;
  bool realtime_refused = false;

  g_stop_requested = false;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  telemetry.start();
  const auto t0 = Clock::now();
  const auto body = [&](const loop::CycleTiming& t) {
    if (g_stop_requested.load(std::memory_order_relaxed) || t.cycle >= cycles) {
      rig.request_stop();
    }
    rig.set_overruns(result.overruns);
    const loop::CycleVerdict v = rig.cycle(t);
    const SrparControlOutput& o = controller.output();
    if (supervisor.running()) {
      const double truth = hw.plant().spring_force();
      sq_err += (o.estimate.spring_force - truth) * (o.estimate.spring_force - truth);
      if (closed_loop) {
        const double e = o.force_reference - o.estimate.spring_force;
        sq_track += e * e;
        detector_agrees += o.mode == hw.mode() ? 1 : 0;
        s.force_limited_cycles += o.command_limited ? 1 : 0;
      }
      ++measured;
    }
    const telemetry::CycleSample& cs = rig.last_sample();
    s.max_abs_command = std::max(s.max_abs_command, std::abs(cs.command));
    s.current_limited_cycles += hw.plant().current_limited() ? 1 : 0;
    s.max_abs_spring_force = std::max(s.max_abs_spring_force, std::abs(hw.plant().spring_force()));
    s.max_abs_motor_velocity =
        std::max(s.max_abs_motor_velocity, std::abs(hw.plant().motor_velocity()));
    s.max_abs_current = std::max(s.max_abs_current, std::abs(hw.plant().current()));
    s.ankle_angle_min = std::min(s.ankle_angle_min, hw.plant().ankle_angle());
    s.ankle_angle_max = std::max(s.ankle_angle_max, hw.plant().ankle_angle());
    ++mode_samples[mode_index(hw.mode())];
    if (hw.mode() != last_mode) ++s.mode_changes;
    last_mode = hw.mode();
    live.cycle.store(t.cycle, std::memory_order_relaxed);
    live.force_reference.store(cs.force_reference, std::memory_order_relaxed);
    live.force.store(cs.spring_force, std::memory_order_relaxed);
    live.angle.store(cs.ankle_angle, std::memory_order_relaxed);
    live.mode.store(cs.mode, std::memory_order_relaxed);
    live.state.store(cs.supervisor_state, std::memory_order_relaxed);
    return v;
  };
  const auto run_loop = [&] {
    if (realtime) {
      loop::RealtimeRequest req;
      req.priority = rc.loop.priority;
      req.cpu = rc.loop.cpu;
      req.lock_memory = rc.loop.lock_memory;
      const loop::RealtimeReport rep = loop::enter_realtime(req);
      realtime_problems = rep.problems;
      if (rc.loop.realtime_required && !rep.problems.empty()) {
        realtime_refused = true;
        live.done = true;
        return;
      }
    }
    // Generous bound: the stop sequence after the last cycle has its own timeout.
    result = executor.run(cycles + 10 * static_cast<std::uint64_t>(rc.loop.rate_hz), body);
    if (result.overrun_fault) supervisor.report(loop::kFaultOverrun);
    live.done = true;
  };
  if (realtime) {
    std::thread loop_thread(run_loop);
    const bool tty = isatty(STDERR_FILENO) == 1;
    while (!live.done.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      if (tty) {
        std::fprintf(stderr,
                     "\r  t %7.2f s  F_d %7.1f N  F_s %7.1f N  phi_l %+.3f rad  mode %-9s  %s ",
                     static_cast<double>(live.cycle.load()) / rc.loop.rate_hz,
                     live.force_reference.load(), live.force.load(), live.angle.load(),
                     std::string(mode_name(static_cast<OperationMode>(live.mode.load()))).c_str(),
                     live.state.load() == 1 ? "running" : "stopping");
      }
    }
    loop_thread.join();
    if (tty) std::fprintf(stderr, "\n");
  } else {
    run_loop();
  }
  s.wall_time = std::chrono::duration<double>(Clock::now() - t0).count();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  telemetry.stop();
  if (!realtime_problems.empty()) {
    std::fprintf(stderr, "seactl: real-time set-up incomplete%s:\n%s",
                 realtime_refused ? " (required by loop.realtime.required: not running)"
                                  : ", running anyway",
                 realtime_problems.c_str());
  }
  stop(hw);
  s.cycles = result.cycles;
  s.overruns = result.overruns;
  s.skipped = result.skipped;
  s.clock = rc.loop.clock;
  s.wake_latency = executor.wake_latency().stats();
  s.compute = executor.compute_time().stats();
  s.telemetry_published = telemetry.published();
  s.telemetry_drops = telemetry.drops();
  s.simulated_time = static_cast<double>(s.cycles) / rc.loop.rate_hz;
  if (measured > 0) {
    s.force_estimate_rms_error = std::sqrt(sq_err / static_cast<double>(measured));
    if (closed_loop) {
      s.force_tracking_rms_error = std::sqrt(sq_track / static_cast<double>(measured));
      s.detector_agreement = static_cast<double>(detector_agrees) / static_cast<double>(measured);
    }
  }
  if (s.cycles > 0) {
    for (std::size_t i = 0; i < 3; ++i) {
      s.mode_fraction[i] = static_cast<double>(mode_samples[i]) / static_cast<double>(s.cycles);
    }
  }
  const std::uint32_t f = supervisor.first_faults();
  s.supervisor = std::string(loop::fault_name(f));
  if (realtime_refused) {
    s.stop_reason = "real time required but not available";
  } else if (f != loop::kStopRequested) {
    s.stop_reason = "safe stop at cycle " + std::to_string(supervisor.fault_cycle()) + ": " +
                    std::string(loop::fault_name(f));
  } else if (g_stop_requested.load()) {
    s.stop_reason = "";
    s.interrupted = true;
  }
  return s.stop_reason.empty();
}

bool run_rotary(const config::RunConfig& rc, RunSummary& s) {
  hal::sim::RotarySimBackend hw(*rc.rotary, rc.sim);
  s.link_inertia = rc.rotary->link_inertia;
  if (!start(hw, s)) return false;
  const auto cycles = static_cast<std::uint64_t>(std::llround(rc.loop.duration * rc.loop.rate_hz));
  const double ts = rc.sample_time();
  const auto t0 = Clock::now();
  for (std::uint64_t k = 0; k < cycles; ++k) {
    hal::EncoderSample link;
    if (hw.link_encoder()->read(link) != hal::HalStatus::kOk) {
      ++s.hal_errors;
      s.stop_reason = "link encoder read failed";
      break;
    }
    s.link_angle_estimate_max_error =
        std::max(s.link_angle_estimate_max_error, std::abs(link.angle - hw.plant().link_angle()));
    const double command = rc.controller.command.value_at(static_cast<double>(k) * ts);
    if (hw.drive().write({command}) != hal::HalStatus::kOk) {
      ++s.hal_errors;
      s.stop_reason = "the drive rejected a command";
      break;
    }
    hw.sync();
    hal::DriveStatus after;
    hw.drive().read(after);
    s.command_limited_cycles += after.command_limited ? 1 : 0;
    s.max_abs_command = std::max(s.max_abs_command, std::abs(command));
    s.link_angle_min = std::min(s.link_angle_min, hw.plant().link_angle());
    s.link_angle_max = std::max(s.link_angle_max, hw.plant().link_angle());
    s.max_abs_spring_torque =
        std::max(s.max_abs_spring_torque, std::abs(hw.plant().spring_torque()));
    ++s.cycles;
  }
  s.wall_time = std::chrono::duration<double>(Clock::now() - t0).count();
  stop(hw);
  s.simulated_time = static_cast<double>(s.cycles) * ts;
  return s.stop_reason.empty();
}

}  // namespace

bool run_simulation(const config::RunConfig& rc, RunSummary& s) {
  s.backend = rc.backend;
  s.controller = rc.controller.type;
  if (rc.srpar) {
    s.rig = "srpar";
    return run_srpar(rc, s);
  }
  s.rig = "fourbythree_joint";
  return run_rotary(rc, s);
}

std::string summary_text(const RunSummary& s) {
  std::ostringstream os;
  char line[160];
  const auto row = [&](const char* label, const std::string& value) {
    std::snprintf(line, sizeof line, "  %-34s %s\n", label, value.c_str());
    os << line;
  };
  const auto num = [](double v, const char* unit, int prec = 4) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*g %s", prec, v, unit);
    return std::string(b);
  };
  os << "seactl run: " << s.rig << " on the " << s.backend << " backend, " << s.controller
     << " controller\n";
  row("cycles", std::to_string(s.cycles));
  row("simulated time", num(s.simulated_time, "s"));
  row("wall time", num(s.wall_time, "s"));
  if (s.wall_time > 0.0) row("faster than real time", num(s.simulated_time / s.wall_time, "x"));
  if (!s.clock.empty()) {
    row("clock", s.clock);
    row("overruns (skipped)", std::to_string(s.overruns) + " (" + std::to_string(s.skipped) + ")");
    char b[128];
    std::snprintf(b, sizeof b, "p50 %.1f  p99 %.1f  p99.9 %.1f  max %.1f us",
                  s.wake_latency.p50 / 1e3, s.wake_latency.p99 / 1e3, s.wake_latency.p999 / 1e3,
                  s.wake_latency.max / 1e3);
    row("wake-up latency", b);
    std::snprintf(b, sizeof b, "p50 %.1f  p99 %.1f  p99.9 %.1f  max %.1f us", s.compute.p50 / 1e3,
                  s.compute.p99 / 1e3, s.compute.p999 / 1e3, s.compute.max / 1e3);
    row("compute time", b);
    row("supervisor", s.supervisor);
    row("telemetry published (dropped)",
        std::to_string(s.telemetry_published) + " (" + std::to_string(s.telemetry_drops) + ")");
  }
  row("command limited by the drive", std::to_string(s.command_limited_cycles) + " cycles");
  row("HAL errors", std::to_string(s.hal_errors));
  if (s.rig == "srpar") {
    row("max |command| (motor velocity)", num(s.max_abs_command, "rad/s"));
    row("max |motor velocity|", num(s.max_abs_motor_velocity, "rad/s"));
    row("max |motor current|", num(s.max_abs_current, "A"));
    row("current limited", std::to_string(s.current_limited_cycles) + " cycles");
    row("max |spring force|", num(s.max_abs_spring_force, "N"));
    row("force estimate RMS error", num(s.force_estimate_rms_error, "N"));
    if (s.controller != "open_loop") {
      row("force tracking RMS error", num(s.force_tracking_rms_error, "N"));
      row("force law at M_u", std::to_string(s.force_limited_cycles) + " cycles");
      row("detector agrees with the patient", num(100.0 * s.detector_agreement, "%"));
    }
    row("ankle angle range", num(s.ankle_angle_min, "") + "to " + num(s.ankle_angle_max, "rad"));
    char b[96];
    std::snprintf(b, sizeof b, "fixed %.1f %%, resistive %.1f %%, passive %.1f %%",
                  100 * s.mode_fraction[0], 100 * s.mode_fraction[1], 100 * s.mode_fraction[2]);
    row("operation modes", b);
    row("mode changes", std::to_string(s.mode_changes));
  } else {
    row("link inertia J_l", num(s.link_inertia, "kg m^2"));
    row("max |command| (motor torque)", num(s.max_abs_command, "N m"));
    row("max |spring torque|", num(s.max_abs_spring_torque, "N m"));
    row("link angle range", num(s.link_angle_min, "") + "to " + num(s.link_angle_max, "rad"));
    row("link encoder max error", num(s.link_angle_estimate_max_error, "rad"));
  }
  row("result", !s.stop_reason.empty() ? "stopped: " + s.stop_reason
                : s.interrupted        ? "interrupted by a signal, safe stop completed"
                                       : "completed");
  return os.str();
}

std::string summary_json(const RunSummary& s) {
  JsonWriter j;
  j.begin();
  j.key("rig").value(s.rig).key("backend").value(s.backend).key("controller").value(s.controller);
  j.key("cycles").value(static_cast<long long>(s.cycles));
  j.key("simulated_time_s").value(s.simulated_time).key("wall_time_s").value(s.wall_time);
  j.key("command_limited_cycles").value(static_cast<long long>(s.command_limited_cycles));
  j.key("hal_errors").value(static_cast<long long>(s.hal_errors));
  j.key("max_abs_command").value(s.max_abs_command);
  if (!s.clock.empty()) {
    j.key("clock").value(s.clock);
    j.key("overruns").value(static_cast<long long>(s.overruns));
    j.key("skipped").value(static_cast<long long>(s.skipped));
    for (const auto& [name, st] :
         {std::pair{"wake_latency_ns", s.wake_latency}, std::pair{"compute_ns", s.compute}}) {
      j.key(name).object();
      j.key("p50").value(static_cast<long long>(st.p50));
      j.key("p99").value(static_cast<long long>(st.p99));
      j.key("p999").value(static_cast<long long>(st.p999));
      j.key("max").value(static_cast<long long>(st.max));
      j.end_object();
    }
    j.key("supervisor").value(s.supervisor);
    j.key("telemetry_published").value(static_cast<long long>(s.telemetry_published));
    j.key("telemetry_drops").value(static_cast<long long>(s.telemetry_drops));
    j.key("interrupted").value(s.interrupted);
  }
  if (s.rig == "srpar") {
    j.key("max_abs_motor_velocity_rad_s").value(s.max_abs_motor_velocity);
    j.key("max_abs_current_a").value(s.max_abs_current);
    j.key("current_limited_cycles").value(static_cast<long long>(s.current_limited_cycles));
    j.key("max_abs_spring_force_n").value(s.max_abs_spring_force);
    j.key("force_estimate_rms_error_n").value(s.force_estimate_rms_error);
    if (s.controller != "open_loop") {
      j.key("force_tracking_rms_error_n").value(s.force_tracking_rms_error);
      j.key("force_law_limited_cycles").value(static_cast<long long>(s.force_limited_cycles));
      j.key("detector_agreement").value(s.detector_agreement);
    }
    j.key("ankle_angle_min_rad").value(s.ankle_angle_min);
    j.key("ankle_angle_max_rad").value(s.ankle_angle_max);
    j.key("mode_fraction").object();
    j.key("fixed").value(s.mode_fraction[0]).key("resistive").value(s.mode_fraction[1]);
    j.key("passive").value(s.mode_fraction[2]).end_object();
    j.key("mode_changes").value(static_cast<long long>(s.mode_changes));
  } else {
    j.key("link_inertia_kg_m2").value(s.link_inertia);
    j.key("max_abs_spring_torque_nm").value(s.max_abs_spring_torque);
    j.key("link_angle_min_rad").value(s.link_angle_min);
    j.key("link_angle_max_rad").value(s.link_angle_max);
    j.key("link_encoder_max_error_rad").value(s.link_angle_estimate_max_error);
  }
  j.key("completed").value(s.stop_reason.empty());
  j.key("stop_reason").value(s.stop_reason);
  j.end();
  return j.str();
}

}  // namespace seactl::apps
