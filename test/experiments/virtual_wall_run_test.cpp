// The prescription on the simulated SRPAR (issue 22, item 2), closed loop through the run
// session: no shipped run trips the prescription's limits (the margins printed); a patient who
// pushes slowly toward either edge of the range of motion is held by the virtual wall before it,
// where without the wall the same push ends in the range-of-motion fault; and a push harder than
// the wall can hold reaches the edge and ends in the compliant stop that fault asks for.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "seactl/control/virtual_wall.h"
#include "seactl/experiments/srpar_experiments.h"
#include "seactl/loop/loop_observer.h"
#include "seactl/loop/supervisor.h"

namespace seactl::experiments {
namespace {

constexpr std::uint32_t kPrescriptionFaults =
    loop::kFaultRangeOfMotion | loop::kFaultInteractionTorque | loop::kFaultAnkleSpeed;

config::RunConfig load(const std::string& rel) {
  return config::load_run_config(std::string(SEACTL_CONFIG_DIR) + rel);
}

struct Peaks {
  double angle_min = 0.0, angle_max = 0.0, speed = 0.0, torque = 0.0;  // measured
};
Peaks peaks(const SrparRun& r, double jacobian) {
  Peaks p;
  const SrparTrace& t = r.trace;
  for (std::size_t i = 0; i < t.t.size(); ++i) {
    p.angle_min = std::min(p.angle_min, t.ankle_angle[i]);
    p.angle_max = std::max(p.angle_max, t.ankle_angle[i]);
    p.speed = std::max(p.speed, std::abs(t.ankle_velocity[i]));
    p.torque = std::max(p.torque, jacobian * std::abs(t.force[i]));
  }
  return p;
}

TEST(PrescriptionOnTheRig, NoShippedRunTripsIt) {
  int runs = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(SEACTL_CONFIG_DIR) + "/srpar")) {
    const std::string name = e.path().filename().string();
    if (!name.starts_with("run_") || e.path().extension() != ".yaml") continue;
    config::RunConfig rc = load("/srpar/" + name);
    if (rc.backend != config::BackendKind::kSim) continue;
    prepare_experiment(rc, "prescription_" + e.path().stem().string());
    const SrparRun r = record_srpar_run(rc);
    const config::Prescription& rx = rc.srpar->prescription;
    const Peaks p = peaks(r, rc.srpar->platform.jacobian);
    std::printf(
        "[ measured ] %-22s angle [%.3f, %.3f] of [%.2f, %.2f] rad, speed %.3f of %.2f rad/s, "
        "J F_s %.2f of %.1f N m: %s\n",
        name.c_str(), p.angle_min, p.angle_max, rx.angle_lower, rx.angle_upper, p.speed,
        rx.max_ankle_speed, p.torque, rx.max_interaction_torque, r.run.supervisor.c_str());
    EXPECT_EQ(r.run.fault_flags & kPrescriptionFaults, 0u) << name << ": " << r.run.supervisor;
    ++runs;
  }
  EXPECT_GE(runs, 7);  // every shipped SRPAR run of the simulated backend
}

/// run_default with the patient passive throughout (K_h = 20 N m/rad, the limpest of Table 1),
/// no voluntary torque of its own, the trajectory at neutral, and the patient pushing a slow
/// sine of `push` N m (0.1 Hz, quasi-static beside the ~40 rad/s of the ankle on the law's
/// stiffness). tau_h enters as J_l dw_l = J F_s - tau_h - ... (srpar_design_model.h): the
/// positive half-wave (peak at 2.5 s) turns the ankle toward the lower edge, the negative one
/// (7.5 s) toward the upper.
config::RunConfig push_run(double push, bool wall) {
  config::RunConfig rc = load("/srpar/run_default.yaml");
  prepare_experiment(rc, "virtual_wall");
  rc.loop.duration = 10.0;
  rc.sim.mode_switching.type = config::ModeSwitching::Type::kSchedule;
  rc.sim.mode_switching.times = {0.0};
  rc.sim.mode_switching.modes = {OperationMode::kPassive};
  rc.sim.patient_voluntary_torque = false;
  SignalProfile tau;
  tau.type = SignalProfile::Type::kSine;
  tau.amplitude = push;
  tau.frequency = 0.1;
  rc.sim.disturbance_torque = tau;
  SrparControllerParams& p = rc.controller.srpar;
  p.mode_source = ModeSource::kConstant;
  p.initial_mode = OperationMode::kPassive;
  p.impedance.trajectory = SignalProfile{};  // phi_l^d = 0
  if (!wall) p.wall.margin = 0.0;
  return rc;
}

