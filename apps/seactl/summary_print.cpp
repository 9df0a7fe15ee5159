#include "summary_print.h"

#include <cstdio>
#include <sstream>

#include "seactl/loop/supervisor.h"

namespace seactl::apps {
namespace {

std::string num(double v, const char* unit, int prec = 4) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g %s", prec, v, unit);
  return b;
}

std::string latency(const telemetry::LatencyStats& l) {
  char b[128];
  std::snprintf(b, sizeof b, "p50 %.1f  p99 %.1f  p99.9 %.1f  max %.1f us", l.p50 / 1e3,
                l.p99 / 1e3, l.p999 / 1e3, l.max / 1e3);
  return b;
}

std::string modes(const std::array<double, kNumOperationModes>& f) {
  char b[96];
  std::snprintf(b, sizeof b, "fixed %.1f %%, resistive %.1f %%, passive %.1f %%", 100 * f[0],
                100 * f[1], 100 * f[2]);
  return b;
}

std::string triple(const std::array<double, kNumOperationModes>& v, const char* unit) {
  char b[128];
  std::snprintf(b, sizeof b, "fixed %.4g, resistive %.4g, passive %.4g %s", v[0], v[1], v[2], unit);
  return b;
}

std::string result_text(const run::RunSummary& s) {
  switch (s.outcome) {
    case run::RunOutcome::kCompleted:
      return "completed";
    case run::RunOutcome::kInterrupted:
      return "interrupted (" + s.stop_reason + ")";
    default:
      return "stopped: " + s.stop_reason;
  }
}

}  // namespace

