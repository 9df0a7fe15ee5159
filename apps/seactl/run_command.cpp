// seactl run / check-config: load a run file, run its rig through the run session, print.
#include <stdio_ext.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>

#include "commands.h"
#include "json_writer.h"
#include "seactl/config/config_trace.h"
#include "seactl/config/run_config.h"
#include "seactl/hal/backends.h"
#include "summary_print.h"

namespace seactl::apps {

int run_or_check(const Args& args) {
  if (!expect_options(args, {})) return kExitBadInput;
  if (args.config.empty()) return bad_input("'" + args.words[0] + "' needs --config FILE");
  config::RunConfig rc;
  // Records only while it lives: check-config --print reads it; nothing else needs it.
  std::optional<config::ConfigTrace> trace;
  if (args.print) trace.emplace();
  try {
    rc = config::load_run_config(args.config);
  } catch (const config::ConfigError& e) {
    return report_config_error(e, e.file(), e.key_path(), args.json);
  }
  print_config_warnings(rc);
  if (args.words[0] == "check-config") {
    // The backend's own offline check: for an EPOS, every object the master will send against
    // the drive's device description, before anything is sent.
    std::string checked;
    const std::string refused = hal::check_backend(rc, &checked);
    if (!refused.empty()) {
      const std::string file =
          rc.epos.device_description.empty() ? args.config : rc.epos.device_description;
      return report_config_error(std::runtime_error(args.config + ": epos: " + refused), file,
                                 "epos", args.json);
    }
    if (args.json) {
      JsonWriter j;
      j.begin().key("ok").value(true).key("config").value(args.config);
      if (!checked.empty()) j.key("checked").value(checked);
      // Every file the run reads (what a telemetry log may not be).
      j.key("inputs").array();
      for (const auto& f : rc.input_files) j.value(f.lexically_normal().string());
      j.end_array();
      j.key("warnings").array();
      for (const auto& w : rc.warnings) j.value(w.message);
      j.end_array();
      if (args.print) {
        j.key("values").array();
        for (const config::ConfigRead& r : trace->reads()) {
          j.object().key("file").value(r.file).key("key").value(r.key).key("value").value(r.value);
          j.key("unit").value(r.unit).key("default").value(r.defaulted);
          const std::string instead = trace->superseded(r.file, r.key);
          if (!instead.empty()) j.key("not_used").value(instead);
          j.end_object();
        }
        j.end_array();
      }
      j.end();
      std::printf("%s\n", j.str().c_str());
    } else {
      std::printf("%s: ok (%s rig, %s backend, %.0f Hz)\n", args.config.c_str(),
                  std::string(to_string(rc.rig)).c_str(),
                  std::string(to_string(rc.backend)).c_str(), rc.loop.rate_hz);
      if (!checked.empty()) std::printf("  checked: %s\n", checked.c_str());
      if (args.print) {
        print_effective_configuration(*trace);
        print_supervisor_limits(rc);
      }
    }
    return kExitOk;
  }
  run::RunHooks hooks;
  const bool tty = isatty(STDERR_FILENO) == 1;
  if (tty) {
    hooks.on_live_status = [](const run::LiveStatus& l) {
      std::fprintf(stderr, "\r  t %7.2f s  F_d %7.1f  F_s %7.1f  angle %+.3f rad  mode %-9s  %s ",
                   l.time, l.force_reference, l.spring_force, l.angle,
                   std::string(mode_name(l.mode)).c_str(), l.running ? "running" : "stopping");
    };
  }
  run::RunSummary summary;
  try {
    summary = hal::run_rig(rc, hooks);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "seactl: the run could not start: %s\n", e.what());
    return kExitFault;
  }
  if (tty && rc.loop.clock == config::ClockKind::kRealtime) std::fprintf(stderr, "\n");
  if (!summary.realtime_problems.empty()) {
    std::fprintf(stderr, "seactl: real-time set-up incomplete%s:\n%s",
                 summary.outcome == run::RunOutcome::kRealtimeRefused
                     ? " (required by loop.realtime.required: not running)"
                     : ", running anyway",
                 summary.realtime_problems.c_str());
  }
  // A run that did not complete says why on stderr too, whole: the summary on stdout may be
  // going to a file or a pipe nobody reads.
  if (!summary.ok() && !summary.stop_reason.empty()) {
    std::fprintf(stderr, "seactl: %s\n", summary.stop_reason.c_str());
  }
  std::string report;
  if (args.json) {
    JsonWriter j;
    j.begin();
    write_summary_json(j, summary);
    j.end();
    report = j.str() + "\n";
  } else {
    report = summary_text(summary);
  }
  std::fputs(report.c_str(), stdout);
  // Stdout's reader gone (`| head -c 10`, a closed pipe, a full disk): the summary of a run
  // that happened is not lost with it; it goes to stderr, and the exit code stays the run's.
  errno = 0;
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    const int err = errno;
    std::fprintf(stderr, "seactl: cannot write the run's summary to stdout (%s); here it is:\n%s",
                 err ? std::strerror(err) : "a write failed", report.c_str());
    // What stdout still holds would fail again at exit: dropped (said once, here).
    __fpurge(stdout);
    std::clearerr(stdout);
  }
  return summary.ok() ? kExitOk : kExitFault;
}

}  // namespace seactl::apps