/// The patient's stiffness plus the law's, K_h + K_v [N m/rad].
double ankle_and_law(const config::RunConfig& rc) {
  return rc.controller.srpar.impedance.gains.stiffness +
         rc.srpar->patient.mode(OperationMode::kPassive).stiffness;
}

/// The static angle > 0 where (K_v + K_h) phi - tau_w(phi) = push (bisection): how far a push
/// of that size turns the ankle toward either edge (the range and the wall are symmetric).
double equilibrium(const config::RunConfig& rc, double push) {
  const VirtualWall w(rc.controller.srpar.wall);
  const double k = ankle_and_law(rc);
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (k * mid - w.torque(mid) > push ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

/// The wall's torque as telemetry publishes it (cycle_sample_t.wall_torque), each cycle.
class WallTelemetry final : public loop::LoopObserver {
 public:
  void on_cycle(const loop::CycleRecord& r) noexcept override {
    if (!r.controlled) return;
    min = std::min(min, r.sample.wall_torque);
    max = std::max(max, r.sample.wall_torque);
    if (r.sample.wall_torque != r.control.wall_torque) ++differ;
  }
  double min = 0.0, max = 0.0;
  int differ = 0;
};

TEST(VirtualWallOnTheRig, HoldsAPushBeforeEitherEdgeWhereWithoutItTheRangeFaults) {
  // 12 N m: on K_v + K_h = 35 N m/rad alone the ankle would go to 12 / 35 = 0.343 rad, past the
  // prescribed 0.30; the wall (from 0.22, 80 N m/rad at the edge) holds it at 0.284.
  const double push = 12.0;
  const config::RunConfig rc = push_run(push, true);
  const config::Prescription& rx = rc.srpar->prescription;
  const double jac = rc.srpar->platform.jacobian;
  WallTelemetry wall;
  run::RunHooks hooks;
  hooks.observers.push_back(&wall);
  const SrparRun r = record_srpar_run(rc, hooks);
  const Peaks p = peaks(r, jac);
  const VirtualWall w(rc.controller.srpar.wall);
  const double expected = equilibrium(rc, push);
  std::printf(
      "[ measured ] push +-%.0f N m with the wall: angle [%.4f, %.4f] rad (static +-%.4f), the "
      "wall's torque there %.2f / %.2f N m (local stiffness %.1f N m/rad), J F_s peak %.2f N m "
      "(limit %.0f), speed %.3f rad/s (limit %.1f), oscillation share peak %.3f; %s\n",
      push, p.angle_min, p.angle_max, expected, w.torque(p.angle_min), w.torque(p.angle_max),
      w.stiffness_at(p.angle_max), p.torque, rx.max_interaction_torque, p.speed, rx.max_ankle_speed,
      r.run.watchdog_peaks.oscillation_share, r.run.supervisor.c_str());
  EXPECT_TRUE(r.completed()) << r.run.stop_reason;
  // The first stop is the run's end (the compliant stop after it releases the ankle into a push
  // that goes on: that stop's own faults may follow, and are not the run's).
  EXPECT_EQ(r.run.supervisor, std::string(loop::fault_name(loop::kStopRequested)));
  // Inside the wall's margin on both sides, short of the edges, where the statics put it
  // (within 5 mrad: the force loop's tracking over the rendered 35-115 N m/rad).
  EXPECT_GT(p.angle_max, rx.angle_upper - rx.wall_margin);
  EXPECT_LT(p.angle_max, rx.angle_upper);
  EXPECT_LT(p.angle_min, rx.angle_lower + rx.wall_margin);
  EXPECT_GT(p.angle_min, rx.angle_lower);
  EXPECT_NEAR(p.angle_max, expected, 0.005);
  EXPECT_NEAR(p.angle_min, -expected, 0.005);
  // The torque on the foot at the peak: the law's K_v phi plus the wall's (the push less the
  // patient's own K_h phi), within 0.5 N m.
  const double law = rc.controller.srpar.impedance.gains.stiffness * expected - w.torque(expected);
  EXPECT_NEAR(p.torque, law, 0.5);
  EXPECT_LT(p.torque, rx.max_interaction_torque);
  // Telemetry carries the wall's torque (what the plots and a therapist's log show): the
  // controller's own each cycle, at its extremes the wall's torque at the peak angles (it
  // pushes back: negative toward the upper edge, positive toward the lower).
  std::printf("[ measured ] wall torque in telemetry: [%.2f, %.2f] N m\n", wall.min, wall.max);
  EXPECT_EQ(wall.differ, 0);
  EXPECT_NEAR(wall.min, w.torque(p.angle_max), 0.05 * std::abs(w.torque(p.angle_max)) + 0.05);
  EXPECT_NEAR(wall.max, w.torque(p.angle_min), 0.05 * std::abs(w.torque(p.angle_min)) + 0.05);

  // The same push without the wall: past the edge, the range-of-motion fault and its stop.
  const SrparRun bare = record_srpar_run(push_run(push, false));
  const Peaks q = peaks(bare, jac);
  std::printf(
      "[ measured ] push +-%.0f N m without the wall: angle min %.4f rad; %s at %.3f s, %s\n", push,
      q.angle_min, bare.run.supervisor.c_str(),
      static_cast<double>(bare.run.fault_cycle) * rc.sample_time(),
      std::string(loop::to_string(bare.run.first_stop_kind)).c_str());
  EXPECT_NE(bare.run.supervisor.find(std::string(loop::fault_name(loop::kFaultRangeOfMotion))),
            std::string::npos)
      << bare.run.supervisor;
  EXPECT_EQ(bare.run.first_stop_kind, loop::StopKind::kCompliant);
}

TEST(VirtualWallOnTheRig, APushHarderThanTheWallReachesTheEdgeAndTheCompliantStop) {
  // 25 N m: at the edge the law and the wall give 15 x 0.3 + 3.2 = 7.7 N m, the patient's own
  // stiffness 6 N m: 13.7 N m < 25, so the edge is passed. The first fault is the range of
  // motion's (not the URDF's, not the torque's), and its stop the compliant one.
  const double push = 25.0;
  const config::RunConfig rc = push_run(push, true);
  const SrparRun r = record_srpar_run(rc);
  const Peaks p = peaks(r, rc.srpar->platform.jacobian);
  const double fault_time = static_cast<double>(r.run.fault_cycle) * rc.sample_time();
  std::printf(
      "[ measured ] push +-%.0f N m: %s at %.3f s (first stop %s, done %s; faults 0x%x), angle "
      "min %.4f rad while controlled, J F_s peak %.2f N m\n",
      push, r.run.supervisor.c_str(), fault_time,
      std::string(loop::to_string(r.run.first_stop_kind)).c_str(),
      std::string(loop::to_string(r.run.stop_kind)).c_str(), r.run.fault_flags, p.angle_min,
      p.torque);
  EXPECT_EQ(r.run.outcome, run::RunOutcome::kFault);
  EXPECT_NE(r.run.supervisor.find(std::string(loop::fault_name(loop::kFaultRangeOfMotion))),
            std::string::npos)
      << r.run.supervisor;
  EXPECT_EQ(r.run.first_stop_kind, loop::StopKind::kCompliant);
  // On the rising push: the static angle 0.30 is reached at 25 sin(2 pi 0.1 t) = 13.7 N m,
  // t = 0.92 s; before the push's 2.5 s peak.
  EXPECT_GT(fault_time, 0.5);
  EXPECT_LT(fault_time, 2.5);
  EXPECT_LT(p.angle_min, -0.29);
}

/// The true ankle angle over every cycle, the release and the stop included (SrparTrace keeps
/// only the cycles the law commanded while running).
class TrueAngle final : public loop::LoopObserver {
 public:
  void on_cycle(const loop::CycleRecord& r) noexcept override {
    if (r.truth == nullptr) return;
    min = std::min(min, r.truth->angle);
    max = std::max(max, r.truth->angle);
  }
  double min = 0.0, max = 0.0;
};

TEST(VirtualWallOnTheRig, TheReleaseKeepsTheWallAndTheAnkleInsideTheDevice) {
  // The range-of-motion fault's compliant stop releases the impedance law, not the wall: a
  // patient who keeps pushing is held by the wall and the limp ankle (K_h = 20) short of the
  // URDF's 0.35 rad, and the release ends at rest once the push lets go. K_v = 5 here, so
  // the law's share at the edge (1.5 N m) is small beside what the wall adds past it: the edge
  // is reached at (5 + 20) 0.30 + 3.2 = 10.7 N m; a push of 12 N m is then held where
  // 20 phi + 3.2 + 80 (phi - 0.30) = 12, phi = 0.328 rad (statics, below). Without the wall
  // (margin 0) the same push meets the edge at 7.5 N m and, the law released, nothing but the
  // patient's own 20 N m/rad holds it: past the URDF's limit (12 / 20 = 0.6 rad), the quick stop.
  // The push rises from 0.5 s to 1.5 s, holds, and lets go from 2.2 s to 3.2 s (minimum-jerk
  // blends): the release is at rest after it, within the compliant stop's 3 s timeout.
  const double push = 12.0;
  auto run = [&](bool wall, TrueAngle& angle) {
    config::RunConfig rc = push_run(push, wall);
    rc.controller.srpar.impedance.gains.stiffness = 5.0;
    SignalProfile tau;
    tau.type = SignalProfile::Type::kSteps;
    tau.num_steps = 3;
    tau.step_times = {0.0, 0.5, 2.2};
    tau.step_values = {0.0, push, 0.0};
    tau.transition_time = 1.0;
    rc.sim.disturbance_torque = tau;
    run::RunHooks hooks;
    hooks.observers.push_back(&angle);
    return std::make_pair(rc, record_srpar_run(rc, hooks));
  };
  TrueAngle kept;
  const auto [rc, r] = run(true, kept);
  const double urdf = rc.srpar->ankle.upper;
  const VirtualWall w(rc.controller.srpar.wall);
  const double k_h = rc.srpar->patient.mode(OperationMode::kPassive).stiffness;
  double lo = 0.0, hi = 1.0;  // k_h phi - tau_w(phi) = push, the law released
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (k_h * mid - w.torque(mid) > push ? hi : lo) = mid;
  }
  const double held = 0.5 * (lo + hi);
  std::printf(
      "[ measured ] push %.0f N m, K_v 5, the wall kept in the release: true angle [%.4f, %.4f] "
      "rad (static %.4f, URDF %.2f); %s at %.3f s, first stop %s, done %s, at rest %.3f s after "
      "it%s\n",
      push, kept.min, kept.max, held, urdf, r.run.supervisor.c_str(),
      static_cast<double>(r.run.fault_cycle) * rc.sample_time(),
      std::string(loop::to_string(r.run.first_stop_kind)).c_str(),
      std::string(loop::to_string(r.run.stop_kind)).c_str(), r.run.compliant_release_time,
      r.run.compliant_timed_out ? " (timed out)" : "");
  EXPECT_NE(r.run.fault_flags & loop::kFaultRangeOfMotion, 0u) << r.run.supervisor;
  EXPECT_EQ(r.run.first_stop_kind, loop::StopKind::kCompliant);
  EXPECT_EQ(r.run.fault_flags & loop::kFaultAnkleAngle, 0u) << r.run.supervisor;
  EXPECT_EQ(r.run.stop_kind, loop::StopKind::kCompliant) << "the release ended at rest";
  EXPECT_FALSE(r.run.compliant_timed_out);
  EXPECT_LT(kept.min, -rc.srpar->prescription.angle_upper);  // it did pass the prescribed edge
  EXPECT_GT(kept.min, -urdf);
  // Where the statics hold it, within 10 mrad (the push still rises while the law fades).
  EXPECT_NEAR(kept.min, -held, 0.01);

  TrueAngle bare;
  const auto [rc2, r2] = run(false, bare);
  std::printf("[ measured ] the same without a wall: true angle min %.4f rad; %s, done %s\n",
              bare.min, r2.run.supervisor.c_str(),
              std::string(loop::to_string(r2.run.stop_kind)).c_str());
  EXPECT_NE(r2.run.fault_flags & loop::kFaultAnkleAngle, 0u) << r2.run.supervisor;
  EXPECT_EQ(r2.run.stop_kind, loop::StopKind::kQuick);
}

TEST(VirtualWallOnTheRig, TheStiffnessBoundKeepsTheLoopQuiet) {
  // The loader's bound, K_v + K_w <= K_s J^2 / 3 (96 N m/rad), held 5 mrad inside the edge on
  // the limpest patient: no watchdog trips, the command's power above 50 Hz stays under the
  // oscillation watchdog's share. A wall of 250 N m/rad (K_v + K_w = 265, within the passivity
  // bound K_s J^2 = 288 alone) limit-cycles under the same push and is stopped by that watchdog.
  config::RunConfig rc = push_run(0.0, true);
  const double bound = rc.srpar->platform.spring_stiffness * rc.srpar->platform.jacobian *
                           rc.srpar->platform.jacobian / 3.0 -
                       rc.controller.srpar.impedance.gains.stiffness;
  rc.controller.srpar.wall.stiffness = bound;
  const double hold = rc.srpar->prescription.angle_upper - 0.005;
  const double push = ankle_and_law(rc) * hold - VirtualWall(rc.controller.srpar.wall).torque(hold);
  rc.sim.disturbance_torque.amplitude = push;
  const SrparRun quiet = record_srpar_run(rc);
  const Peaks p = peaks(quiet, rc.srpar->platform.jacobian);
  std::printf(
      "[ measured ] wall at the bound (K_w %.1f N m/rad), push +-%.2f N m: angle [%.4f, %.4f] "
      "rad, oscillation share peak %.3f of %.2f; %s\n",
      bound, push, p.angle_min, p.angle_max, quiet.run.watchdog_peaks.oscillation_share,
      quiet.run.watchdog_limits.oscillation_share, quiet.run.supervisor.c_str());
  EXPECT_TRUE(quiet.completed()) << quiet.run.stop_reason;
  EXPECT_EQ(quiet.run.watchdog_peaks.tripped, 0u);
  EXPECT_LT(quiet.run.watchdog_peaks.oscillation_share,
            quiet.run.watchdog_limits.oscillation_share);
  EXPECT_GT(p.angle_max, hold - 0.01);  // it did reach the edge's stiffness

  config::RunConfig stiff = push_run(12.0, true);
  stiff.controller.srpar.wall.stiffness = 250.0;
  const SrparRun loud = record_srpar_run(stiff);
  std::printf("[ measured ] wall of 250 N m/rad, push +-12 N m: oscillation share peak %.3f; %s\n",
              loud.run.watchdog_peaks.oscillation_share, loud.run.supervisor.c_str());
  EXPECT_NE(loud.run.fault_flags & loop::kFaultOscillation, 0u) << loud.run.supervisor;
}

}  // namespace
}  // namespace seactl::experiments
