// seactl design rrdmjls: the offline gain-table design (Eqs. 41-46).
#include <cstdio>

#include "commands.h"
#include "json_writer.h"
#include "output_file.h"
#include "seactl/config/rrdmjls_design_config.h"
#include "seactl/config/rrdmjls_gain_table_file.h"
#include "seactl/control/mjls_stability.h"

namespace seactl::apps {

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
  const bool stable = st.reduced_radius < 1.0;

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
  return write_output_file(args.out, config::rrdmjls_gain_table_yaml(design, sol, st), args.json);
}

}  // namespace seactl::apps
