// seactl experiment ...: the paper's closed-loop experiments on the simulated plant, through
// the same run session as `seactl run`. Parsing and printing only.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "commands.h"
#include "json_writer.h"
#include "seactl/experiments/srpar_experiments.h"
#include "summary_print.h"

namespace seactl::apps {
namespace {

void rise_json(JsonWriter& j, const std::array<double, 3>& r) {
  j.key("rise_times_s").array();
  for (double v : r) j.value(v);
  j.end_array();
}

void print_run_line(const run::RunSummary& s) {
  std::printf("  run: %llu cycles, supervisor '%s', %s%s%s\n",
              static_cast<unsigned long long>(s.cycles), s.supervisor.c_str(),
              std::string(to_string(s.outcome)).c_str(), s.stop_reason.empty() ? "" : ": ",
              s.stop_reason.c_str());
}

}  // namespace

int experiment(const Args& args) {
  if (args.words.size() != 2) {
    return bad_input(
        "'experiment' needs one of: force-steps, markov-switch, random-switching, impedance, "
        "force-chirp, impedance-chirp, trapezoid, nyquist, detection");
  }
  // force_chirp and force-chirp are the same experiment.
  std::string which = args.words[1];
  std::replace(which.begin(), which.end(), '_', '-');
  if (which == "trapezoid") return experiment_trapezoid(args);
  if (which == "nyquist") return experiment_nyquist(args);
  if (which == "detection") return experiment_detection(args);
  if (args.frozen) return bad_input("--frozen is an option of 'experiment trapezoid' only");
  // The controller: --controller (with its default run file), or the one of --config.
  const std::string* ctl = args.option("controller");
  if (ctl && *ctl != "rrdmjls" && *ctl != "hinf") {
    return bad_input("--controller: expected rrdmjls or hinf, got '" + *ctl + "'");
  }
  if (!ctl && args.config.empty()) {
    return bad_input("'experiment " + which +
                     "' needs --controller rrdmjls or --controller hinf (or --config RUN.yaml)");
  }
  std::optional<ControllerType> type;
  if (ctl) type = *ctl == "rrdmjls" ? ControllerType::kRrDmjls : ControllerType::kHinf;
  const std::string file =
      !args.config.empty()
          ? args.config
          : shipped_config_dir() + (*type == ControllerType::kRrDmjls ? "/srpar/run_default.yaml"
                                                                      : "/srpar/run_hinf.yaml");
  std::string controller_name = ctl ? *ctl : std::string();
  const auto load = [&](config::RunConfig& rc) -> int {
    try {
      rc = config::load_run_config(file);
      print_config_warnings(rc);
    } catch (const config::ConfigError& e) {
      return report_config_error(e, e.file(), e.key_path(), args.json);
    }
    const ControllerType t = rc.controller_type();
    const bool srpar_force_law = t == ControllerType::kRrDmjls || t == ControllerType::kHinf;
    if (rc.rig != config::RigKind::kSrpar || !srpar_force_law || (type && t != *type)) {
      return bad_input(file + ": expected an SRPAR run file whose controller.type is " +
                       (ctl ? *ctl : std::string("rrdmjls or hinf")));
    }
    controller_name = t == ControllerType::kRrDmjls ? "rrdmjls" : "hinf";
    say_run_file(args, file, controller_name);
    // --log: write the LCM log even if the base run file does not (prepare_experiment names it
    // build/experiment_<name>.lcmlog).
    if (args.log) {
      rc.telemetry.enabled = true;
      rc.telemetry.url = "file://build/experiment.lcmlog?mode=w";
      if (rc.telemetry.channel_prefix.empty()) rc.telemetry.channel_prefix = "SEACTL_";
    }
    return kExitOk;
  };
  if (which == "force-chirp" || which == "impedance-chirp") {
    config::RunConfig base;
    if (const int e = load(base)) return e;
    return experiment_chirp(args, which, base, controller_name);
  }
  JsonWriter j;
  j.begin().key("experiment").value(which).key("run_file").value(file);
  config::RunConfig rc;
  const auto controller_key = [&] { j.key("controller").value(controller_name); };
  const auto finish = [&](const experiments::SrparRun& r) {
    if (args.json) {
      j.key("run").object();
      write_summary_json(j, r.run);
      j.end_object();
      j.key("completed").value(r.completed()).end();
      std::printf("%s\n", j.str().c_str());
    } else {
      print_run_line(r.run);
    }
    return r.completed() ? kExitOk : kExitFault;
  };
  if (which == "force-steps") {
    if (!expect_options(args, {"controller", "mode", "transition"})) return kExitBadInput;
    const std::optional<double> transition =
        number_option(args, "transition", config::kReferenceStepTransition, 0.0, 1.0, "s");
    if (!transition) return kExitBadInput;
    const experiments::ForceStepOptions options{*transition};
    const std::string* m = args.option("mode");
    const bool switched = m && *m == "resistive-passive";
    const auto mode =
        switched ? std::optional(OperationMode::kPassive) : (m ? mode_from_name(*m) : std::nullopt);
    if (!mode) {
      return bad_input(
          "'experiment force-steps' needs --mode fixed, resistive, passive or resistive-passive");
    }
    if (const int e = load(rc)) return e;
    controller_key();
    const experiments::ForceStepReport r =
        switched ? experiments::experiment_force_steps_switch(rc, options)
                 : experiments::experiment_force_steps(rc, *mode, options);
    const std::string mode_text = switched ? "resistive-passive" : std::string(mode_name(*mode));
    if (args.json) {
      j.key("mode").value(mode_text).key("e_qc_percent").value(r.e_qc);
      j.key("transition_time_s").value(r.transition_time);
      rise_json(j, r.rise_times);
      j.key("overshoots_percent").array();
      for (double v : r.overshoots) j.value(v);
      j.end_array();
      j.key("max_abs_force_n").value(r.max_abs_force);
      j.key("max_abs_wall_torque_n_m").value(r.max_abs_wall_torque);
      j.key("command_limited_samples").value(static_cast<long long>(r.trace.command_limited));
      j.key("current_limited_samples").value(static_cast<long long>(r.trace.current_limited));
    } else {
      char shape[64] = "sharp (the paper's)";
      if (r.transition_time > 0.0) {
        std::snprintf(shape, sizeof shape, "each blended over %.4g ms", 1e3 * r.transition_time);
      }
      std::printf("force steps 100/0/-100 N over 8 s, %s, %s mode%s, %s:\n",
                  controller_name.c_str(), mode_text.c_str(),
                  switched ? " (at 4 s, detector in the loop)" : "", shape);
      std::printf("  e_qc (Eq. 55)        %8.2f %%\n", r.e_qc);
      std::printf("  rise times 10-90 %%   %8.3f %8.3f %8.3f s\n", r.rise_times[0], r.rise_times[1],
                  r.rise_times[2]);
      std::printf("  overshoots           %8.2f %8.2f %8.2f %%\n", r.overshoots[0], r.overshoots[1],
                  r.overshoots[2]);
      std::printf("  max |F_s|            %8.1f N\n", r.max_abs_force);
      if (r.max_abs_wall_torque > 0.0) {
        std::printf(
            "  virtual wall         %8.2f N m at most: the ankle passed the wall's edge, which "
            "took force off the reference\n",
            r.max_abs_wall_torque);
      }
      std::printf("  command at M_u       %8llu samples\n",
                  static_cast<unsigned long long>(r.trace.command_limited));
      std::printf("  current limited      %8llu samples (ground truth)\n",
                  static_cast<unsigned long long>(r.trace.current_limited));
    }
    return finish(r);
  }
  if (which == "markov-switch") {
    if (!expect_options(args, {"controller"})) return kExitBadInput;
    if (const int e = load(rc)) return e;
    controller_key();
    const experiments::MarkovSwitchReport r = experiments::experiment_markov_switch(rc);
    if (args.json) {
      j.key("e_qc_resistive_percent").value(r.e_qc_resistive);
      j.key("e_qc_passive_percent").value(r.e_qc_passive);
      j.key("max_error_before_jump_n").value(r.max_error_before_jump);
      j.key("max_error_after_jump_n").value(r.max_error_after_jump);
      j.key("detection_delay_s").value(r.detection_delay);
    } else {
      std::printf(
          "resistive -> passive at 15 s, 50 N 0.2 Hz force reference, %s, detector in "
          "the loop:\n",
          controller_name.c_str());
      std::printf("  e_qc resistive / passive     %6.2f / %6.2f %%\n", r.e_qc_resistive,
                  r.e_qc_passive);
      std::printf("  max |F_d - F_s| 2 s before / after the jump   %6.2f / %6.2f N\n",
                  r.max_error_before_jump, r.max_error_after_jump);
      std::printf("  detector's passive decision after the jump    %6.3f s\n", r.detection_delay);
    }
    return finish(r);
  }
  if (which == "random-switching") {
    if (!expect_options(args, {"controller", "period", "seed"})) return kExitBadInput;
    const std::optional<double> period = number_option(args, "period", 1.0, 1e-3, 30.0, "s");
    if (!period) return kExitBadInput;
    const std::optional<std::uint64_t> seed =
        integer_option(args, "seed", 1, 0, (std::uint64_t{1} << 62));
    if (!seed) return kExitBadInput;
    if (const int e = load(rc)) return e;
    controller_key();
    const double ratio = *period / rc.sample_time();
    if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
      return bad_input("--period: expected a whole number of samples (" +
                       std::to_string(rc.sample_time()) + " s), got '" + *args.option("period") +
                       "'");
    }
    const experiments::RandomSwitchReport r =
        experiments::experiment_random_switching(rc, *period, *seed);
    if (args.json) {
      j.key("period_s").value(*period).key("seed").value(static_cast<long long>(*seed));
      j.key("e_qc_percent").value(r.e_qc).key("max_abs_error_n").value(r.max_abs_error);
      j.key("jumps").value(static_cast<long long>(r.jumps));
      j.key("detector_jumps").value(static_cast<long long>(r.detector_jumps));
    } else {
      std::printf(
          "random switching (Eq. 36 every %.3f s, seed %llu), 50 N 0.2 Hz force sine, %s:\n",
          *period, static_cast<unsigned long long>(*seed), controller_name.c_str());
      std::printf(
          "  e_qc %.2f %%, max |F_d - F_s| %.2f N, %llu jumps of the user, %llu of the "
          "detector\n",
          r.e_qc, r.max_abs_error, static_cast<unsigned long long>(r.jumps),
          static_cast<unsigned long long>(r.detector_jumps));
    }
    return finish(r);
  }
  if (which == "impedance") {
    if (!expect_options(args, {"controller", "bv"})) return kExitBadInput;
    // The patient file's range for the impedance law's damping (config/patient.cpp).
    const std::optional<double> bv = number_option(args, "bv", 0.0, 0.0, 100.0, "N m s/rad");
    if (!bv) return kExitBadInput;
    if (const int e = load(rc)) return e;
    controller_key();
    const experiments::ImpedanceReport r = experiments::experiment_impedance(rc, *bv);
    if (args.json) {
      j.key("kv").value(r.kv).key("bv").value(r.bv);
      for (int p = 0; p < 2; ++p) {
        j.key(p == 0 ? "resistive" : "passive").object();
        j.key("kr").value(r.kr[p]).key("e_kv_percent").value(r.e_kv[p]);
        j.key("br").value(r.br[p]).key("e_bv_percent").value(r.e_bv[p]);
        j.key("rms_angle_error_rad").value(r.rms_angle_error[p]);
        j.key("rms_velocity_error_rad_s").value(r.rms_velocity_error[p]);
        j.end_object();
      }
    } else {
      std::printf("impedance K_v = %.1f N m/rad, B_v = %.1f N m s/rad, %s (Eqs. 56-58):\n", r.kv,
                  r.bv, controller_name.c_str());
      for (int p = 0; p < 2; ++p) {
        const char* phase = p == 0 ? "resistive" : "passive";
        if (std::isnan(r.kr[p])) {
          std::printf("  %-9s not measured: the run was stopped before the phase's end\n", phase);
          continue;
        }
        std::printf("  %-9s K_r %7.2f (e %6.2f %%)  B_r %7.2f (e %6.2f %%)  RMS phi_e %.4f rad\n",
                    phase, r.kr[p], r.e_kv[p], r.br[p], r.e_bv[p], r.rms_angle_error[p]);
      }
    }
    return finish(r);
  }
  return bad_input("unknown experiment '" + which + "'");
}

}  // namespace seactl::apps