std::string summary_text(const run::RunSummary& s) {
  std::ostringstream os;
  const bool srpar = s.rig == config::RigKind::kSrpar;
  const bool closed = s.controller != ControllerType::kOpenLoop;
  const loop::RunFigures& f = s.figures;
  // Whole values, however long (a start-up failure names the object, the file and the abort).
  const auto row = [&](const char* label, const std::string& value) {
    char pad[64];
    std::snprintf(pad, sizeof pad, "  %-36s ", label);
    os << pad << value << "\n";
  };
  os << "seactl run: " << to_string(s.rig) << " on the " << to_string(s.backend) << " backend, "
     << to_string(s.controller) << " controller\n";
  row("cycles", std::to_string(s.cycles));
  row("simulated time", num(s.simulated_time, "s"));
  row("wall time", num(s.wall_time, "s"));
  if (s.wall_time > 0.0) row("faster than real time", num(s.simulated_time / s.wall_time, "x"));
  row("clock", std::string(to_string(s.clock)));
  row("overruns (skipped)", std::to_string(s.overruns) + " (" + std::to_string(s.skipped) + ")");
  row("wake-up latency", latency(s.wake_latency));
  row("compute time", latency(s.compute));
  row("supervisor", s.supervisor);
  if (s.first_stop_kind != loop::StopKind::kNone) row("stop", run::stop_text(s));
  row("longest sensor wait", std::to_string(s.longest_stale_cycles) + " cycles (stale beyond " +
                                 std::to_string(s.stale_cycles_limit) + ")");
  {
    // How close the run came to each watchdog's stop (peak / limit).
    const loop::WatchdogPeaks& p = s.watchdog_peaks;
    const loop::WatchdogLimits& l = s.watchdog_limits;
    char b[256];
    std::snprintf(b, sizeof b, "current RMS %.2f of %.2f A, I2t %.3f of %.2f", p.current_rms,
                  l.current_rms_limit, p.i2t_load, l.i2t_limit);
    row(l.stop ? "watchdogs (peak of limit)" : "watchdogs (report only)", b);
    std::snprintf(b, sizeof b,
                  "command above %.0f Hz %.1f %% of %.0f %% for %.3f of %.2f s (RMS %.3g, floor "
                  "%.3g %s)",
                  l.oscillation_cutoff, 100.0 * p.oscillation_share, 100.0 * l.oscillation_share,
                  p.oscillation_over_time, l.oscillation_window, p.oscillation_rms,
                  l.oscillation_floor, srpar ? "rad/s" : "N m");
    row("", b);
    if (l.tracking_bound > 0.0) {
      std::snprintf(b, sizeof b, "tracking error max %.3g %s, beyond %.3g for %.3f of %.2f s",
                    p.tracking_error, srpar ? "N" : "rad", l.tracking_bound, p.tracking_over_time,
                    l.tracking_time);
      row("", b);
    }
    if (!l.stop && p.tripped != 0) {
      row("", "would have stopped the run at cycle " + std::to_string(p.first_trip_cycle) + ": " +
                  std::string(loop::fault_name(p.tripped)) +
                  " (supervisor.watchdogs.action: report, the paper's idealized drive)");
    }
  }
  row("telemetry published (dropped)",
      std::to_string(s.telemetry_published) + " (" + std::to_string(s.telemetry_drops) + ")");
  if (!s.backend_report.empty()) os << "  backend\n" << s.backend_report;
  for (std::size_t i = 0; i < s.restarts.size(); ++i) {
    const run::RestartRecord& r = s.restarts[i];
    row(i == 0 ? "restarts after a drive power cycle" : "",
        "safe stop at cycle " + std::to_string(r.stop_cycle) + " (" + r.cause +
            "), resumed at cycle " + std::to_string(r.resume_cycle));
  }
  os << "  measured\n";
  row("command limited by the drive", std::to_string(f.drive_limited_cycles) + " cycles");
  row("command change RMS (sample to sample)", num(f.command_change_rms, srpar ? "rad/s" : "N m"));
  row("command power above 50 Hz", num(100.0 * f.command_power_above_50hz, "%", 3));
  if (srpar) {
    row("motor current RMS / peak (drive)",
        num(f.rms_drive_current, "A / ") + num(f.max_abs_drive_current, "A"));
    row("max |command| (motor velocity)", num(f.max_abs_command, "rad/s"));
    row("max |motor velocity|", num(f.max_abs_motor_velocity, "rad/s"));
    row("max |spring force|", num(f.max_abs_spring_force, "N"));
    if (closed) {
      row("force tracking RMS error", num(f.force_tracking_rms_error, "N"));
      row("force law at M_u", std::to_string(f.law_limited_cycles) + " cycles");
      row("controller mode changes", std::to_string(f.controller_mode_changes) + " (" +
                                         std::to_string(f.forbidden_mode_changes) +
                                         " forbidden by Eq. 36)");
      row("controller modes", modes(f.controller_mode_fraction));
      row("ankle K_h-hat per mode (confident)", triple(f.mean_ankle_stiffness, "N m/rad"));
      row("ankle C_h-hat per mode (confident)", triple(f.mean_ankle_damping, "N m s/rad"));
      row("ankle K_h-hat / C_h-hat at the end",
          num(f.final_ankle_stiffness, "N m/rad (+- ") +
              num(f.final_ankle_stiffness_uncertainty, "N m/rad) / ") +
              num(f.final_ankle_damping, "N m s/rad"));
      row("ankle moving / locked / unexcited",
          num(100.0 * f.ankle_excitation_fraction[1], "% / ", 3) +
              num(100.0 * f.ankle_excitation_fraction[2], "% / ", 3) +
              num(100.0 * f.ankle_excitation_fraction[0], "%", 3));
      row("impedance estimate confident", num(100.0 * f.impedance_confident_fraction, "%", 3));
      row("patient torque tau_h-hat RMS / max",
          num(f.patient_torque_rms, "N m / ") + num(f.max_abs_patient_torque, "N m"));
    }
  } else {
    std::string jl = num(s.link_inertia, "kg m^2") + " at the start";
    for (const PayloadChange& c : s.payload_changes) {
      jl += ", " + num(c.link_inertia, "kg m^2") + " from " + num(c.time, "s");
    }
    row("link inertia J_l", jl + ", " + num(s.link_inertia_at_end, "kg m^2") + " at the end");
    row("max |command| (motor torque)", num(f.max_abs_command, "N m"));
    row("max |spring torque|", num(f.max_abs_spring_force, "N m"));
    row("max |motor velocity|", num(f.max_abs_motor_velocity, "rad/s"));
    if (closed) {
      row("PI at the torque limit", std::to_string(f.law_limited_cycles) + " cycles");
      row("spring torque vs J_l q_d'' RMS", num(f.force_tracking_rms_error, "N m"));
    }
  }
  if (f.has_ground_truth) {
    os << "  ground truth (simulator)\n";
    if (srpar) {
      row("max |motor current|", num(f.max_abs_current, "A"));
      row("current limited", std::to_string(f.current_limited_cycles) + " cycles, " +
                                 num(100.0 * f.current_limited_time, "% of the time", 3));
      row("I2t peak (1 = fold-back)", num(f.max_i2t_load, ""));
      row("max |spring force|", num(f.true_max_abs_spring_force, "N"));
      row("force estimate RMS error", num(f.force_estimate_rms_error, "N"));
      if (closed) {
        row("detector agrees with the patient", num(100.0 * f.detector_agreement, "%"));
        row("switches detected (missed)",
            std::to_string(f.detected_switches) + " (" + std::to_string(f.missed_switches) + ")");
        row("detection delay mean / max",
            num(1e3 * f.mean_detection_delay, "ms / ") + num(1e3 * f.max_detection_delay, "ms"));
        row("K_h-hat error 1 s after a switch",
            num(100.0 * f.stiffness_error_1s_mean, "% mean, ", 3) +
                num(100.0 * f.stiffness_error_1s_max, "% max (", 3) +
                std::to_string(f.stiffness_checks_within_15_percent) + " of " +
                std::to_string(f.stiffness_checks) + " checks within 15 %)");
        row("K_h-hat confident at those checks",
            std::to_string(f.stiffness_checks_confident) + " (" +
                std::to_string(f.stiffness_checks_confident_off) + " of them off by > 15 %)");
        row("tau_h-hat RMS error (not fixed)",
            num(f.patient_torque_rms_error, "N m, |tau_h| max ") +
                num(f.max_abs_true_patient_torque, "N m"));
      }
      row("ankle angle range", num(f.angle_min, "") + "to " + num(f.angle_max, "rad"));
      row("patient modes", modes(f.patient_mode_fraction));
      row("patient mode changes", std::to_string(f.patient_mode_changes));
    } else {
      row("max |spring torque|", num(f.true_max_abs_spring_force, "N m"));
      row("link angle range", num(f.angle_min, "") + "to " + num(f.angle_max, "rad"));
      row("link encoder max error", num(f.angle_estimate_max_error, "rad"));
    }
  }
  row("result", result_text(s));
  return os.str();
}

