#include "seactl/config/identification_file.h"

#include <cmath>
#include <cstdio>

#include "seactl/config/config_node.h"
#include "seactl/config/config_trace.h"
#include "seactl/config/input_file.h"
#include "seactl/config/number_text.h"
#include "seactl/config/rotary_identification_file.h"
#include "seactl/config/rrdmjls_design_config.h"

namespace seactl::config {
namespace {

/// A `{value: x, ci95: h}` pair: x in `range`, 0 <= h. Where `away_from_zero`, the interval's
/// half-width is below |x| (a gain or a stiffness whose interval holds zero measured nothing).
identification::Estimate estimate(const Node& parent, std::string_view key, const Range& range,
                                  bool away_from_zero = true) {
  const Node e = parent.at(key);
  e.expect_keys({"value", "ci95"});
  identification::Estimate out;
  out.value = e.number("value", range);
  out.ci95 = away_from_zero
                 ? e.number("ci95", Range{0.0, std::abs(out.value), true, false,
                                          range.unit + ", below |value| (an interval that holds "
                                                       "0 measured nothing)"})
                 : e.number("ci95", Range::non_negative(range.unit));
  return out;
}

}  // namespace

SrparIdentificationFile load_srpar_identification(const std::filesystem::path& file,
                                                  const SrparPlatform& platform) {
  const std::string text = read_input_file(file, "identification");
  const Node root = Node::parse(text, file.string());
  root.choice("kind", {"seactl_identification"});
  // The rig before the keys: the other rig's file is refused for its rig, not for a key.
  root.choice("rig", {"srpar"});
  root.expect_keys({"kind", "rig", "run_file", "config_hash", "backend", "sample_time",
                    "excitation", "small_signal", "drive", "motor_load", "noise",
                    "velocity_response"});
  SrparIdentificationFile id;
  id.file = file;
  InputsHash h;
  h.add(text);
  id.content_hash = hash_string(h.value());
  id.backend = root.choice("backend", {"sim", "epos"});
  id.sample_time = root.number("sample_time", Range::positive("s"));
  if (std::abs(id.sample_time - platform.sample_time) > 1e-12 * platform.sample_time) {
    root.at("sample_time")
        .fail_expected(short_text(platform.sample_time) +
                       " s, the platform's sample time (an identification at another rate "
                       "counts its delay in other samples)");
  }
  const Node d = root.at("drive");
  d.expect_keys({"gain", "delay", "natural_frequency", "damping", "bandwidth", "peak",
                 "equivalent_delay", "equivalent_delay_samples", "transport_samples",
                 "drive_delay_samples", "fit_rms_relative_error", "fit_max_relative_error"});
  id.drive_gain = estimate(d, "gain", Range{0.1, 10.0, true, true, "-"});
  const double nyquist = 0.5 / id.sample_time;
  const identification::Estimate tau = estimate(d, "delay", Range::closed(0.0, 0.1, "s"), false);
  const identification::Estimate fn =
      estimate(d, "natural_frequency", Range{0.1, 100.0 * nyquist, true, true, "Hz"});
  const identification::Estimate zeta = estimate(d, "damping", Range::closed(0.01, 100.0, "-"));
  id.drive = {id.drive_gain.value, tau.value, fn.value, zeta.value};
  id.equivalent_delay = estimate(d, "equivalent_delay", Range::closed(0.0, 0.1, "s"));
  // The file's equivalent delay is the model's tau + 2 zeta / w_n: a file whose numbers do not
  // hold together was edited by hand.
  if (std::abs(id.drive.equivalent_delay() - id.equivalent_delay.value) >
      1e-4 * id.equivalent_delay.value + 1e-9) {
    d.at("equivalent_delay")
        .at("value")
        .fail_expected(short_text(id.drive.equivalent_delay()) +
                       " s, the fitted model's tau + 2 zeta / w_n (the file's numbers differ: "
                       "identify the rig again rather than editing the file)");
  }
  id.transport_samples = static_cast<int>(d.integer("transport_samples", 0, 4));
  id.drive_delay_samples = static_cast<int>(d.integer("drive_delay_samples", 0, 20));
  const int split =
      drive_delay_split(id.equivalent_delay.value / id.sample_time, id.transport_samples);
  if (split != id.drive_delay_samples) {
    d.at("drive_delay_samples")
        .fail_expected(std::to_string(split) +
                       ", the equivalent delay in samples less a half and the transport, "
                       "rounded");
  }
  const Node ml = root.at("motor_load");
  ml.expect_keys({"spring_stiffness", "inertia", "damping", "fit_rms_relative_error"});
  id.spring_stiffness = estimate(ml, "spring_stiffness", Range::closed(1e3, 1e7, "N/m"));
  const Node nz = root.at("noise");
  nz.expect_keys({"spring_force", "motor_velocity", "current"});
  id.force_noise = nz.number("spring_force", Range::closed(0.0, 1e3, "N rms"));
  // The lines: [f, re, im, se, model re, model im]; the design holds its model against them.
  const Node vr = root.at("velocity_response");
  vr.expect_sequence();
  if (vr.size() < 4) vr.fail_expected("at least 4 measured lines");
  const Eigen::MatrixXd lines = root.matrix(
      "velocity_response", static_cast<Eigen::Index>(vr.size()), 6, Range::closed(-1e6, 1e6, "-"));
  double last = 0.0;
  for (Eigen::Index i = 0; i < lines.rows(); ++i) {
    if (!(lines(i, 0) > last) || !(lines(i, 0) < nyquist)) {
      vr[static_cast<std::size_t>(i)][0].fail_expected(
          "a frequency above the line before and below the Nyquist frequency, in Hz");
    }
    last = lines(i, 0);
    id.velocity_lines.push_back({lines(i, 0), {lines(i, 1), lines(i, 2)}});
  }
  return id;
}

int drive_delay_split(double equivalent_delay_samples, int transport_samples) {
  const int total = static_cast<int>(std::lround(equivalent_delay_samples - 0.5));
  return std::max(total, transport_samples) - transport_samples;
}

SrparPlatform identified_platform(const SrparPlatform& platform, const SrparIdentificationFile& id,
                                  const std::string& platform_file) {
  SrparPlatform p = platform;
  p.spring_stiffness = id.spring_stiffness.value;
  if (!platform_file.empty()) {
    ConfigTrace::supersede(platform_file, "spring.stiffness",
                           "the identification " + id.file.string() + " measured " +
                               std::to_string(std::lround(id.spring_stiffness.value)) + " N/m");
  }
  return p;
}

RotaryIdentificationFile load_rotary_identification(const std::filesystem::path& file,
                                                    const RotaryJoint& joint) {
  const std::string text = read_input_file(file, "identification");
  const Node root = Node::parse(text, file.string());
  root.choice("kind", {"seactl_identification"});
  root.choice("rig", {"fourbythree_joint"});  // before the keys, as the SRPAR's
  root.expect_keys({"kind", "rig", "run_file", "config_hash", "backend", "sample_time",
                    "excitation", "small_signal", "payload", "link", "motor"});
  root.choice("backend", {"sim", "epos"});
  const double ts = root.number("sample_time", Range::positive("s"));
  if (std::abs(ts - joint.sample_time) > 1e-12 * joint.sample_time) {
    root.at("sample_time")
        .fail_expected(short_text(joint.sample_time) + " s, the joint's sample time");
  }
  RotaryIdentificationFile id;
  id.file = file;
  const Node p = root.at("payload");
  p.expect_keys({"name", "file_link_inertia"});
  id.payload = p.string("name");
  const Node l = root.at("link");
  l.expect_keys({"inertia", "spring_damping", "backlash", "residual_share"});
  // The tuning rules' box of Ghidini et al. spans J_l 0.65-1.5 kg m^2; a link of 0.01-100 is
  // what a joint of this kind can carry at all (the rules' own check comes after).
  id.link_inertia = estimate(l, "inertia", Range::closed(0.01, 100.0, "kg m^2"));
  id.spring_damping = estimate(l, "spring_damping", Range::closed(0.0, 1e4, "N m s/rad"), false);
  id.backlash = estimate(l, "backlash", Range::closed(0.0, 0.5, "rad"), false);
  if (root.has("motor")) {
    const Node mo = root.at("motor");
    mo.expect_keys({"inertia", "viscous_friction", "coulomb_friction", "residual_share"});
    // The motor's side at the link: the joint file's ranges (rotary_joint.cpp).
    id.motor_inertia = estimate(mo, "inertia", Range::closed(1e-3, 100.0, "kg m^2"));
    id.motor_viscous =
        estimate(mo, "viscous_friction", Range::closed(0.0, 500.0, "N m s/rad"), false);
    id.motor_coulomb = estimate(mo, "coulomb_friction", Range::closed(0.0, 500.0, "N m"), false);
    id.has_motor = true;
  }
  return id;
}

}  // namespace seactl::config
