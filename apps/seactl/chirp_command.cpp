// seactl experiment force-chirp | impedance-chirp: the closed-loop frequency responses of the
// SRPAR paper (Figs. 9 and 12) on the simulated plant, through the same run session as
// `seactl run`. Parsing and printing only.
#include <cstdio>
#include <optional>
#include <vector>

#include "commands.h"
#include "json_writer.h"
#include "seactl/experiments/chirp_experiments.h"
#include "summary_print.h"

namespace seactl::apps {
namespace {

void curve_json(JsonWriter& j, const experiments::FrequencyResponse& h) {
  j.key("frequency_hz").array();
  for (double f : h.frequency) j.value(f);
  j.end_array().key("magnitude_db").array();
  for (std::size_t i = 0; i < h.size(); ++i) j.value(h.magnitude_db(i));
  j.end_array().key("phase_deg").array();
  for (double p : h.phase_deg()) j.value(p);
  j.end_array();
}

/// --mode, or every mode; the chirp's options. Returns false (message printed) on bad input.
bool chirp_inputs(const Args& args, double default_amplitude, double max_amplitude,
                  const char* amplitude_unit, std::vector<OperationMode>& modes,
                  experiments::ChirpOptions& o) {
  if (const std::string* m = args.option("mode")) {
    const auto mode = mode_from_name(*m);
    if (!mode) {
      bad_input("--mode: expected fixed, resistive or passive, got '" + *m + "'");
      return false;
    }
    modes = {*mode};
  } else {
    modes = {OperationMode::kFixed, OperationMode::kResistive, OperationMode::kPassive};
  }
  const auto f_end = number_option(args, "f-end", 8.0, 0.1, 200.0, "Hz");
  if (!f_end) return false;
  const auto amplitude =
      number_option(args, "amplitude", default_amplitude, 1e-6, max_amplitude, amplitude_unit);
  if (!amplitude) return false;
  const auto sweep = number_option(args, "sweep-time", 4.0 * *f_end, 1.0, 3600.0, "s");
  if (!sweep) return false;
  const auto points = integer_option(args, "points", 200, 2, 5000);
  if (!points) return false;
  o.points = static_cast<std::size_t>(*points);
  o.f_end = *f_end;
  o.amplitude = *amplitude;
  o.sweep_time = *sweep;
  o.f_lo = std::min(0.05, 0.1 * o.f_end);
  return true;
}

void chirp_text_header(const char* what, const std::string& controller,
                       const experiments::ChirpOptions& o, const char* unit) {
  std::printf("%s chirp 0-%.3g Hz, %.4g %s, sweep %.3f s + %.1f s at rest, %s:\n", what, o.f_end,
              o.amplitude, unit, o.sweep(), o.rest, controller.c_str());
}

// The run, and how near it came to the limits: a frequency response counts only where none
// bound (experiments::small_signal_check); where one did, no figure is printed.
void print_run_line(const run::RunSummary& s, const experiments::SmallSignalCheck& c) {
  std::printf("    run: %llu cycles, %s%s%s\n", static_cast<unsigned long long>(s.cycles),
              std::string(to_string(s.outcome)).c_str(), s.stop_reason.empty() ? "" : ": ",
              s.stop_reason.c_str());
  std::printf(
      "    limits: peak current %.2f A, current RMS over %.3g s at most %.2f A (watchdog "
      "%.2f A), I2t peak %.3f; samples at M_u %llu, at the outer law's limit %llu",
      c.peak_current, s.watchdog_limits.current_window, s.watchdog_peaks.current_rms,
      s.watchdog_limits.current_rms_limit, c.peak_i2t,
      static_cast<unsigned long long>(c.law_limited),
      static_cast<unsigned long long>(c.reference_limited));
  if (s.figures.has_ground_truth) {
    std::printf(
        "; ground truth: at the current limit %llu, voltage at the supply %llu, set-point "
        "rate-limited %llu",
        static_cast<unsigned long long>(c.current_limited),
        static_cast<unsigned long long>(c.voltage_limited),
        static_cast<unsigned long long>(c.setpoint_rate_limited));
  }
  std::printf("\n");
  if (!c.ok) {
    std::printf(
        "    no figures: a limit bound (%s); not the loop's small-signal response, a "
        "smaller --amplitude measures it\n",
        c.why.c_str());
  }
}

void limits_json(JsonWriter& j, const experiments::SmallSignalCheck& c) {
  j.key("small_signal").value(c.ok).key("limits_bound").value(c.why);
  j.key("peak_current_a").value(c.peak_current).key("peak_i2t").value(c.peak_i2t);
  j.key("law_limited_samples").value(static_cast<long long>(c.law_limited));
  j.key("reference_limited_samples").value(static_cast<long long>(c.reference_limited));
  j.key("drive_limited_samples").value(static_cast<long long>(c.drive_limited));
  j.key("current_limited_samples").value(static_cast<long long>(c.current_limited));
  j.key("voltage_limited_samples").value(static_cast<long long>(c.voltage_limited));
  j.key("setpoint_rate_limited_samples").value(static_cast<long long>(c.setpoint_rate_limited));
}

}  // namespace

int experiment_chirp(const Args& args, const std::string& which, config::RunConfig& rc,
                     const std::string& controller) {
  const bool force = which == "force-chirp";
  std::vector<OperationMode> modes;
  experiments::ChirpOptions o;
  std::optional<double> bv = 0.0;
  if (force) {
    if (!expect_options(args,
                        {"controller", "mode", "f-end", "amplitude", "sweep-time", "points"})) {
      return kExitBadInput;
    }
    if (!chirp_inputs(args, 100.0, 1e4, "N", modes, o)) return kExitBadInput;
  } else {
    if (!expect_options(
            args, {"controller", "mode", "f-end", "amplitude", "sweep-time", "points", "bv"})) {
      return kExitBadInput;
    }
    if (!chirp_inputs(args, 0.2, 1.0, "rad", modes, o)) return kExitBadInput;
    bv = number_option(args, "bv", 0.0, 0.0, 100.0, "N m s/rad");  // the patient file's range
    if (!bv) return kExitBadInput;
  }
  JsonWriter j;
  j.begin().key("experiment").value(which).key("controller").value(controller);
  j.key("f_end_hz").value(o.f_end).key("amplitude").value(o.amplitude);
  j.key("sweep_time_s").value(o.sweep()).key("rest_s").value(o.rest);
  if (!force) j.key("bv").value(*bv);
  j.key("modes").array();
  if (!args.json) {
    chirp_text_header(
        force ? "closed-loop force F_s/F_d (Fig. 9)" : "impedance J F_s/phi_e (Fig. 12)",
        controller, o, force ? "N" : "rad");
  }
  bool all_completed = true;
  for (OperationMode mode : modes) {
    const std::string name(mode_name(mode));
    if (force) {
      const experiments::ForceChirpReport r = experiments::experiment_force_chirp(rc, mode, o);
      all_completed = all_completed && r.completed();
      const experiments::ClosedLoopFigures& f = r.figures;
      if (args.json) {
        j.object().key("mode").value(name);
        j.key("peak_magnitude_db").value(f.peak_magnitude_db);
        j.key("peak_frequency_hz").value(f.peak_frequency);
        j.key("bandwidth_hz").value(f.bandwidth);
        j.key("phase_at_cutoff_deg").value(f.phase_at_cutoff_deg);
        limits_json(j, r.limits);
        curve_json(j, r.response);
        j.key("run").object();
        write_summary_json(j, r.run);
        j.end_object().key("completed").value(r.completed()).end_object();
      } else {
        if (!r.completed()) {
          std::printf("  %-9s not measured: the run was stopped\n", name.c_str());
        } else if (!r.limits.ok) {
          std::printf("  %-9s no bandwidth: a limit bound during the sweep\n", name.c_str());
        } else if (std::isfinite(f.bandwidth)) {
          std::printf(
              "  %-9s |G|max %6.2f dB at %.2f Hz, -3 dB bandwidth %6.3f Hz, phase there "
              "%7.1f deg\n",
              name.c_str(), f.peak_magnitude_db, f.peak_frequency, f.bandwidth,
              f.phase_at_cutoff_deg);
        } else {
          std::printf("  %-9s |G|max %6.2f dB at %.2f Hz, -3 dB bandwidth beyond %.3g Hz\n",
                      name.c_str(), f.peak_magnitude_db, f.peak_frequency, o.f_end);
        }
        print_run_line(r.run, r.limits);
      }
    } else {
      const experiments::ImpedanceChirpReport r =
          experiments::experiment_impedance_chirp(rc, mode, *bv, o);
      all_completed = all_completed && r.completed();
      if (args.json) {
        j.object().key("mode").value(name).key("kv").value(r.kv);
        j.key("stiffness_low_nm_rad").value(r.stiffness_low);
        j.key("flat_until_hz").value(r.flat_until);
        j.key("force_error_at_1hz_percent").value(r.force_error_at_1hz);
        limits_json(j, r.limits);
        j.key("impedance").object();
        curve_json(j, r.impedance);
        j.end_object().key("force").object();
        curve_json(j, r.force);
        j.end_object();
        j.key("run").object();
        write_summary_json(j, r.run);
        j.end_object().key("completed").value(r.completed()).end_object();
      } else if (!r.completed()) {
        std::printf("  %-9s not measured: the run was stopped\n", name.c_str());
        print_run_line(r.run, r.limits);
      } else if (!r.limits.ok) {
        std::printf("  %-9s no impedance figures: a limit bound during the sweep\n", name.c_str());
        print_run_line(r.run, r.limits);
      } else {
        std::printf("  %-9s |Z| %.2f N m/rad at %.2f Hz (K_v %.1f), within 10 %% of K_v up to ",
                    name.c_str(), r.stiffness_low, o.f_lo, r.kv);
        if (std::isfinite(r.flat_until)) {
          std::printf("%.2f Hz", r.flat_until);
        } else {
          std::printf("%.3g Hz (all)", o.f_end);
        }
        std::printf(", |F_s/F_d - 1| at 1 Hz %.1f %%\n", r.force_error_at_1hz);
        print_run_line(r.run, r.limits);
      }
    }
  }
  j.end_array().key("completed").value(all_completed).end();
  if (args.json) std::printf("%s\n", j.str().c_str());
  return all_completed ? kExitOk : kExitFault;
}

}  // namespace seactl::apps
