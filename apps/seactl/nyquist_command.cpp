// seactl experiment nyquist: the Nyquist curves of the rotary joint's inner and outer loops over
// the tuning rules' box and for the tested joint (Figs. 6 and 7 of Ghidini et al.), with Ms.
// Parsing and printing only; tools/report/plot_nyquist.py draws them.
#include <cstdio>
#include <optional>
#include <string>

#include "commands.h"
#include "json_writer.h"
#include "output_file.h"
#include "seactl/config/run_config.h"
#include "seactl/experiments/nyquist_curves.h"

namespace seactl::apps {
namespace {

constexpr OutputKind kCurvesKind{"\"experiment\":\"nyquist\"", true,
                                 "Nyquist curves of `seactl experiment nyquist`"};

void curves_json(JsonWriter& j, const char* key, const std::vector<experiments::NyquistCurve>& cs) {
  j.key(key).array();
  for (const experiments::NyquistCurve& c : cs) {
    j.object().key("link_inertia").value(c.link_inertia);
    j.key("motor_friction").value(c.motor_friction).key("spring_damping").value(c.spring_damping);
    j.key("tested_joint").value(c.tested_joint).key("ms").value(c.ms);
    j.key("w").array();
    for (double w : c.frequency) j.value(w);
    j.end_array().key("re").array();
    for (const auto& l : c.loop) j.value(l.real());
    j.end_array().key("im").array();
    for (const auto& l : c.loop) j.value(l.imag());
    j.end_array().end_object();
  }
  j.end_array();
}

}  // namespace

int experiment_nyquist(const Args& args) {
  if (!expect_options(args, {"velocity-crossover", "box", "points"})) return kExitBadInput;
  const std::optional<std::uint64_t> wdv = integer_option(args, "velocity-crossover", 10, 3, 10);
  const std::optional<std::uint64_t> box = integer_option(args, "box", 3, 1, 9);
  const std::optional<std::uint64_t> points = integer_option(args, "points", 400, 10, 20000);
  if (!wdv || !box || !points) return kExitBadInput;
  const std::string file =
      !args.config.empty() ? args.config : shipped_config_dir() + "/fourbythree/run_default.yaml";
  config::RunConfig rc;
  try {
    rc = config::load_run_config(file);
    print_config_warnings(rc);
  } catch (const config::ConfigError& e) {
    return report_config_error(e, e.file(), e.key_path(), args.json);
  }
  if (!rc.rotary) return bad_input(file + ": expected a rotary-joint run file");
  say_run_file(args, file, std::string(to_string(rc.controller_type())));
  if (const int e = check_output_file(args.out, rc.input_files, kCurvesKind)) return e;
  const RotaryJoint& jt = rc.rotary->joint;
  const RotaryJointLinearModel tested{jt.motor_inertia, rc.rotary->link_inertia, jt.motor_viscous,
                                      jt.spring_stiffness, jt.spring_damping};
  const experiments::NyquistReport r = experiments::nyquist_curves(
      static_cast<int>(*wdv), static_cast<int>(*box), tested, static_cast<std::size_t>(*points));
  // --out: the curves as --json prints them (the document tools/report plots), in a file.
  std::string doc;
  if (args.json || !args.out.empty()) {
    JsonWriter j;
    j.begin().key("experiment").value("nyquist");
    j.key("velocity_crossover").value(static_cast<long long>(r.velocity_crossover));
    j.key("position_crossover").value(1.0).key("ms_circle").value(1.4);
    j.key("max_inner_ms").value(r.max_inner_ms).key("max_outer_ms").value(r.max_outer_ms);
    j.key("tested_payload").value(rc.rotary->payload.name);
    curves_json(j, "inner", r.inner);
    curves_json(j, "outer", r.outer);
    j.key("ok").value(true).end();
    doc = j.str() + "\n";
  }
  if (args.json) {
    std::fputs(doc.c_str(), stdout);
    return write_output_file(args.out, doc, true, rc.input_files, kCurvesKind);
  }
  std::printf(
      "Nyquist curves, reduced units, w_dv-hat = %d, w_dp-hat = 1 (Figs. 6, 7 of Ghidini et al.)\n",
      r.velocity_crossover);
  std::printf("  %zu joints of the box (%llu per axis) + the tested joint; Ms circle 1.4\n",
              r.inner.size() - 1, static_cast<unsigned long long>(*box));
  std::printf("  inner loop (motor velocity):  max Ms %.3f%s\n", r.max_inner_ms,
              r.max_inner_ms < 1.4 ? "" : "  (>= 1.4)");
  std::printf("  outer loop (link position):   max Ms %.3f%s\n", r.max_outer_ms,
              r.max_outer_ms < 1.4 ? "" : "  (>= 1.4)");
  for (std::size_t i = 0; i < r.inner.size(); ++i) {
    if (!r.inner[i].tested_joint) continue;
    std::printf(
        "  the run file's joint, payload '%s' (J_l %.3f, f_m %.3f, h %.3f reduced): Ms %.3f "
        "inner, %.3f outer\n",
        rc.rotary->payload.name.c_str(), r.inner[i].link_inertia, r.inner[i].motor_friction,
        r.inner[i].spring_damping, r.inner[i].ms, r.outer[i].ms);
  }
  return write_output_file(args.out, doc, false, rc.input_files, kCurvesKind);
}

}  // namespace seactl::apps
