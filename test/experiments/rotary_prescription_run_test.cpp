// The rotary joint's task prescription (issue 22, item 2) on the simulated joint: no shipped
// run and no trapezoid experiment (every payload of Table 11, gains scheduled and frozen) trips
// its limits; the margins are printed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "seactl/config/run_config.h"
#include "seactl/experiments/srpar_experiments.h"
#include "seactl/experiments/trapezoid_experiment.h"
#include "seactl/hal/backends.h"
#include "seactl/loop/loop_observer.h"
#include "seactl/loop/supervisor.h"
#include "seactl/run/run_session.h"

namespace seactl::experiments {
namespace {

constexpr std::uint32_t kPrescriptionFaults =
    loop::kFaultRangeOfMotion | loop::kFaultInteractionTorque | loop::kFaultAnkleSpeed;

/// What the supervisor's prescription checks see while the law runs: the estimator's link
/// angle and speed, the measured spring torque.
class TaskPeaks final : public loop::LoopObserver {
 public:
  void on_cycle(const loop::CycleRecord& r) noexcept override {
    if (!r.controlled) return;
    angle_min = std::min(angle_min, r.control.angle);
    angle_max = std::max(angle_max, r.control.angle);
    speed = std::max(speed, std::abs(r.control.velocity));
    torque = std::max(torque, std::abs(r.control.spring_force));
  }
  double angle_min = 0.0, angle_max = 0.0, speed = 0.0, torque = 0.0;
};

void expect_inside(const char* what, const config::RunConfig& rc, const TaskPeaks& p,
                   std::uint32_t faults, const std::string& supervisor) {
  const config::RotaryPrescription& rx = rc.rotary->prescription;
  std::printf(
      "[ measured ] %-34s angle [%.3f, %.3f] of [%.2f, %.2f] rad, speed %.3f of %.2f rad/s, "
      "spring torque %.2f of %.1f N m: %s\n",
      what, p.angle_min, p.angle_max, rx.angle_lower, rx.angle_upper, p.speed, rx.max_link_speed,
      p.torque, rx.max_spring_torque, supervisor.c_str());
  EXPECT_EQ(faults & kPrescriptionFaults, 0u) << what << ": " << supervisor;
  EXPECT_GT(p.angle_min, rx.angle_lower) << what;
  EXPECT_LT(p.angle_max, rx.angle_upper) << what;
  EXPECT_LT(p.speed, rx.max_link_speed) << what;
  EXPECT_LT(p.torque, rx.max_spring_torque) << what;
}

TEST(TaskPrescriptionOnTheRotaryJoint, NoShippedRunOrTrapezoidTripsIt) {
  int runs = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(SEACTL_CONFIG_DIR) + "/fourbythree")) {
    const std::string name = e.path().filename().string();
    if (!name.starts_with("run_") || e.path().extension() != ".yaml") continue;
    config::RunConfig rc = config::load_run_config(e.path());
    if (rc.backend != config::BackendKind::kSim) continue;
    prepare_experiment(rc, "task_prescription_" + e.path().stem().string());
    TaskPeaks p;
    run::RunHooks hooks;
    hooks.observers.push_back(&p);
    const std::unique_ptr<hal::HardwareBackend> hw = hal::make_backend(rc);
    const run::RunSummary s = run::run_session(rc, *hw, hooks);
    expect_inside(name.c_str(), rc, p, s.fault_flags, s.supervisor);
    ++runs;
  }
  EXPECT_GE(runs, 2);  // run_default and run_open_loop
  const config::RunConfig base =
      config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/fourbythree/run_default.yaml");
  for (const char* payload : {"no_payload", "disk_0.5kg", "disk_1kg", "disk_2kg", "disk_5kg"}) {
    for (const bool frozen : {false, true}) {
      TaskPeaks p;
      run::RunHooks hooks;
      hooks.observers.push_back(&p);
      const std::filesystem::path file =
          std::string(SEACTL_CONFIG_DIR) + "/fourbythree/payloads/" + payload + ".yaml";
      const TrapezoidReport r = experiment_trapezoid(base, file, frozen, hooks);
      const std::string what =
          std::string("trapezoid ") + payload + (frozen ? " (frozen)" : " (scheduled)");
      expect_inside(what.c_str(), base, p, r.run.fault_flags, r.run.supervisor);
    }
  }
}

}  // namespace
}  // namespace seactl::experiments