void write_summary_json(JsonWriter& j, const run::RunSummary& s) {
  const loop::RunFigures& f = s.figures;
  const auto count = [](std::uint64_t v) { return static_cast<long long>(v); };
  j.key("rig").value(to_string(s.rig)).key("backend").value(to_string(s.backend));
  j.key("controller").value(to_string(s.controller));
  j.key("cycles").value(count(s.cycles));
  j.key("simulated_time_s").value(s.simulated_time).key("wall_time_s").value(s.wall_time);
  j.key("clock").value(to_string(s.clock));
  j.key("overruns").value(count(s.overruns)).key("skipped").value(count(s.skipped));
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
  j.key("stop").object();
  j.key("first").value(std::string(loop::to_string(s.first_stop_kind)));
  j.key("done").value(std::string(loop::to_string(s.stop_kind)));
  j.key("compliant_timed_out").value(s.compliant_timed_out);
  j.key("compliant_release_time_s").value(s.compliant_release_time);
  j.end_object();
  j.key("longest_stale_cycles").value(static_cast<long long>(s.longest_stale_cycles));
  j.key("stale_cycles_limit").value(static_cast<long long>(s.stale_cycles_limit));
  j.key("fault_flags").value(static_cast<long long>(s.fault_flags));
  j.key("watchdogs").object();
  j.key("current_rms_peak").value(s.watchdog_peaks.current_rms);
  j.key("current_rms_limit").value(s.watchdog_limits.current_rms_limit);
  j.key("i2t_peak").value(s.watchdog_peaks.i2t_load);
  j.key("i2t_limit").value(s.watchdog_limits.i2t_limit);
  j.key("oscillation_share_peak").value(s.watchdog_peaks.oscillation_share);
  j.key("oscillation_share_limit").value(s.watchdog_limits.oscillation_share);
  j.key("oscillation_rms_peak").value(s.watchdog_peaks.oscillation_rms);
  j.key("oscillation_over_time_peak").value(s.watchdog_peaks.oscillation_over_time);
  j.key("oscillation_window").value(s.watchdog_limits.oscillation_window);
  j.key("oscillation_floor").value(s.watchdog_limits.oscillation_floor);
  j.key("tracking_error_peak").value(s.watchdog_peaks.tracking_error);
  j.key("tracking_bound").value(s.watchdog_limits.tracking_bound);
  j.key("tracking_over_time_peak").value(s.watchdog_peaks.tracking_over_time);
  j.key("tracking_time").value(s.watchdog_limits.tracking_time);
  j.key("stop").value(s.watchdog_limits.stop);
  j.key("tripped").value(static_cast<long long>(s.watchdog_peaks.tripped));
  j.key("first_trip_cycle").value(static_cast<long long>(s.watchdog_peaks.first_trip_cycle));
  j.end_object();
  j.key("telemetry_published").value(count(s.telemetry_published));
  j.key("telemetry_drops").value(count(s.telemetry_drops));
  j.key("measured").object();
  j.key("max_abs_command").value(f.max_abs_command);
  j.key("command_limited_cycles").value(count(f.drive_limited_cycles));
  j.key("max_abs_motor_velocity_rad_s").value(f.max_abs_motor_velocity);
  j.key("max_abs_spring_force").value(f.max_abs_spring_force);
  j.key("rms_drive_current_a").value(f.rms_drive_current);
  j.key("max_abs_drive_current_a").value(f.max_abs_drive_current);
  j.key("command_change_rms").value(f.command_change_rms);
  j.key("command_power_above_50hz").value(f.command_power_above_50hz);
  if (s.controller != ControllerType::kOpenLoop) {
    j.key("force_tracking_rms_error_n").value(f.force_tracking_rms_error);
    j.key("force_law_limited_cycles").value(count(f.law_limited_cycles));
    j.key("controller_mode_changes").value(count(f.controller_mode_changes));
    if (s.rig == config::RigKind::kSrpar) {
      j.key("forbidden_mode_changes").value(count(f.forbidden_mode_changes));
      const auto per_mode = [&j](const char* name,
                                 const std::array<double, kNumOperationModes>& v) {
        j.key(name).object();
        j.key("fixed").value(v[0]).key("resistive").value(v[1]).key("passive").value(v[2]);
        j.end_object();
      };
      per_mode("mean_ankle_stiffness_n_m_rad", f.mean_ankle_stiffness);
      per_mode("mean_ankle_damping_n_m_s_rad", f.mean_ankle_damping);
      j.key("final_ankle_stiffness_n_m_rad").value(f.final_ankle_stiffness);
      j.key("final_ankle_stiffness_uncertainty_n_m_rad").value(f.final_ankle_stiffness_uncertainty);
      j.key("final_ankle_damping_n_m_s_rad").value(f.final_ankle_damping);
      j.key("ankle_excitation_fraction").object();
      j.key("none").value(f.ankle_excitation_fraction[0]);
      j.key("moving").value(f.ankle_excitation_fraction[1]);
      j.key("locked").value(f.ankle_excitation_fraction[2]).end_object();
      j.key("impedance_confident_fraction").value(f.impedance_confident_fraction);
      j.key("patient_torque_rms_n_m").value(f.patient_torque_rms);
      j.key("max_abs_patient_torque_n_m").value(f.max_abs_patient_torque);
    }
  }
  if (s.rig == config::RigKind::kRotaryJoint) {
    j.key("link_inertia_kg_m2").value(s.link_inertia);
    j.key("link_inertia_at_end_kg_m2").value(s.link_inertia_at_end);
    j.key("payload_changes").array();
    for (const PayloadChange& c : s.payload_changes) {
      j.object()
          .key("time_s")
          .value(c.time)
          .key("link_inertia_kg_m2")
          .value(c.link_inertia)
          .end_object();
    }
    j.end_array();
  }
  j.end_object();
  if (f.has_ground_truth) {
    j.key("ground_truth").object();
    j.key("max_abs_current_a").value(f.max_abs_current);
    j.key("current_limited_cycles").value(count(f.current_limited_cycles));
    j.key("current_limited_time").value(f.current_limited_time);
    j.key("max_i2t_load").value(f.max_i2t_load);
    j.key("max_abs_spring_force").value(f.true_max_abs_spring_force);
    j.key("force_estimate_rms_error").value(f.force_estimate_rms_error);
    j.key("angle_estimate_max_error_rad").value(f.angle_estimate_max_error);
    j.key("angle_min_rad").value(f.angle_min).key("angle_max_rad").value(f.angle_max);
    if (s.rig == config::RigKind::kSrpar) {
      if (s.controller != ControllerType::kOpenLoop) {
        j.key("detector_agreement").value(f.detector_agreement);
        j.key("detected_switches").value(count(f.detected_switches));
        j.key("missed_switches").value(count(f.missed_switches));
        j.key("mean_detection_delay_s").value(f.mean_detection_delay);
        j.key("max_detection_delay_s").value(f.max_detection_delay);
        j.key("stiffness_error_1s_mean").value(f.stiffness_error_1s_mean);
        j.key("stiffness_error_1s_max").value(f.stiffness_error_1s_max);
        j.key("stiffness_checks").value(count(f.stiffness_checks));
        j.key("stiffness_checks_within_15_percent")
            .value(count(f.stiffness_checks_within_15_percent));
        j.key("stiffness_checks_confident").value(count(f.stiffness_checks_confident));
        j.key("stiffness_checks_confident_off").value(count(f.stiffness_checks_confident_off));
        j.key("patient_torque_rms_error_n_m").value(f.patient_torque_rms_error);
        j.key("max_abs_true_patient_torque_n_m").value(f.max_abs_true_patient_torque);
      }
      j.key("patient_mode_fraction").object();
      j.key("fixed").value(f.patient_mode_fraction[0]);
      j.key("resistive").value(f.patient_mode_fraction[1]);
      j.key("passive").value(f.patient_mode_fraction[2]).end_object();
      j.key("patient_mode_changes").value(count(f.patient_mode_changes));
    }
    j.end_object();
  }
  j.key("outcome").value(to_string(s.outcome));
  j.key("interrupted").value(s.outcome == run::RunOutcome::kInterrupted);
  j.key("completed").value(s.ok());
  j.key("stop_reason").value(s.stop_reason);
  j.key("backend_report").value(s.backend_report);
  j.key("restarts").array();
  for (const run::RestartRecord& r : s.restarts) {
    j.object();
    j.key("stop_cycle").value(static_cast<long long>(r.stop_cycle));
    j.key("resume_cycle").value(static_cast<long long>(r.resume_cycle));
    j.key("cause").value(r.cause);
    j.end_object();
  }
  j.end_array();
}

}  // namespace seactl::apps
