// seactl design hinf --c2d: exact ZOH discretization of a continuous H-infinity controller.
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <optional>

#include "commands.h"
#include "json_writer.h"
#include "output_file.h"
#include "seactl/config/config_error.h"
#include "seactl/config/discrete_filter_file.h"
#include "seactl/control/discrete_filter.h"
#include "seactl/model/state_space.h"

namespace seactl::apps {

int design_hinf(const Args& args) {
  if (!args.c2d) {
    std::fprintf(stderr,
                 "seactl: 'design hinf' discretizes a continuous controller: pass --c2d "
                 "(the synthesis itself is tools/hinf/hinf_synthesis.py)\n");
    return kExitBadInput;
  }
  if (args.config.empty()) {
    std::fprintf(stderr, "seactl: 'design hinf --c2d' needs --config CONTINUOUS.yaml\n");
    return kExitBadInput;
  }
  if (!expect_options(args, {"sample-time"})) return kExitBadInput;
  const std::optional<double> sample_time =
      number_option(args, "sample-time", 1e-3, 1e-6, 1.0, "s");
  if (!sample_time) return kExitBadInput;
  const double ts = *sample_time;
  config::ContinuousControllerFile c;
  try {
    c = config::load_continuous_controller(args.config);
  } catch (const config::ConfigError& e) {
    return report_config_error(e, e.file(), e.key_path(), args.json);
  }
  const StateSpace cont = realize(c.tf);
  const StateSpace disc = c2d_zoh(cont, ts);
  // Check: the discrete filter equals the sampled-data response of K_c(s) under a ZOH.
  double worst = 0.0;
  for (double f : {0.01, 0.1, 1.0, 10.0, 100.0, 400.0}) {
    const double w = 2.0 * std::numbers::pi * f;
    const std::complex<double> ref = c.tf.zoh_response_by_residues(w, ts);
    worst = std::max(worst, std::abs(discrete_response(disc, w, ts) - ref) / std::abs(ref));
  }
  const Eigen::VectorXcd poles = disc.a.eigenvalues();
  double max_pole = 0.0;
  for (Eigen::Index i = 0; i < poles.size(); ++i) max_pole = std::max(max_pole, std::abs(poles(i)));
  const double dc_check = std::abs(discrete_response(disc, 2.0 * std::numbers::pi * 0.01, ts));
  if (args.json) {
    JsonWriter j;
    j.begin().key("ok").value(true).key("name").value(c.name).key("order").value(
        static_cast<long long>(disc.a.rows()));
    j.key("sample_time").value(ts).key("max_pole_modulus").value(max_pole);
    j.key("gain_at_0_01_hz").value(dc_check).key("worst_relative_error_vs_sampled").value(worst);
    j.key("out").value(args.out).end();
    std::printf("%s\n", j.str().c_str());
  } else {
    std::printf(
        "%s: order %ld, T_s = %g s; max |pole| %.9f; |K| at 0.01 Hz %.6g; discrete vs "
        "partial-fraction ZOH of K_c(s): worst relative error %.2e\n",
        c.name.c_str(), static_cast<long>(disc.a.rows()), ts, max_pole, dc_check, worst);
  }
  // The filter names its source relative to itself, so the pair can move together.
  std::error_code ec;
  const std::filesystem::path base = args.out.empty()
                                         ? std::filesystem::current_path(ec)
                                         : std::filesystem::absolute(args.out, ec).parent_path();
  const std::string source =
      std::filesystem::proximate(std::filesystem::absolute(args.config, ec), base, ec).string();
  return write_output_file(args.out, config::discrete_filter_yaml(c, source, disc, ts), args.json);
}

}  // namespace seactl::apps
