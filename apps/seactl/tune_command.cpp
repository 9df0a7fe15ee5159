// seactl design tune: the gains the tuning rules give a rotary joint and payload, and the
// robustness of both loops (crossovers, phase margin, Ms), continuous and as the rig samples
// them; and where over the rules' box Ms < 1.4 holds. Parsing and printing only.
#include <algorithm>
#include <cstdio>
#include <string>

#include "commands.h"
#include "json_writer.h"
#include "output_file.h"
#include "seactl/config/rotary_identification_file.h"
#include "seactl/config/rotary_joint.h"
#include "seactl/config/run_config.h"
#include "seactl/control/sea_loop_analysis.h"

namespace seactl::apps {
namespace {

constexpr OutputKind kTuneKind{"\"design\":\"tune\"", true,
                               "a tuning report of `seactl design tune`"};

void margins_json(JsonWriter& j, const char* key, const LoopMargins& m) {
  j.key(key).object();
  j.key("crossovers_rad_s").array();
  for (double w : m.crossovers) j.value(w);
  j.end_array();
  j.key("phase_margin_deg").value(m.phase_margin_deg);
  j.key("ms").value(m.max_sensitivity).key("ms_frequency_rad_s").value(m.ms_frequency);
  j.key("ms_below_1_4").value(m.max_sensitivity < 1.4);
  j.end_object();
}

void margins_text(const char* label, const LoopMargins& m) {
  std::string wc;
  for (double w : m.crossovers) {
    char b[32];
    std::snprintf(b, sizeof b, "%s%.2f", wc.empty() ? "" : ", ", w);
    wc += b;
  }
  std::printf("  %-26s crossover(s) %s rad/s, PM %.1f deg, Ms %.3f at %.1f rad/s%s\n", label,
              wc.c_str(), m.phase_margin_deg, m.max_sensitivity, m.ms_frequency,
              m.max_sensitivity < 1.4 ? "" : "  (Ms >= 1.4)");
}

}  // namespace

int design_tune(const Args& args) {
  if (!expect_options(args, {"payload", "box", "identified"})) return kExitBadInput;
  if (const std::string* p = args.option("payload"); p && p->empty()) {
    return bad_input("--payload needs a file");
  }
  if (const std::string* p = args.option("identified"); p && p->empty()) {
    return bad_input("--identified needs the file `seactl identify --out` wrote");
  }
  if (args.option("payload") && args.option("identified")) {
    return bad_input(
        "--payload and --identified both give J_l: the identification measured the payload "
        "mounted, so it takes the payload file's place");
  }
  const std::optional<std::uint64_t> box = integer_option(args, "box", 5, 2, 21);
  if (!box) return kExitBadInput;
  const std::string file =
      !args.config.empty() ? args.config : shipped_config_dir() + "/fourbythree/run_default.yaml";
  config::RunConfig rc;
  double jl = 0.0, spring_damping = 0.0, jm = 0.0, fm = 0.0;
  std::string payload_name;
  try {
    rc = config::load_run_config(file);
    print_config_warnings(rc);
    if (!rc.rotary || rc.controller_type() != ControllerType::kCascade) {
      return bad_input(file +
                       ": expected a rotary-joint run file whose controller.type is cascade");
    }
    say_run_file(args, file, "cascade");
    jl = rc.rotary->link_inertia;
    spring_damping = rc.rotary->joint.spring_damping;
    jm = rc.rotary->joint.motor_inertia;
    fm = rc.rotary->joint.motor_viscous;
    payload_name = rc.rotary->payload.name;
    if (const std::string* p = args.option("payload")) {
      const Payload pl = config::load_payload(*p);
      jl = rc.rotary->urdf_joint.child_axis_inertia + pl.axis_inertia;
      payload_name = pl.name;
    }
    if (const std::string* p = args.option("identified")) {
      // The link as measured, its payload mounted: J_l and the spring's damping h in place of
      // the payload file's and the joint file's (issue 21, item 2).
      const config::RotaryIdentificationFile id =
          config::load_rotary_identification(*p, rc.rotary->joint);
      jl = id.link_inertia.value;
      spring_damping = id.spring_damping.value;
      payload_name = id.payload + " (identified)";
      if (id.has_motor) {
        // The motor's inertia and viscous friction as measured too (the rules' J_l / J_m,
        // f_m / k w_n, w_n = sqrt(k / J_m)); its Coulomb friction is no term of the rules.
        jm = id.motor_inertia.value;
        fm = id.motor_viscous.value;
      }
      if (!args.json) {
        std::printf(
            "from the identification %s: J_l %.4f +- %.4f kg m^2 (the run file's %.4f), h %.3f "
            "+- %.3f N m s/rad (the joint file's %.3f)\n",
            p->c_str(), id.link_inertia.value, id.link_inertia.ci95, rc.rotary->link_inertia,
            id.spring_damping.value, id.spring_damping.ci95, rc.rotary->joint.spring_damping);
        if (id.has_motor) {
          std::printf(
              "  and the motor: J_m %.4f +- %.4f kg m^2 (the joint file's %.4f), f_m %.3f +- %.3f "
              "N m s/rad (%.3f); C_m %.3f +- %.3f N m is no term of the rules\n",
              id.motor_inertia.value, id.motor_inertia.ci95, rc.rotary->joint.motor_inertia,
              id.motor_viscous.value, id.motor_viscous.ci95, rc.rotary->joint.motor_viscous,
              id.motor_coulomb.value, id.motor_coulomb.ci95);
        }
      }
    }
  } catch (const config::ConfigError& e) {
    return report_config_error(e, e.file(), e.key_path(), args.json);
  }
  std::vector<std::filesystem::path> inputs = rc.input_files;
  if (const std::string* p = args.option("payload")) inputs.emplace_back(*p);
  if (const std::string* p = args.option("identified")) inputs.emplace_back(*p);
  if (const int e = check_output_file(args.out, inputs, kTuneKind)) return e;
  const RotaryJoint& jt = rc.rotary->joint;
  const RotaryJointLinearModel m{jm, jl, fm, jt.spring_stiffness, spring_damping};
  const int wdv = rc.controller.rotary.cascade.velocity_crossover;
  LoopSampling sampling;
  sampling.sampled = true;
  sampling.sample_time = rc.sample_time();
  sampling.delay_samples = 1;
  sampling.velocity_cutoff = rc.controller.rotary.velocity_cutoff;
  const CascadeRobustness r = analyse_cascade(m, wdv, sampling);
  if (r.status != TuningStatus::kOk) {
    return bad_input("payload '" + payload_name + "': J_l = " + std::to_string(jl) +
                     " kg m^2: " + std::string(to_string(r.status)));
  }
  const std::vector<BoxPoint> pts = sweep_tuning_box(wdv, static_cast<int>(*box));
  double inner_max = 0.0, outer_max = 0.0;
  std::size_t outer_ok = 0;
  const BoxPoint* worst = nullptr;
  for (const BoxPoint& p : pts) {
    inner_max = std::max(inner_max, p.inner_ms);
    if (p.outer_ms < 1.4) ++outer_ok;
    if (!worst || p.outer_ms > worst->outer_ms) worst = &p;
    outer_max = std::max(outer_max, p.outer_ms);
  }
  const CascadeGains& g = r.gains;
  // --out: the report as --json prints it, the tuned gains with their margins, in a file.
  std::string doc;
  if (args.json || !args.out.empty()) {
    JsonWriter j;
    j.begin().key("design").value(std::string("tune")).key("payload").value(payload_name);
    j.key("link_inertia_kg_m2")
        .value(jl)
        .key("velocity_crossover_hat")
        .value(static_cast<long long>(wdv));
    j.key("reduced").object();
    j.key("link_inertia")
        .value(g.joint.link_inertia)
        .key("motor_friction")
        .value(g.joint.motor_friction);
    j.key("spring_damping")
        .value(g.joint.spring_damping)
        .key("natural_frequency_rad_s")
        .value(g.joint.natural_frequency);
    j.key("kp_v").value(g.reduced.kp_v).key("ki_v").value(g.reduced.ki_v);
    j.key("kp_p").value(g.reduced.kp_p).key("kd_p").value(g.reduced.kd_p);
    j.key("tf_p").value(g.reduced.tf_p).end_object();
    j.key("gains").object();
    j.key("kp_v_nm_s_rad").value(g.kp_v).key("ki_v_nm_rad").value(g.ki_v);
    j.key("kp_p_1_s").value(g.kp_p).key("kd_p").value(g.kd_p).key("tf_p_s").value(g.tf_p);
    j.end_object();
    j.key("continuous").object();
    margins_json(j, "inner", r.inner);
    margins_json(j, "outer", r.outer);
    j.end_object();
    j.key("sampled").object();
    j.key("sample_time_s").value(sampling.sample_time).key("delay_samples").value(1LL);
    j.key("velocity_cutoff_hz").value(sampling.velocity_cutoff);
    margins_json(j, "inner", r.inner_sampled);
    margins_json(j, "outer", r.outer_sampled);
    j.end_object();
    j.key("box").object();
    j.key("points").value(static_cast<long long>(pts.size()));
    j.key("inner_ms_max").value(inner_max).key("outer_ms_max").value(outer_max);
    j.key("outer_points_ms_below_1_4").value(static_cast<long long>(outer_ok));
    if (worst) {
      j.key("outer_worst").object();
      j.key("link_inertia")
          .value(worst->link_inertia)
          .key("motor_friction")
          .value(worst->motor_friction);
      j.key("spring_damping").value(worst->spring_damping).key("ms").value(worst->outer_ms);
      j.end_object();
    }
    j.end_object();
    j.key("ok").value(true).end();
    doc = j.str() + "\n";
  }
  if (args.json) {
    std::fputs(doc.c_str(), stdout);
    return write_output_file(args.out, doc, true, inputs, kTuneKind);
  }
  std::printf(
      "tuning rules for %s, payload '%s' (J_l %.3f kg m^2, J_l-hat %.4f, f_m-hat %.4f, "
      "h-hat %.4f), w_dv-hat %d = %.2f rad/s:\n",
      jt.name.c_str(), payload_name.c_str(), jl, g.joint.link_inertia, g.joint.motor_friction,
      g.joint.spring_damping, wdv, wdv * g.joint.natural_frequency);
  std::printf(
      "  PI: K_p,v %.3f N m s/rad, K_i,v %.2f N m/rad   PD: K_p,p %.4f 1/s, K_d,p %.5f, "
      "T_f,p %.5f s\n",
      g.kp_v, g.ki_v, g.kp_p, g.kd_p, g.tf_p);
  margins_text("inner, continuous", r.inner);
  margins_text("outer, continuous", r.outer);
  margins_text("inner, 1 kHz + 1 sample", r.inner_sampled);
  margins_text("outer, 1 kHz + 1 sample", r.outer_sampled);
  std::printf(
      "  box (%zu points, continuous): inner Ms max %.3f; outer Ms max %.3f, < 1.4 at "
      "%zu of %zu points",
      pts.size(), inner_max, outer_max, outer_ok, pts.size());
  if (worst) {
    std::printf(" (worst at J_l-hat %.2f, f_m-hat %.2f, h-hat %.2f)", worst->link_inertia,
                worst->motor_friction, worst->spring_damping);
  }
  std::printf("\n");
  return write_output_file(args.out, doc, false, inputs, kTuneKind);
}

}  // namespace seactl::apps
