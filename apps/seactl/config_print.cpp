// What a run file amounts to: the plausibility warnings of its load, and (check-config
// --print) every value the loaders took, with its unit and the file it came from.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "commands.h"
#include "seactl/config/config_trace.h"
#include "seactl/config/run_config.h"
#include "seactl/run/supervisor_limits.h"

namespace seactl::apps {

void print_config_warnings(const config::RunConfig& rc) {
  for (const config::ConfigWarning& w : rc.warnings) {
    std::fprintf(stderr, "seactl: warning: %s\n", w.message.c_str());
  }
}

void print_effective_configuration(const config::ConfigTrace& trace) {
  const std::vector<config::ConfigRead> reads = trace.reads();
  std::printf(
      "effective configuration: every value the run uses, in the order read, by file\n"
      "  (* not in the file: the loader's default)\n");
  std::vector<std::string> files;
  for (const config::ConfigRead& r : reads) {
    bool seen = false;
    for (const std::string& f : files) seen = seen || f == r.file;
    if (!seen) files.push_back(r.file);
  }
  std::size_t width = 0;
  for (const config::ConfigRead& r : reads) width = std::max(width, r.key.size());
  width = std::min<std::size_t>(width, 48);
  for (const std::string& f : files) {
    std::printf("  %s\n", f.c_str());
    for (const config::ConfigRead& r : reads) {
      if (r.file != f) continue;
      const std::string instead = trace.superseded(r.file, r.key);
      std::printf("  %s %-*s  %s%s%s%s%s%s\n", r.defaulted ? "*" : " ", static_cast<int>(width),
                  r.key.c_str(), r.value.c_str(), r.unit.empty() ? "" : " ", r.unit.c_str(),
                  instead.empty() ? "" : "  (not used: ", instead.c_str(),
                  instead.empty() ? "" : ")");
    }
  }
}

void print_supervisor_limits(const config::RunConfig& rc) {
  const loop::SupervisorLimits l = run::supervisor_limits(rc);
  const bool srpar = rc.rig == config::RigKind::kSrpar;
  const char* force = srpar ? "N" : "N m";
  const char* command = srpar ? "rad/s (motor velocity)" : "N m (motor torque)";
  const char* error = srpar ? "N" : "rad";
  std::printf(
      "the supervisor's limits, as the run derives them (URDF, drive, run file, "
      "prescription)\n");
  const auto row = [](const char* what, double v, const char* unit) {
    std::printf("    %-44s %.6g %s\n", what, v, unit);
  };
  row("angle lower (URDF)", l.angle_lower, "rad");
  row("angle upper (URDF)", l.angle_upper, "rad");
  row(srpar ? "motor speed |w_m|" : "motor speed |theta'|", l.motor_speed, "rad/s");
  row(srpar ? "spring force |F_s| (URDF effort / J)" : "spring torque |tau_s| (URDF effort)",
      l.spring_force, force);
  row("command", l.command, command);
  row("stale after", l.stale_cycles, "cycles");
  row("quick stop, then disable after", l.stop_timeout_cycles, "cycles");
  row("standstill below", l.standstill_velocity, "rad/s");
  const loop::WatchdogLimits& w = l.watchdogs;
  std::printf("    watchdogs: %s\n", w.stop ? "a trip is a safe stop" : "report only");
  row("  current RMS limit", w.current_rms_limit, "A");
  row("  current RMS window", w.current_window, "s");
  row("  I2t limit", w.i2t_limit, "of rated current squared");
  row("  oscillation cut-off", w.oscillation_cutoff, "Hz");
  row("  oscillation share", w.oscillation_share, "of the command's mean square");
  row("  oscillation floor", w.oscillation_floor, srpar ? "rad/s" : "N m");
  row("  oscillation window", w.oscillation_window, "s");
  row("  tracking bound", w.tracking_bound, error);
  row("  tracking time", w.tracking_time, "s");
  if (l.compliant.available && l.compliant.braking) {
    std::printf("    braking stop\n");
    row("  timeout (then the quick stop)", l.compliant.timeout, "s");
    row("  at rest below (link)", l.compliant.rest_velocity, "rad/s");
  } else if (l.compliant.available) {
    std::printf("    compliant stop\n");
    row("  force ramp", l.compliant.ramp_time, "s");
    row("  timeout (then the quick stop)", l.compliant.timeout, "s");
    row("  at rest below", l.compliant.rest_force, "N");
  } else {
    std::printf("    controlled stop: not available (every stop is the quick stop or disable)\n");
  }
  const loop::PrescriptionLimits& p = l.prescription;
  if (std::isfinite(p.angle_lower) || std::isfinite(p.spring_force)) {
    std::printf("    prescription\n");
    row("  range of motion lower", p.angle_lower, "rad");
    row("  range of motion upper", p.angle_upper, "rad");
    row("  spring force for the interaction torque", p.spring_force, "N");
    row("  ankle speed", p.ankle_speed, "rad/s");
  }
}

}  // namespace seactl::apps
