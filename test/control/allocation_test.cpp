// The real-time path allocates nothing: a counting global operator new, armed around the calls.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "../support/counting_allocator.h"
#include "../support/virtual_rig.h"
#include "seactl/control/rotary_joint_controller.h"
#include "seactl/control/srpar_controller.h"
#include "seactl/experiments/chirp_experiments.h"
#include "seactl/experiments/rotary_verification.h"
#include "seactl/experiments/srpar_trace.h"
#include "seactl/hal/backends.h"

namespace seactl {
namespace {

using test::CountAllocations;

config::RunConfig load(const char* file) {
  return config::load_run_config(std::string(SEACTL_CONFIG_DIR) + file);
}

TEST(RealTimePath, TheCounterCounts) {
  CountAllocations c;
  void* p = ::operator new(16);  // a direct call cannot be elided like a new-expression
  ::operator delete(p);
  EXPECT_EQ(c.count(), 1);
}

void expect_no_allocation(const config::RunConfig& rc) {
  SrparController controller(rc.srpar->platform, rc.controller.srpar);
  RigReadings in;
  long allocations = 0;
  {
    CountAllocations c;
    for (int k = 0; k < 20000; ++k) {
      in.time = k * 1e-3;
      in.motor_angle = 0.5 * std::sin(k * 1e-3);
      in.spring_deflection = 1e-4 * std::cos(3e-3 * k);
      controller.step(in);
    }
    allocations = c.count();
  }
  EXPECT_EQ(allocations, 0) << to_string(rc.controller_type());
}

TEST(RealTimePath, SrparControllerStepAllocatesNothing) {
  config::RunConfig rc = load("/srpar/run_default.yaml");
  expect_no_allocation(rc);  // RR-DMJLS, impedance, detector
  rc.controller.srpar.reference = ReferenceType::kForce;
  rc.controller.srpar.force_reference.type = SignalProfile::Type::kSine;
  rc.controller.srpar.force_reference.amplitude = 50.0;
  rc.controller.srpar.force_reference.frequency = 1.0;
  rc.controller.srpar.mode_source = ModeSource::kConstant;
  expect_no_allocation(rc);
  // A drive compensation (DriveLagCompensator: the velocity loop x0.3 made to answer as the
  // modelled drive) on the command.
  config::RunConfig compensated = load("/srpar/run_default.yaml");
  compensated.controller.srpar.gain_table.rig.compensation =
      DriveCompensation{{0.960199, 68.8083, 1.77479}, {1.0, 115.5, 0.70}};
  expect_no_allocation(compensated);
  expect_no_allocation(load("/srpar/run_hinf.yaml"));      // the H-infinity filter
  expect_no_allocation(load("/srpar/run_hinf_rig.yaml"));  // the rig's, of order 7
}

/// A whole run through the run session, the loop thread's allocations counted from its first
/// cycle to its last: HAL read, supervisor, controller, write, sync, telemetry push into the
/// rings while the LCM thread publishes, the session's metrics, a trace recorder, and the safe
/// stop at the end.
long loop_thread_allocations(config::RunConfig rc, bool record, double duration = 3.0) {
  rc.loop.clock = config::ClockKind::kSimulated;
  rc.loop.duration = duration;
  rc.telemetry.enabled = true;
  rc.telemetry.url = "memq://";
  std::optional<CountAllocations> counter;
  long allocations = -1;
  experiments::SrparTraceRecorder recorder(rc.cycles() + 1, rc.sample_time());
  run::RunHooks hooks;
  if (record) hooks.observers.push_back(&recorder);
  hooks.on_loop_enter = [&] { counter.emplace(); };
  hooks.on_loop_exit = [&] {
    allocations = counter->count();
    counter.reset();
  };
  const run::RunSummary s = hal::run_rig(rc, hooks);
  EXPECT_EQ(s.outcome, run::RunOutcome::kCompleted) << s.stop_reason;
  EXPECT_GT(s.telemetry_published, 0u);
  if (record) {
    EXPECT_EQ(recorder.trace().size(), rc.cycles());
  }
  return allocations;
}

TEST(RealTimePath, SrparRunSessionLoopAllocatesNothing) {
  EXPECT_EQ(loop_thread_allocations(load("/srpar/run_default.yaml"), true), 0);
  EXPECT_EQ(loop_thread_allocations(load("/srpar/run_hinf.yaml"), true), 0);
  // On the plant it is for: the drive's velocity loop at 0.3 times the modelled gains.
  config::RunConfig compensated = load("/srpar/run_default.yaml");
  compensated.controller.srpar.gain_table.rig.compensation =
      DriveCompensation{{0.960199, 68.8083, 1.77479}, {1.0, 115.5, 0.70}};
  SrparPlatform slow = compensated.srpar->platform;
  slow.rig_drive.velocity_kp *= 0.3;
  slow.rig_drive.velocity_ki *= 0.3;
  compensated.sim.platform = slow;
  EXPECT_EQ(loop_thread_allocations(compensated, true), 0);
}

TEST(RealTimePath, ChirpExperimentsAllocateNothingInTheLoop) {
  // The force and the impedance chirps (Figs. 9, 12): a 2 s sweep in the 3 s run, so the
  // chirp, its end and the rest after it are all on the counted path.
  experiments::ChirpOptions o;
  o.f_end = 4.0;
  o.sweep_time = 2.0;
  o.amplitude = 100.0;
  const config::RunConfig base = load("/srpar/run_paper.yaml");
  EXPECT_EQ(loop_thread_allocations(
                experiments::force_chirp_config(base, OperationMode::kPassive, o), true),
            0);
  o.amplitude = 0.2;
  EXPECT_EQ(loop_thread_allocations(
                experiments::impedance_chirp_config(base, OperationMode::kResistive, 0.0, o), true),
            0);
}

TEST(RealTimePath, PatientEstimatesAndBothDetectorsAllocateNothing) {
  // The impedance estimator, the tau_h observer and the impedance detector (run_default), and
  // the paper detector with the estimates still computed, over Markov switching every 0.5 s from
  // fixed with the patient's voluntary torque: every mode change of the patient and of the
  // detector inside the counted loop.
  config::RunConfig rc = load("/srpar/run_default.yaml");
  rc.sim.mode_switching.type = config::ModeSwitching::Type::kMarkov;
  rc.sim.mode_switching.initial_mode = OperationMode::kFixed;
  rc.sim.mode_switching.markov_period = 0.5;
  rc.sim.seed = 3;  // leaves fixed at 1 s and switches 9 more times in 10 s
  rc.controller.srpar.initial_mode = OperationMode::kFixed;
  ASSERT_EQ(rc.controller.srpar.detector_kind, ModeDetectorKind::kImpedance);
  EXPECT_EQ(loop_thread_allocations(rc, true, 10.0), 0);
  expect_no_allocation(rc);
  rc.controller.srpar.detector_kind = ModeDetectorKind::kPaper;
  EXPECT_EQ(loop_thread_allocations(rc, false, 3.0), 0);
  expect_no_allocation(rc);
  // The true-mode reference of the detection experiment: a mode schedule.
  rc.controller.srpar.mode_source = ModeSource::kSchedule;
  rc.controller.srpar.mode_schedule.type = SignalProfile::Type::kSteps;
  rc.controller.srpar.mode_schedule.num_steps = 3;
  rc.controller.srpar.mode_schedule.step_times = {0.0, 1.0, 2.0};
  rc.controller.srpar.mode_schedule.step_values = {1.0, 2.0, 3.0};
  expect_no_allocation(rc);
}

/// The EPOS backend's read/write/sync on the loop thread, against the virtual EPOS over the
/// unix hub (their threads are not counted): in lock-step on the simulated clock (3 s) and on
/// the real-time clock (1 s, the non-blocking path), PDO decoding, SYNC, heartbeat production
/// and the safe stop's controlwords included.
long epos_loop_allocations(config::ClockKind clock, double duration,
                           const char* file = "/srpar/run_default.yaml") {
  config::RunConfig rc = load(file);
  rc.loop.duration = duration;
  rc.telemetry.enabled = true;
  rc.telemetry.url = "memq://";
  test::VirtualRig rig(rc);
  rc = test::epos_config(rc, rig.spec());
  rc.loop.clock = clock;
  // What is counted is the path, not the machine: on the real-time clock a loaded CI machine
  // stalls the loop now and then, which the shipped staleness limit (2 cycles) rightly turns
  // into a safe stop. Here the limit is wide so that the run covers its whole second.
  if (clock == config::ClockKind::kRealtime) rc.supervisor.stale_cycles = 1000;
  std::optional<CountAllocations> counter;
  long allocations = -1;
  run::RunHooks hooks;
  hooks.on_loop_enter = [&] { counter.emplace(); };
  hooks.on_loop_exit = [&] {
    allocations = counter->count();
    counter.reset();
  };
  const run::RunSummary s = hal::run_rig(rc, hooks);
  if (clock == config::ClockKind::kSimulated) {
    EXPECT_EQ(s.outcome, run::RunOutcome::kCompleted) << s.stop_reason;
  } else {
    // On the real-time clock a loaded machine may end the run early in a staleness safe stop
    // (that path is counted too); it must have run the PDO exchange for a while.
    EXPECT_NE(s.outcome, run::RunOutcome::kStartFailed) << s.stop_reason;
    EXPECT_GE(s.cycles, 100u) << s.stop_reason;
  }
  return allocations;
}

TEST(RealTimePath, EposBackendLoopAllocatesNothing) {
  EXPECT_EQ(epos_loop_allocations(config::ClockKind::kSimulated, 3.0), 0);
  EXPECT_EQ(epos_loop_allocations(config::ClockKind::kRealtime, 1.0), 0);
}

TEST(RealTimePath, EposTorqueAxisLoopAllocatesNothing) {
  // The rotary joint's CST path (per-mille torque, the link encoder's TPDO) under the cascade,
  // the 2 kg disk announced at 3 s: its rescheduling is inside the counted 4 s.
  EXPECT_EQ(
      epos_loop_allocations(config::ClockKind::kSimulated, 4.0, "/fourbythree/run_default.yaml"),
      0);
  EXPECT_EQ(
      epos_loop_allocations(config::ClockKind::kRealtime, 1.0, "/fourbythree/run_default.yaml"), 0);
}

TEST(RealTimePath, RotaryRunSessionLoopAllocatesNothing) {
  // The default rotary run is the PD-PI cascade with a payload change at 3 s (0.5 -> 2 kg): the
  // tuning rules are re-evaluated in the loop thread, inside the counted window.
  const config::RunConfig rc = load("/fourbythree/run_default.yaml");
  ASSERT_EQ(rc.controller_type(), ControllerType::kCascade);
  ASSERT_EQ(rc.controller.rotary.cascade.num_payload_changes, 1u);
  ASSERT_LT(rc.controller.rotary.cascade.payload_schedule[0].time, 5.0);  // in the 5 s counted
  EXPECT_EQ(loop_thread_allocations(rc, false, 5.0), 0);
  EXPECT_EQ(loop_thread_allocations(load("/fourbythree/run_open_loop.yaml"), false), 0);
}

TEST(RealTimePath, RotaryRunWithTheInertiaEstimateDrivingTheGainsAllocatesNothing) {
  // The payload change unannounced, the link-inertia estimate re-scheduling the gains (a ramp
  // of updates at 3.8-4.1 s) inside the counted window.
  config::RunConfig rc = load("/fourbythree/run_default.yaml");
  rc.controller.rotary.cascade.num_payload_changes = 0;  // the simulator still mounts the disk
  rc.controller.rotary.cascade.inertia_estimate.enabled = true;
  EXPECT_EQ(loop_thread_allocations(rc, false, 5.0), 0);
}

TEST(RealTimePath, RotaryVerificationAllocatesNothingInTheLoop) {
  // seactl verify's multisine on the position reference (the cascade's profile branch), from
  // the rest before it into its fade-in and measured periods, inside the counted 5 s.
  const config::RunConfig rc =
      experiments::rotary_verification_config(load("/fourbythree/run_default.yaml"), {});
  ASSERT_NE(rc.controller.rotary.cascade.position_reference.type, SignalProfile::Type::kZero);
  EXPECT_EQ(loop_thread_allocations(rc, false, 5.0), 0);
}

TEST(RealTimePath, CascadeStepAndSchedulingUpdateAllocateNothing) {
  const config::RunConfig rc = load("/fourbythree/run_default.yaml");
  RotaryJointController controller(rc.rotary->joint, rc.controller.rotary);
  RigReadings in;
  long allocations = 0;
  {
    CountAllocations c;
    for (int k = 0; k < 5000; ++k) {
      in.time = k * 1e-3;
      in.motor_angle = 0.5 * std::sin(k * 1e-3);
      in.link_angle = in.motor_angle + 1e-3 * std::cos(3e-3 * k);
      controller.step(in);
    }
    allocations = c.count();
  }
  EXPECT_EQ(controller.gain_updates(), 1u);  // the update at 3 s ran inside the counted window
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace seactl
