// seactl design hinf --c2d: exact ZOH discretization of a continuous H-infinity controller.
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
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
namespace {

constexpr OutputKind kFilterKind{"kind: discrete_filter", false, "a discrete filter"};
/// The discretization against the partial-fraction ZOH of K_c(s) (itself rounded: residues of
/// close poles): the shipped controllers agree to 1.3e-5 (hinf_rig, order 7) or better; 1e-3
/// is a broken discretization, not rounding (den [1, 1e40] gives 1.6e4).
constexpr double kMaxRelativeError = 1e-3;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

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
  const std::vector<std::filesystem::path> inputs = {args.config};
  if (const int e = check_output_file(args.out, inputs, kFilterKind)) return e;
  StateSpace disc;
  try {
    disc = c2d_zoh(realize(c.tf), ts);
  } catch (const std::exception& e) {  // the load realized it; kept so the two cannot drift
    return bad_input(args.config + ": cannot discretize the controller: " + e.what());
  }
  // Check: the discrete filter equals the sampled-data response of K_c(s) under a ZOH.
  double worst = 0.0;
  for (double f : {0.01, 0.1, 1.0, 10.0, 100.0, 400.0}) {
    const double w = 2.0 * std::numbers::pi * f;
    const std::complex<double> ref = c.tf.zoh_response_by_residues(w, ts);
    const double err = std::abs(discrete_response(disc, w, ts) - ref) / std::abs(ref);
    worst = std::isnan(err) || std::isnan(worst) ? kNaN : std::max(worst, err);
  }
  const bool finite =
      disc.a.allFinite() && disc.b.allFinite() && disc.c.allFinite() && std::isfinite(disc.d);
  double max_pole = kNaN;
  if (finite) {
    const Eigen::VectorXcd poles = disc.a.eigenvalues();
    max_pole = 0.0;
    for (Eigen::Index i = 0; i < poles.size(); ++i) {
      max_pole = std::max(max_pole, std::abs(poles(i)));
    }
  }
  const double dc_check = std::abs(discrete_response(disc, 2.0 * std::numbers::pi * 0.01, ts));
  // The self-check: a filter that does not match its controller, or that the runtime would
  // refuse (a pole outside the unit circle), is not written (issue 22: den [1, 1e308] wrote
  // c = -6.2e307 with a relative error of 1.6e4 and exited 0).
  std::string refused;
  char why[256];
  if (!finite) {
    refused = "the discrete filter is not finite (the controller's coefficients overflow it)";
  } else if (!(worst <= kMaxRelativeError)) {
    std::snprintf(why, sizeof why,
                  "the discrete filter does not match the ZOH of the controller: worst "
                  "relative error %.3g (at most %g expected)",
                  worst, kMaxRelativeError);
    refused = why;
  } else if (!(max_pole <= 1.0 + 1e-9)) {
    std::snprintf(why, sizeof why,
                  "the discrete filter has a pole of modulus %.9g outside the unit circle "
                  "(the runtime refuses it)",
                  max_pole);
    refused = why;
  }
  if (args.json) {
    JsonWriter j;
    j.begin()
        .key("ok")
        .value(refused.empty())
        .key("name")
        .value(c.name)
        .key("order")
        .value(static_cast<long long>(disc.a.rows()));
    j.key("sample_time").value(ts).key("max_pole_modulus").value(max_pole);
    j.key("gain_at_0_01_hz").value(dc_check).key("worst_relative_error_vs_sampled").value(worst);
    if (!refused.empty()) j.key("error").value(refused);
    j.key("out").value(args.out).end();
    std::printf("%s\n", j.str().c_str());
  } else {
    std::printf(
        "%s: order %ld, T_s = %g s; max |pole| %.9f; |K| at 0.01 Hz %.6g; discrete vs "
        "partial-fraction ZOH of K_c(s): worst relative error %.2e\n",
        c.name.c_str(), static_cast<long>(disc.a.rows()), ts, max_pole, dc_check, worst);
  }
  if (!refused.empty()) {
    std::fprintf(stderr, "seactl: %s: %s; no filter written\n", args.config.c_str(),
                 refused.c_str());
    return kExitBadInput;
  }
  // The filter names its source relative to itself, so the pair can move together.
  std::error_code ec;
  const std::filesystem::path base =
      args.out.empty() ? std::filesystem::current_path(ec) : output_target(args.out).parent_path();
  const std::string source =
      std::filesystem::proximate(std::filesystem::absolute(args.config, ec), base, ec).string();
  return write_output_file(args.out, config::discrete_filter_yaml(c, source, disc, ts), args.json,
                           inputs, kFilterKind);
}

}  // namespace seactl::apps
