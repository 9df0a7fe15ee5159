// seactl design rrdmjls: the offline gain-table design (Eqs. 41-46).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "commands.h"
#include "json_writer.h"
#include "output_file.h"
#include "seactl/config/patient.h"
#include "seactl/config/rrdmjls_design_config.h"
#include "seactl/config/rrdmjls_gain_table_file.h"
#include "seactl/config/rrdmjls_rig_rows.h"
#include "seactl/config/srpar_platform.h"
#include "seactl/control/drive_lag_compensator.h"
#include "seactl/control/mjls_stability.h"
#include "seactl/control/rrdmjls_rig_loop_analysis.h"
#include "seactl/control/steady_state_kalman.h"
#include "seactl/model/srpar_rig_design_model.h"

namespace seactl::apps {

namespace {

constexpr OutputKind kGainTableKind{"kind: rrdmjls_gain_table", false, "an RR-DMJLS gain table"};

/// The designed rows (u_s + K, zero on the extra delay state) on the model with one more sample
/// of delay than designed for: the mean-square spectral radius of that MJLS.
double rig_delay_margin_radius(const config::RrDmjlsDesign& d, const RrDmjlsSolution& sol) {
  // The design's platform and patient, reloaded for the longer model.
  const SrparPlatform plat = config::design_platform(d);
  const Patient patient = config::load_patient(d.patient_file, plat.sample_time).patient;
  const SrparRigModelSpec longer{d.rig.delay() + 1, d.rig.drive};
  std::vector<Eigen::MatrixXd> f, b, k;
  std::size_t i = 0;
  for (OperationMode mode : kAllOperationModes) {
    const SrparRigRegulatorModel m = srpar_rig_regulator_model(plat, patient.mode(mode), longer);
    f.push_back(m.f);
    b.push_back(m.b);
    Eigen::MatrixXd row = Eigen::MatrixXd::Zero(1, m.f.cols());
    row.leftCols(sol.k[i].cols()) = sol.k[i] + d.rig.u_s[i];
    k.push_back(row);
    ++i;
  }
  return closed_loop_mean_square_stability(f, b, k, d.problem.transition).reduced_radius;
}

using config::rig_kalman_gains;
using config::rig_rows;

/// The -3 dB bandwidth as text: "> 250" when the gain never falls below -3 dB on the grid.
std::string band(const RigLoopPrediction& p) {
  if (p.bandwidth_hz == 0.0) return "> 250";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", p.bandwidth_hz);
  return buf;
}

struct ModePrediction {
  RigLoopPrediction nominal, delayed;
};

std::vector<ModePrediction> predict_modes(const config::RrDmjlsDesign& d,
                                          const RrDmjlsRigRows& rows) {
  const SrparPlatform plat = config::design_platform(d);
  const Patient patient = config::load_patient(d.patient_file, plat.sample_time).patient;
  std::vector<ModePrediction> out;
  for (OperationMode mode : kAllOperationModes) {
    const AnkleImpedance& ankle = patient.mode(mode);
    out.push_back({predict_rig_loop(plat, ankle, rows, mode, d.rig.measurement_noise, rows.delay,
                                    0.0, d.rig.drive),
                   predict_rig_loop(plat, ankle, rows, mode, d.rig.measurement_noise,
                                    rows.delay + 1, 0.0, d.rig.drive)});
  }
  return out;
}

/// The prediction's keys, into the open JSON object.
void prediction_json(JsonWriter& j, const ModePrediction& p) {
  const RigLoopPrediction& n = p.nominal;
  j.key("bandwidth_hz")
      .value(n.bandwidth_hz)
      .key("accurate_to_hz")
      .value(n.accurate_to_hz)
      .key("peak_gain")
      .value(n.peak_gain)
      .key("command_change_rms")
      .value(n.command_change_rms)
      .key("spectral_radius")
      .value(n.spectral_radius)
      .key("spectral_radius_one_more_delay")
      .value(p.delayed.spectral_radius);
}

void print_predictions(const config::RrDmjlsDesign& d, const std::vector<ModePrediction>& pr) {
  std::printf(
      "  predicted small-signal loop (plant with the patient's stiffness, a %s of %d "
      "samples; measurement noise %.3g N and %.3g rad rms):\n",
      d.rig.drive ? "drive lag after a delay" : "pure delay", d.rig.delay(),
      std::sqrt(d.rig.measurement_noise(0, 0)), std::sqrt(d.rig.measurement_noise(1, 1)));
  for (std::size_t i = 0; i < pr.size(); ++i) {
    std::printf(
        "    %-9s 10 %% tracking error at %5.1f Hz, -3 dB at %s Hz, peak %+5.2f dB, command "
        "change %.3f rad/s rms, radius "
        "%.4f (%.4f with one more sample)\n",
        d.mode_names[i].c_str(), pr[i].nominal.accurate_to_hz, band(pr[i].nominal).c_str(),
        20.0 * std::log10(pr[i].nominal.peak_gain), pr[i].nominal.command_change_rms,
        pr[i].nominal.spectral_radius, pr[i].delayed.spectral_radius);
  }
}

/// What a design from an identification took from it, beside what the design file said.
void print_identified(const config::RrDmjlsDesign& d) {
  const config::RrDmjlsDesign::Identified& i = *d.identified;
  const config::SrparIdentificationFile& f = i.file;
  std::printf("  from the identification %s (%s, measured on the %s backend):\n", f.file.c_str(),
              f.content_hash.c_str(), f.backend.c_str());
  std::printf(
      "    K_s              %.0f +- %.0f N/m (the platform file's replaced); range +-%.3f "
      "(the design file's %.3f)\n",
      f.spring_stiffness.value, f.spring_stiffness.ci95, d.rig.ranges.spring_stiffness,
      i.file_spring_range);
  if (const auto& c = d.rig.compensation) {
    const DriveLagCompensator comp(c->measured, c->target, f.sample_time);
    double peak = 0.0, at = 0.0;
    for (double hz = 1.0; hz < 0.5 / f.sample_time; hz += 1.0) {
      const double g = std::abs(comp.frequency_response(hz));
      if (g > peak) peak = g, at = hz;
    }
    const double gain_1hz = std::abs(comp.frequency_response(1.0));
    const double excess = (c->measured.lag_delay() - c->target.lag_delay()) / f.sample_time;
    std::printf(
        "    delay            %d transport + %d the drive's, then the drive's lag f_n %.1f Hz, "
        "zeta %.3f (equivalent %.3f samples; the design file's %d + %d and no lag)\n"
        "    drive compensated: its lag delays a slow command by %.2f samples more than the "
        "design file's drive_compensation target (f_n %.1f Hz, zeta %.3f); the command goes "
        "through C(z) = G_target / G_measured (gain %.3f at 1 Hz, %.2f at %.0f Hz; the sampling "
        "zero %.3f) and the design is for the target\n",
        d.rig.transport_delay, d.rig.drive_delay, c->measured.natural_frequency,
        c->measured.damping, f.equivalent_delay.value / f.sample_time, i.file_transport_delay,
        i.file_drive_delay, excess, c->target.natural_frequency, c->target.damping, gain_1hz, peak,
        at, comp.sampling_zero());
  } else {
    std::printf(
        "    delay            %d transport + %d the drive's, then the drive's lag f_n %.1f Hz, "
        "zeta %.3f (equivalent %.3f samples; the design file's %d + %d and no lag)\n",
        d.rig.transport_delay, d.rig.drive_delay, d.rig.drive->natural_frequency,
        d.rig.drive->damping, f.equivalent_delay.value / f.sample_time, i.file_transport_delay,
        i.file_drive_delay);
  }
  std::printf(
      "    drive gain range +-%.3f: the measured drive against that model (%d samples of "
      "delay and the lag) departs by %.3f up to %.0f Hz, its gain's interval +-%.3f (the design "
      "file's %.3f)\n",
      d.rig.ranges.drive_gain, d.rig.delay(), i.drive_model_error, config::kIdentifiedDriveBandHz,
      f.drive_gain.ci95, i.file_drive_gain_range);
  std::printf("    force noise      %.3f N rms (measured %.3f, the design file's %.3f)\n",
              i.force_noise, f.force_noise, i.file_force_noise);
}

void identified_json(JsonWriter& j, const config::RrDmjlsDesign& d) {
  const config::RrDmjlsDesign::Identified& i = *d.identified;
  j.key("identification").object();
  j.key("file").value(i.file.file.string()).key("content_hash").value(i.file.content_hash);
  j.key("spring_stiffness").value(i.file.spring_stiffness.value);
  j.key("spring_stiffness_range").value(d.rig.ranges.spring_stiffness);
  j.key("transport_delay").value(static_cast<long long>(d.rig.transport_delay));
  j.key("drive_delay").value(static_cast<long long>(d.rig.drive_delay));
  j.key("drive_gain_range").value(d.rig.ranges.drive_gain);
  j.key("drive_model_error").value(i.drive_model_error);
  j.key("force_noise").value(i.force_noise);
  j.key("drive_compensated").value(d.rig.compensation.has_value());
  j.end_object();
}

/// --sweep: the force-error and integral weights scaled together (their ratio, the PI zero, kept)
/// against the command weight: the trade-off between tracking bandwidth and command noise.
int design_rrdmjls_sweep(const config::RrDmjlsDesign& base, bool json) {
  bool kf_ok = true;
  const std::vector<Eigen::MatrixXd> kalman = rig_kalman_gains(base, kf_ok);
  JsonWriter j;
  if (json) {
    j.begin().key("sweep").array();
  } else {
    std::printf(
        "RR-DMJLS rig design sweep of %s: Q = s diag(q_s, q_F, q_int), R fixed\n"
        "  %8s %-9s %9s %9s %9s %12s %9s %9s\n",
        base.file.c_str(), "s", "mode", "10% err Hz", "-3 dB Hz", "peak dB", "du rms rad/s",
        "radius", "radius+1");
  }
  for (double scale : {0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0}) {
    config::RrDmjlsDesign d = base;
    // The recursion of the stiffest weights converges slowly or not at all: bounded here, and
    // reported as not converged rather than waited for.
    d.problem.max_iterations = std::min(d.problem.max_iterations, 5000);
    for (RrDmjlsMode& m : d.problem.modes) {
      m.q(1, 1) *= scale;
      m.q(2, 2) *= scale;
    }
    const RrDmjlsSolution sol = solve_rrdmjls(d.problem);
    const std::vector<ModePrediction> pr = predict_modes(d, rig_rows(d, sol, kalman));
    for (std::size_t i = 0; i < pr.size(); ++i) {
      const RigLoopPrediction& n = pr[i].nominal;
      if (json) {
        j.object()
            .key("scale")
            .value(scale)
            .key("mode")
            .value(d.mode_names[i])
            .key("converged")
            .value(sol.converged);
        prediction_json(j, pr[i]);
        j.end_object();
      } else {
        if (!(n.spectral_radius < 1.0)) {
          std::printf("  %8.3g %-9s   unstable (radius %.4f)%s\n", scale, d.mode_names[i].c_str(),
                      n.spectral_radius, sol.converged ? "" : "  (not converged)");
          continue;
        }
        std::printf("  %8.3g %-9s %9.1f %9s %9.2f %12.3f %9.4f %9.4f%s\n", scale,
                    d.mode_names[i].c_str(), n.accurate_to_hz, band(n).c_str(),
                    20.0 * std::log10(n.peak_gain), n.command_change_rms, n.spectral_radius,
                    pr[i].delayed.spectral_radius, sol.converged ? "" : "  (not converged)");
      }
    }
  }
  if (json) {
    j.end_array().end();
    std::printf("%s\n", j.str().c_str());
  }
  return kf_ok ? kExitOk : kExitBadInput;
}

}  // namespace

int design_rrdmjls(const Args& args) {
  if (!expect_options(args, {"identified", "patient"})) return kExitBadInput;
  if (args.config.empty()) {
    std::fprintf(stderr, "seactl: 'design rrdmjls' needs --config DESIGN.yaml\n");
    return kExitBadInput;
  }
  config::RrDmjlsDesign design;
  try {
    // --patient: the patient the design is for, in place of the design file's (a patient file
    // measured by `seactl identify patient`); the gain table then names it.
    const std::string* patient = args.option("patient");
    const std::filesystem::path patient_file = patient ? *patient : std::string();
    const std::filesystem::path* given = patient ? &patient_file : nullptr;
    design = config::load_rrdmjls_design(args.config, nullptr, nullptr, nullptr, given);
    if (const std::string* id_file = args.option("identified")) {
      // The identification is checked against the design's own platform (its sample time),
      // then the design is made again from it.
      const config::SrparIdentificationFile id = config::load_srpar_identification(
          *id_file, config::load_srpar_platform(design.platform_file));
      design = config::load_rrdmjls_design(args.config, nullptr, nullptr, &id, given);
    }
  } catch (const config::ConfigError& e) {
    return report_config_error(e, e.file(), e.key_path(), args.json);
  }
  const bool rig = design.plant == config::RrDmjlsDesign::Plant::kSrparRig;
  if (args.sweep) {
    if (!rig) return bad_input("--sweep needs a design with plant: srpar_rig");
    if (!args.out.empty()) {
      return bad_input(
          "--out is not an option of 'design rrdmjls --sweep' (the sweep writes "
          "no gain table)");
    }
    return design_rrdmjls_sweep(design, args.json);
  }
  // Before the recursion: --out may not name the design or any file it read.
  if (const int e = check_output_file(args.out, design.input_files, kGainTableKind)) return e;
  const RrDmjlsSolution sol = solve_rrdmjls(design.problem);
  const MjlsStabilityReport st = closed_loop_mean_square_stability(design.problem, sol.k);
  std::vector<Eigen::MatrixXd> kalman;
  std::vector<ModePrediction> predictions;
  double delayed_radius = 0.0;
  bool filters_converged = true;
  if (rig) {
    kalman = rig_kalman_gains(design, filters_converged);
    delayed_radius = rig_delay_margin_radius(design, sol);
    predictions = predict_modes(design, rig_rows(design, sol, kalman));
  }
  const bool stable = st.reduced_radius < 1.0 && (!rig || delayed_radius < 1.0);

  if (args.json) {
    JsonWriter j;
    j.begin().key("ok").value(sol.converged && stable);
    j.key("converged")
        .value(sol.converged)
        .key("iterations")
        .value(static_cast<long long>(sol.iterations));
    j.key("final_relative_change").value(sol.final_change);
    j.key("tolerance").value(design.problem.tolerance);
    j.key("gains").object();
    for (std::size_t i = 0; i < design.mode_names.size(); ++i) {
      j.key(design.mode_names[i]).array();
      for (Eigen::Index c = 0; c < sol.k[i].size(); ++c) j.value(sol.k[i](c));
      j.end_array();
    }
    j.end_object();
    j.key("mean_square_spectral_radius_reduced").value(st.reduced_radius);
    j.key("mean_square_spectral_radius_full").value(st.full_radius);
    j.key("removed_states").value(static_cast<long long>(st.removed_states));
    if (rig) {
      j.key("mean_square_spectral_radius_one_more_delay").value(delayed_radius);
      j.key("predicted").object();
      for (std::size_t i = 0; i < predictions.size(); ++i) {
        j.key(design.mode_names[i]).object();
        prediction_json(j, predictions[i]);
        j.end_object();
      }
      j.end_object();
    }
    if (design.identified) identified_json(j, design);
    j.key("inputs_hash").value(config::hash_string(design.inputs_hash));
    j.key("patient_file").value(design.patient_file.string());
    j.end();
    std::printf("%s\n", j.str().c_str());
  } else {
    std::printf(
        "RR-DMJLS design %s: %s after %d iterations (relative change %.3g, tolerance %.3g)\n",
        args.config.c_str(), sol.converged ? "converged" : "NOT converged", sol.iterations,
        sol.final_change, design.problem.tolerance);
    if (design.identified) print_identified(design);
    if (design.patient_given) {
      std::printf("  for the patient %s ('%s'), in place of the design file's %s\n",
                  design.patient_file.c_str(), design.patient_name.c_str(),
                  design.design_file_patient.c_str());
    }
    for (std::size_t i = 0; i < design.mode_names.size(); ++i) {
      std::printf("  K[%-9s] =", design.mode_names[i].c_str());
      for (Eigen::Index c = 0; c < sol.k[i].size(); ++c) std::printf(" %12.6g", sol.k[i](c));
      std::printf("\n");
    }
    std::printf(
        "  mean-square spectral radius: %.6f on the reduced state (%d invariant removed; "
        "full state %.6f)\n",
        st.reduced_radius, st.removed_states, st.full_radius);
    if (rig) {
      std::printf("  with one more sample of delay (%d): mean-square spectral radius %.6f\n",
                  design.rig.delay() + 1, delayed_radius);
      print_predictions(design, predictions);
    }
  }
  if (!sol.converged) {
    std::fprintf(stderr, "seactl: the recursion did not converge; no gain table written\n");
    return kExitBadInput;
  }
  if (!stable && !args.force) {
    std::fprintf(stderr,
                 "seactl: the closed loop is not mean-square stable (radius %.6f >= 1); no gain "
                 "table written (--force writes it anyway; the runtime still refuses it)\n",
                 st.reduced_radius);
    return kExitBadInput;
  }
  if (!filters_converged) {
    std::fprintf(stderr, "seactl: a Kalman filter's Riccati recursion did not converge\n");
    return kExitBadInput;
  }
  return write_output_file(
      args.out,
      rig ? config::rrdmjls_rig_gain_table_yaml(design, sol, st, kalman, delayed_radius)
          : config::rrdmjls_gain_table_yaml(design, sol, st),
      args.json, design.input_files, kGainTableKind);
}

}  // namespace seactl::apps
