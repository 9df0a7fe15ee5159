// seactl design rrdmjls: the offline gain-table design (Eqs. 41-46).
#include <cstdio>

#include "commands.h"
#include "json_writer.h"
#include "output_file.h"
#include "seactl/config/patient.h"
#include "seactl/config/rrdmjls_design_config.h"
#include "seactl/config/rrdmjls_gain_table_file.h"
#include "seactl/config/srpar_platform.h"
#include "seactl/control/mjls_stability.h"
#include "seactl/control/steady_state_kalman.h"
#include "seactl/model/srpar_rig_design_model.h"

namespace seactl::apps {

namespace {

/// The designed rows (u_s + K, zero on the extra delay state) on the model with one more sample
/// of delay than designed for: the mean-square spectral radius of that MJLS.
double rig_delay_margin_radius(const config::RrDmjlsDesign& d, const RrDmjlsSolution& sol) {
  // The design's platform and patient, reloaded for the longer model.
  const SrparPlatform plat = config::load_srpar_platform(d.platform_file);
  const Patient patient = config::load_patient(d.patient_file, plat.sample_time).patient;
  const SrparRigModelSpec longer{d.rig.delay() + 1};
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

}  // namespace

int design_rrdmjls(const Args& args) {
  if (!expect_options(args, {})) return kExitBadInput;
  if (args.config.empty()) {
    std::fprintf(stderr, "seactl: 'design rrdmjls' needs --config DESIGN.yaml\n");
    return kExitBadInput;
  }
  config::RrDmjlsDesign design;
  try {
    design = config::load_rrdmjls_design(args.config);
  } catch (const config::ConfigError& e) {
    return report_config_error(e, e.file(), e.key_path(), args.json);
  }
  const RrDmjlsSolution sol = solve_rrdmjls(design.problem);
  const MjlsStabilityReport st = closed_loop_mean_square_stability(design.problem, sol.k);
  const bool rig = design.plant == config::RrDmjlsDesign::Plant::kSrparRig;
  std::vector<Eigen::MatrixXd> kalman;
  double delayed_radius = 0.0;
  bool filters_converged = true;
  if (rig) {
    const config::RrDmjlsDesign::Rig& rd = design.rig;
    for (const SrparRigEstimatorModel& e : rd.estimator) {
      const Eigen::Matrix4d w =
          rd.process_noise + e.b * e.b.transpose() * rd.process_noise_velocity;
      const SteadyStateKalman kf = steady_state_kalman(e.a, e.c, w, rd.measurement_noise);
      filters_converged = filters_converged && kf.converged;
      kalman.push_back(kf.l);
    }
    delayed_radius = rig_delay_margin_radius(design, sol);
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
    if (rig) j.key("mean_square_spectral_radius_one_more_delay").value(delayed_radius);
    j.key("inputs_hash").value(config::hash_string(design.inputs_hash));
    j.end();
    std::printf("%s\n", j.str().c_str());
  } else {
    std::printf(
        "RR-DMJLS design %s: %s after %d iterations (relative change %.3g, tolerance %.3g)\n",
        args.config.c_str(), sol.converged ? "converged" : "NOT converged", sol.iterations,
        sol.final_change, design.problem.tolerance);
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
      args.json);
}

}  // namespace seactl::apps
