// seactl experiment detection: the mode detector against the simulated patient. Parsing and
// printing only.
#include <cmath>
#include <cstdio>
#include <optional>

#include "commands.h"
#include "json_writer.h"
#include "seactl/experiments/detection_experiment.h"
#include "summary_print.h"

namespace seactl::apps {
namespace {

void figures_json(JsonWriter& j, const experiments::DetectionRun& d) {
  const loop::RunFigures& f = d.figures;
  const auto count = [](std::uint64_t v) { return static_cast<long long>(v); };
  j.object();
  j.key("seed").value(count(d.seed)).key("completed").value(d.completed);
  j.key("agreement").value(f.detector_agreement);
  j.key("patient_switches").value(count(f.patient_mode_changes));
  j.key("detected_switches").value(count(f.detected_switches));
  j.key("missed_switches").value(count(f.missed_switches));
  j.key("forbidden_transitions").value(count(f.forbidden_mode_changes));
  j.key("mean_detection_delay_s").value(f.mean_detection_delay);
  j.key("max_detection_delay_s").value(f.max_detection_delay);
  j.key("stiffness_error_1s_mean").value(f.stiffness_error_1s_mean);
  j.key("stiffness_error_1s_max").value(f.stiffness_error_1s_max);
  j.key("patient_torque_rms_error_n_m").value(f.patient_torque_rms_error);
  j.key("force_tracking_rms_error_n").value(f.force_tracking_rms_error);
  if (d.has_true_mode_run) {
    j.key("true_mode_force_tracking_rms_error_n").value(d.true_mode_tracking_rms);
  }
  j.end_object();
}

void print_run(const char* label, const experiments::DetectionRun& d) {
  const loop::RunFigures& f = d.figures;
  std::printf(
      "  %-8s %7.2f %%  %3llu/%3llu/%2llu  %7.1f %7.1f   %3llu   %6.2f %6.2f   %6.3f%s\n", label,
      100.0 * f.detector_agreement, static_cast<unsigned long long>(f.detected_switches),
      static_cast<unsigned long long>(f.patient_mode_changes),
      static_cast<unsigned long long>(f.missed_switches), 1e3 * f.mean_detection_delay,
      1e3 * f.max_detection_delay, static_cast<unsigned long long>(f.forbidden_mode_changes),
      100.0 * f.stiffness_error_1s_mean, 100.0 * f.stiffness_error_1s_max,
      f.patient_torque_rms_error, d.completed ? "" : "  (not completed)");
}

}  // namespace

int experiment_detection(const Args& args) {
  if (!expect_options(
          args, {"detector", "period", "seeds", "seed", "initial", "duration", "voluntary"})) {
    return kExitBadInput;
  }
  experiments::DetectionSettings s;
  if (const std::string* d = args.option("detector")) {
    if (*d == "paper") {
      s.detector = ModeDetectorKind::kPaper;
    } else if (*d == "impedance") {
      s.detector = ModeDetectorKind::kImpedance;
    } else {
      return bad_input("--detector: expected paper or impedance, got '" + *d + "'");
    }
  }
  if (const std::string* v = args.option("voluntary")) {
    if (*v != "patient" && *v != "none") {
      return bad_input("--voluntary: expected patient or none, got '" + *v + "'");
    }
    s.voluntary_torque = *v == "patient";
  }
  const std::optional<double> period = number_option(args, "period", 0.5, 1e-3, 30.0, "s");
  const std::optional<double> duration = number_option(args, "duration", 30.0, 1.0, 3600.0, "s");
  const std::optional<std::uint64_t> seeds = integer_option(args, "seeds", 20, 0, 1000);
  const std::optional<std::uint64_t> seed =
      integer_option(args, "seed", 1, 1, (std::uint64_t{1} << 62));
  if (!period || !duration || !seeds || !seed) return kExitBadInput;
  s.period = *period;
  s.duration = *duration;
  s.seeds = *seeds;
  s.first_seed = *seed;
  if (const std::string* m = args.option("initial")) {
    const auto mode = mode_from_name(*m);
    if (!mode)
      return bad_input("--initial: expected fixed, resistive or passive, got '" + *m + "'");
    s.initial = *mode;
  }
  const std::string file =
      !args.config.empty() ? args.config : shipped_config_dir() + "/srpar/run_default.yaml";
  config::RunConfig rc;
  try {
    rc = config::load_run_config(file);
    print_config_warnings(rc);
  } catch (const config::ConfigError& e) {
    return report_config_error(e, e.file(), e.key_path(), args.json);
  }
  if (rc.rig != config::RigKind::kSrpar || rc.controller_type() == ControllerType::kOpenLoop) {
    return bad_input(file + ": expected a closed-loop SRPAR run file");
  }
  say_run_file(args, file, std::string(to_string(rc.controller_type())));
  const double ratio = s.period / rc.sample_time();
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
    return bad_input("--period: expected a whole number of samples (" +
                     std::to_string(rc.sample_time()) + " s), got '" + *args.option("period") +
                     "'");
  }
  const experiments::DetectionReport r = experiments::experiment_detection(rc, s);
  const char* detector = s.detector == ModeDetectorKind::kPaper ? "paper" : "impedance";
  if (args.json) {
    JsonWriter j;
    j.begin().key("experiment").value("detection").key("config").value(file);
    j.key("detector").value(detector).key("period_s").value(s.period);
    j.key("duration_s").value(s.duration).key("initial").value(mode_name(s.initial));
    j.key("seeds").value(static_cast<long long>(s.seeds));
    j.key("voluntary_torque").value(s.voluntary_torque ? "patient" : "none");
    j.key("first_seed").value(static_cast<long long>(s.first_seed));
    j.key("base_run");
    figures_json(j, r.base);
    j.key("switching").object();
    j.key("agreement").value(r.agreement).key("min_agreement").value(r.min_agreement);
    j.key("mean_detection_delay_s").value(r.mean_delay);
    j.key("max_detection_delay_s").value(r.max_delay);
    j.key("mean_detection_delay_into_s").object();
    for (OperationMode m : kAllOperationModes) {
      j.key(std::string(mode_name(m))).value(r.mean_delay_into[mode_index(m)]);
    }
    j.end_object();
    j.key("patient_switches").value(static_cast<long long>(r.switches));
    j.key("detected_switches").value(static_cast<long long>(r.detected));
    j.key("missed_switches").value(static_cast<long long>(r.missed));
    j.key("forbidden_transitions").value(static_cast<long long>(r.forbidden));
    j.key("stiffness_error_1s_mean").value(r.stiffness_error_1s_mean);
    j.key("stiffness_error_1s_max").value(r.stiffness_error_1s_max);
    j.key("stiffness_checks").value(static_cast<long long>(r.stiffness_checks));
    j.key("stiffness_checks_within_15_percent")
        .value(static_cast<long long>(r.stiffness_checks_within_15_percent));
    j.key("stiffness_checks_confident").value(static_cast<long long>(r.stiffness_checks_confident));
    j.key("stiffness_checks_confident_off")
        .value(static_cast<long long>(r.stiffness_checks_confident_off));
    j.key("patient_torque_rms_error_n_m").value(r.patient_torque_rms_error);
    j.key("max_abs_true_patient_torque_n_m").value(r.max_abs_true_patient_torque);
    j.key("tracking_penalty_mean").value(r.tracking_penalty_mean);
    j.key("tracking_penalty_max").value(r.tracking_penalty_max);
    j.key("tracking_pairs").value(static_cast<long long>(r.tracking_pairs));
    j.key("runs").array();
    for (const auto& d : r.switching) figures_json(j, d);
    j.end_array().end_object();
    j.key("completed").value(r.completed).end();
    std::printf("%s\n", j.str().c_str());
  } else {
    std::printf("mode detection (%s detector), %s:\n", detector, file.c_str());
    std::printf(
        "  base run as the file says; then %llu seeds of %.0f s, Eq. 36 every %.3f s from %s\n",
        static_cast<unsigned long long>(s.seeds), s.duration, s.period,
        std::string(mode_name(s.initial)).c_str());
    std::printf(
        "  run      agreement  det/sw/miss  delay mean/max [ms]  forbidden  K err 1 s mean/max "
        "[%%]  tau_h RMS err [N m]\n");
    print_run("base", r.base);
    for (const auto& d : r.switching) {
      char label[16];
      std::snprintf(label, sizeof label, "seed %llu", static_cast<unsigned long long>(d.seed));
      print_run(label, d);
    }
    std::printf(
        "  over the switching runs: agreement %.2f %% (min %.2f %%), delay mean %.1f ms "
        "(max %.1f ms) over %llu of %llu switches (%llu missed), %llu forbidden\n",
        100.0 * r.agreement, 100.0 * r.min_agreement, 1e3 * r.mean_delay, 1e3 * r.max_delay,
        static_cast<unsigned long long>(r.detected), static_cast<unsigned long long>(r.switches),
        static_cast<unsigned long long>(r.missed), static_cast<unsigned long long>(r.forbidden));
    std::printf(
        "  force tracking RMS with the detected mode vs the true mode: %+.1f %% mean, %+.1f %% "
        "worst (%llu runs)\n",
        100.0 * r.tracking_penalty_mean, 100.0 * r.tracking_penalty_max,
        static_cast<unsigned long long>(r.tracking_pairs));
    std::printf("  mean delay into resistive %.1f ms (%llu), into passive %.1f ms (%llu)\n",
                1e3 * r.mean_delay_into[1], static_cast<unsigned long long>(r.detected_into[1]),
                1e3 * r.mean_delay_into[2], static_cast<unsigned long long>(r.detected_into[2]));
    std::printf(
        "  K_h-hat 1 s after a switch: %.2f %% mean, %.2f %% max (%llu of %llu checks within "
        "15 %%); tau_h-hat RMS error %.3f N m (|tau_h| up to %.2f N m)\n",
        100.0 * r.stiffness_error_1s_mean, 100.0 * r.stiffness_error_1s_max,
        static_cast<unsigned long long>(r.stiffness_checks_within_15_percent),
        static_cast<unsigned long long>(r.stiffness_checks), r.patient_torque_rms_error,
        r.max_abs_true_patient_torque);
    std::printf(
        "  K_h-hat confident at %llu of those checks, %llu of them off by more than 15 %% (at the "
        "rest, a drifting push or the sensor's noise could account for more than %.0f %% of "
        "it)\n",
        static_cast<unsigned long long>(r.stiffness_checks_confident),
        static_cast<unsigned long long>(r.stiffness_checks_confident_off),
        100.0 * r.stiffness_tolerance);
  }
  return r.completed ? kExitOk : kExitFault;
}

}  // namespace seactl::apps
