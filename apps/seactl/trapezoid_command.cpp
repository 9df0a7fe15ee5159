// seactl experiment trapezoid: Sec. 4 of Ghidini et al. on the simulated rotary joint, beside
// Table 12. Parsing and printing only.
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "json_writer.h"
#include "seactl/experiments/trapezoid_experiment.h"
#include "summary_print.h"

namespace seactl::apps {
namespace {

/// Table 12 of the paper (hardware): |e|_p [rad], |e|_v [rad/s], c_e [N m], per payload.
struct PaperRow {
  const char* file;
  double ep, ev, ce;
};
constexpr PaperRow kTable12[] = {
    {"payloads/no_payload.yaml", 0.0014, 0.0548, 0.3055},
    {"payloads/disk_0.5kg.yaml", 0.0019, 0.0471, 0.3073},
    {"payloads/disk_1kg.yaml", 0.0018, 0.0720, 0.4243},
    {"payloads/disk_2kg.yaml", 0.0012, 0.0498, 0.3466},
    {"payloads/disk_5kg.yaml", 0.0020, 0.0648, 0.3902},
};

}  // namespace

int experiment_trapezoid(const Args& args) {
  if (!expect_options(args, {"payload"})) return kExitBadInput;
  if (const std::string* p = args.option("payload"); p && p->empty()) {
    return bad_input("--payload needs a file");
  }
  const std::string file =
      !args.config.empty() ? args.config : shipped_config_dir() + "/fourbythree/run_default.yaml";
  config::RunConfig base;
  try {
    base = config::load_run_config(file);
    print_config_warnings(base);
  } catch (const config::ConfigError& e) {
    return report_config_error(e, e.file(), e.key_path(), args.json);
  }
  if (!base.rotary || base.controller_type() != ControllerType::kCascade) {
    return bad_input(file + ": expected a rotary-joint run file whose controller.type is cascade");
  }
  say_run_file(args, file, std::string(to_string(base.controller_type())));
  const std::filesystem::path dir = std::filesystem::path(file).parent_path();
  struct Item {
    std::filesystem::path payload;
    const PaperRow* paper;
  };
  std::vector<Item> items;
  if (const std::string* p = args.option("payload")) {
    items.push_back({*p, nullptr});
    for (const PaperRow& row : kTable12) {
      if (std::filesystem::path(*p).filename() == std::filesystem::path(row.file).filename()) {
        items.back().paper = &row;
      }
    }
  } else {
    for (const PaperRow& row : kTable12) items.push_back({dir / row.file, &row});
  }
  std::vector<experiments::TrapezoidReport> reports;
  for (const Item& it : items) {
    try {
      reports.push_back(experiments::experiment_trapezoid(base, it.payload, args.frozen));
    } catch (const config::ConfigError& e) {
      return report_config_error(e, e.file(), e.key_path(), args.json);
    }
  }
  bool all = true;
  for (const auto& r : reports) all = all && r.completed();
  if (args.json) {
    JsonWriter j;
    j.begin().key("experiment").value(std::string("trapezoid")).key("frozen").value(args.frozen);
    j.key("runs").array();
    for (std::size_t i = 0; i < reports.size(); ++i) {
      const experiments::TrapezoidReport& r = reports[i];
      const experiments::TrapezoidFigures& f = r.figures;
      j.object();
      j.key("payload").value(r.payload).key("link_inertia_kg_m2").value(r.link_inertia);
      j.key("gain_link_inertia_kg_m2").value(r.gain_link_inertia);
      j.key("mean_abs_position_error_rad").value(f.mean_abs_position_error);
      j.key("mean_abs_velocity_error_rad_s").value(f.mean_abs_velocity_error);
      j.key("control_effort_nm").value(f.control_effort);
      j.key("true_mean_abs_position_error_rad").value(f.true_mean_abs_position_error);
      j.key("max_abs_position_error_rad").value(f.max_abs_position_error);
      j.key("rms_torque_nm").value(f.rms_torque).key("max_abs_torque_nm").value(f.max_abs_torque);
      j.key("torque_limit_fraction").value(f.torque_limit_fraction);
      if (items[i].paper) {
        j.key("paper").object();
        j.key("mean_abs_position_error_rad").value(items[i].paper->ep);
        j.key("mean_abs_velocity_error_rad_s").value(items[i].paper->ev);
        j.key("control_effort_nm").value(items[i].paper->ce);
        j.end_object();
      }
      j.key("run").object();
      write_summary_json(j, r.run);
      j.end_object();
      j.key("completed").value(r.completed());
      j.end_object();
    }
    j.end_array();
    j.key("completed").value(all).end();
    std::printf("%s\n", j.str().c_str());
    return all ? kExitOk : kExitFault;
  }
  std::printf(
      "trapezoid 0 -> 1.5708 -> 0 rad, simulated joint 1 (Coulomb friction, backlash), gains %s "
      "(Table 12 of the paper, hardware, in parentheses):\n",
      args.frozen ? "frozen at the no-payload value" : "scheduled for each payload");
  std::printf("  %-12s %7s  %-18s %-18s %-18s %8s %8s %7s\n", "payload", "J_l", "|e|_p [mrad]",
              "|e|_v [rad/s]", "c_e [N m]", "RMS tau", "max tau", "at lim");
  for (std::size_t i = 0; i < reports.size(); ++i) {
    const experiments::TrapezoidReport& r = reports[i];
    const experiments::TrapezoidFigures& f = r.figures;
    const PaperRow* p = items[i].paper;
    char ep[32], ev[32], ce[32];
    std::snprintf(ep, sizeof ep, "%.3f (%.1f)", 1e3 * f.mean_abs_position_error,
                  p ? 1e3 * p->ep : 0.0);
    std::snprintf(ev, sizeof ev, "%.4f (%.4f)", f.mean_abs_velocity_error, p ? p->ev : 0.0);
    std::snprintf(ce, sizeof ce, "%.4f (%.4f)", f.control_effort, p ? p->ce : 0.0);
    std::printf("  %-12s %7.3f  %-18s %-18s %-18s %8.2f %8.2f %6.2f%%%s\n", r.payload.c_str(),
                r.link_inertia, ep, ev, ce, f.rms_torque, f.max_abs_torque,
                100.0 * f.torque_limit_fraction,
                r.completed() ? "" : ("  " + r.run.stop_reason).c_str());
  }
  return all ? kExitOk : kExitFault;
}

}  // namespace seactl::apps
