// One SRPAR controller step (estimate, detect, impedance, force law). Goal: median < 1 us.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "seactl/config/run_config.h"
#include "seactl/control/srpar_controller.h"

namespace {

using namespace seactl;

void run(benchmark::State& state, config::RunConfig rc) {
  SrparController c(rc.srpar->platform, rc.controller.srpar);
  RigReadings in;
  std::uint64_t k = 0;
  for (auto _ : state) {
    in.time = static_cast<double>(k) * 1e-3;
    in.motor_angle = 0.5 * std::sin(in.time);
    in.spring_deflection = 1e-4 * std::cos(3.0 * in.time);
    benchmark::DoNotOptimize(c.step(in).command);
    ++k;
  }
}

void BM_RrDmjlsImpedanceStep(benchmark::State& state) {
  run(state, config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/srpar/run_default.yaml"));
}
BENCHMARK(BM_RrDmjlsImpedanceStep)->Repetitions(5)->ReportAggregatesOnly(true);

/// `law` stepped on a sine of force and motion, the mode switching every second.
void step_rig_force_law(benchmark::State& state, RrDmjlsRigForceController& law) {
  std::uint64_t k = 0;
  for (auto _ : state) {
    const double t = static_cast<double>(k) * 1e-3;
    const SrparRigMeasurement y{40.0 * std::sin(3.0 * t), 0.5 * std::sin(t), 1.0};
    benchmark::DoNotOptimize(
        law.step(50.0 * std::sin(t), 50.0 * std::cos(t), y,
                 (k / 1000) % 2 ? OperationMode::kPassive : OperationMode::kResistive));
    ++k;
  }
}

/// The rig design's force law alone (Kalman update and prediction, the gain row, the
/// feedforward, anti-windup): what the force-control issue's 100 ns goal is about.
void BM_RrDmjlsRigForceLawStep(benchmark::State& state) {
  const config::RunConfig rc =
      config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/srpar/run_default.yaml");
  RrDmjlsRigForceController law({rc.controller.srpar.gain_table.rig, 1e-3, 523.6, 25.0, 0.9});
  step_rig_force_law(state, law);
}
BENCHMARK(BM_RrDmjlsRigForceLawStep)->Repetitions(5)->ReportAggregatesOnly(true);

/// The same with a drive compensation (DriveLagCompensator, the velocity loop x0.3 made to
/// answer as the modelled drive): the prefilter's cost on the law.
void BM_RrDmjlsRigForceLawStepCompensated(benchmark::State& state) {
  const config::RunConfig rc =
      config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/srpar/run_default.yaml");
  RrDmjlsRigRows rows = rc.controller.srpar.gain_table.rig;
  rows.compensation = DriveCompensation{{0.960199, 68.8083, 1.77479}, {1.0, 115.5, 0.70}};
  RrDmjlsRigForceController law({rows, 1e-3, 523.6, 25.0, 0.9});
  step_rig_force_law(state, law);
}
BENCHMARK(BM_RrDmjlsRigForceLawStepCompensated)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

// ---- The loop around the control law (issue: loop overhead < 2 us, telemetry push < 200 ns).

#include <array>
#include <memory>

#include "seactl/hal/hardware_backend.h"
#include "seactl/loop/rig_loop.h"
#include "seactl/run/supervisor_limits.h"
#include "seactl/telemetry/telemetry_channels.h"
#include "seactl/telemetry/telemetry_sink.h"

namespace {

/// A HAL that answers at once, sensors advancing every sync: the loop's own cost, without a
/// plant or a bus.
class InstantBackend final : public hal::HardwareBackend {
 public:
  InstantBackend()
      : pot_("pot", hal::LogTaperCalibration(5.0, 0.01, 10.0)),
        components_{&drive_, &enc_, &pot_} {}
  hal::Drive& drive() override { return drive_; }
  hal::EncoderReader& motor_encoder() override { return enc_; }
  hal::PotentiometerReader* spring_potentiometer() override { return &pot_; }
  std::span<hal::HardwareComponent* const> components() override { return components_; }
  hal::HalStatus sync() override {
    ++n_;
    enc_.s.sample = pot_.s.sample = drive_.s.sample = n_;
    enc_.s.angle = 1e-3 * static_cast<double>(n_ % 1000);
    pot_.s.deflection = 1e-6 * static_cast<double>(n_ % 100);
    return hal::HalStatus::kOk;
  }

 private:
  struct Drive final : hal::Drive {
    Drive() : hal::Drive("drive") {}
    hal::DriveStatus s;
    hal::DriveMode mode() const override { return hal::DriveMode::kVelocity; }
    double command_limit() const override { return 523.6; }
    hal::HalStatus read(hal::DriveStatus& o) override {
      o = s;
      o.state = hal::DriveState::kEnabled;
      return hal::HalStatus::kOk;
    }
    hal::HalStatus write(const hal::DriveCommand& c) override {
      benchmark::DoNotOptimize(c.value);
      return hal::HalStatus::kOk;
    }
    hal::HalStatus enable() override { return hal::HalStatus::kOk; }
    hal::HalStatus disable() override { return hal::HalStatus::kOk; }
    hal::HalStatus quick_stop() override { return hal::HalStatus::kOk; }
    hal::HalStatus reset_fault() override { return hal::HalStatus::kOk; }
  };
  struct Enc final : hal::EncoderReader {
    Enc() : hal::EncoderReader("enc", 2000) {}
    hal::EncoderSample s;
    hal::HalStatus read(hal::EncoderSample& o) override {
      o = s;
      return hal::HalStatus::kOk;
    }
  };
  struct Pot final : hal::PotentiometerReader {
    using hal::PotentiometerReader::PotentiometerReader;
    hal::PotentiometerSample s;
    hal::HalStatus read(hal::PotentiometerSample& o) override {
      o = s;
      return hal::HalStatus::kOk;
    }
  };
  Drive drive_;
  Enc enc_;
  Pot pot_;
  std::array<hal::HardwareComponent*, 3> components_;
  std::uint64_t n_ = 0;
};

class RingSink final : public telemetry::TelemetrySink {
 public:
  explicit RingSink(telemetry::TelemetryChannels& c) : c_(c) {}
  bool push(const telemetry::CycleSample& s) noexcept override {
    telemetry::CycleSample drop;
    while (c_.samples.pop(drop)) {  // keep the ring from filling: the benchmark's consumer
    }
    return c_.push(s);
  }
  bool push(const telemetry::StatusSample& s) noexcept override {
    telemetry::StatusSample d;
    while (c_.statuses.pop(d)) {
    }
    return c_.push(s);
  }
  bool push(const telemetry::EventSample& e) noexcept override {
    telemetry::EventSample d;
    while (c_.events.pop(d)) {
    }
    return c_.push(e);
  }
  std::uint64_t sample_drops() const noexcept override { return c_.sample_drops(); }
  std::uint64_t event_drops() const noexcept override { return c_.event_drops(); }

 private:
  telemetry::TelemetryChannels& c_;
};

void BM_RigLoopCycleInstantHal(benchmark::State& state) {
  config::RunConfig rc =
      config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/srpar/run_default.yaml");
  InstantBackend hw;
  SrparController controller(rc.srpar->platform, rc.controller.srpar);
  loop::SupervisorLimits limits = run::supervisor_limits(rc);
  limits.spring_force = 1e9;  // the synthetic sensors are not physical
  limits.angle_lower = -1e9;
  limits.angle_upper = 1e9;
  limits.command = 1e9;
  loop::Supervisor supervisor(limits);
  auto channels = std::make_unique<telemetry::TelemetryChannels>();
  RingSink sink(*channels);
  loop::RigLoop rig(hw, controller, supervisor, &sink, {}, rc.sample_time());
  std::uint64_t k = 0;
  for (auto _ : state) {
    const auto t = static_cast<std::int64_t>(k) * 1'000'000;
    benchmark::DoNotOptimize(rig.cycle({k, t, t, 0, 0}));
    ++k;
  }
  if (!supervisor.running()) state.SkipWithError("the supervisor stopped the loop");
}
BENCHMARK(BM_RigLoopCycleInstantHal)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_TelemetryPushPop(benchmark::State& state) {
  // One push and one pop in the same thread: an upper bound of the real-time thread's push
  // (the pop is the telemetry thread's in the loop).
  auto channels = std::make_unique<telemetry::TelemetryChannels>();
  telemetry::CycleSample s, out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(channels->push(s));
    channels->samples.pop(out);
  }
}
BENCHMARK(BM_TelemetryPushPop)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
// ---- The rotary joint's cascade (issue 10: scheduling update <= 1 us, cascade step <= 100 ns).

#include "seactl/control/rotary_joint_controller.h"
#include "seactl/control/sea_tuning_rules.h"
#include "seactl/estimation/link_inertia_estimator.h"

namespace {

/// One scheduling update: the tuning rules of Eqs. 17-18 evaluated for a new J_l, validated and
/// scaled to SI (what the loop does at a payload change).
void BM_SchedulingUpdate(benchmark::State& state) {
  RotaryJointLinearModel m{0.883024, 0.74, 6.966257, 735.343764, 7.8928};
  CascadeGains g;
  std::uint64_t k = 0;
  for (auto _ : state) {
    m.jl = 0.65 + 1e-3 * static_cast<double>(k++ % 800);  // Table 11's range
    benchmark::DoNotOptimize(tune_cascade(m, 3, g));
    benchmark::DoNotOptimize(g.kp_v);
  }
}
BENCHMARK(BM_SchedulingUpdate)->Repetitions(5)->ReportAggregatesOnly(true);

/// One step of the rotary controller with the cascade: estimate, planner, PD, PI.
void BM_CascadeStep(benchmark::State& state) {
  const config::RunConfig rc =
      config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/fourbythree/run_default.yaml");
  RotaryJointController c(rc.rotary->joint, rc.controller.rotary);
  RigReadings in;
  std::uint64_t k = 0;
  for (auto _ : state) {
    in.time = static_cast<double>(k % 2000) * 1e-3;  // before the payload change at 3 s
    in.motor_angle = 0.5 * std::sin(in.time);
    in.link_angle = in.motor_angle + 1e-3;
    benchmark::DoNotOptimize(c.step(in).command);
    ++k;
  }
}
BENCHMARK(BM_CascadeStep)->Repetitions(5)->ReportAggregatesOnly(true);

/// One step of the link-inertia estimate (dead-zone spring torque, two state-variable filters,
/// scalar RLS, the confidence check).
void BM_InertiaEstimatorStep(benchmark::State& state) {
  LinkInertiaEstimatorParams p;
  p.sample_time = 1e-3;
  p.spring_stiffness = 735.343764;
  p.spring_damping = 7.8928;
  p.backlash = 0.015;
  p.initial_inertia = 0.74;
  LinkInertiaEstimator e(p);
  std::uint64_t k = 0;
  for (auto _ : state) {
    const double t = static_cast<double>(k++) * 1e-3;
    benchmark::DoNotOptimize(e.update(0.5 * std::sin(t) + 0.01, 0.5 * std::sin(t)).inertia);
  }
}
BENCHMARK(BM_InertiaEstimatorStep)->Repetitions(5)->ReportAggregatesOnly(true);

/// One step of the patient's estimates and the impedance detector (the goal: <= 100 ns
/// median): the ankle-impedance estimator (two state-variable filters, weighted moments, the
/// 3x3 solve while moving), the tau_h observer and the CUSUM detector, on a moving ankle.
void BM_AnkleEstimatorAndDetectorStep(benchmark::State& state) {
  const config::RunConfig rc =
      config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/srpar/run_default.yaml");
  const SrparControllerParams& p = rc.controller.srpar;
  AnkleImpedanceEstimator est(p.impedance_estimator);
  PatientTorqueObserver obs(p.torque_observer);
  ImpedanceModeDetector det(p.impedance_detector, OperationMode::kResistive);
  const ObserverAnkleModel model{0.08, 5.0, 200.0};
  // The ankle's samples made beforehand (one 4 s period at 1 kHz), so that the figure is the
  // step's and not std::sin's (with the sine in the loop: about 20 ns more).
  constexpr std::size_t kSamples = 4000;
  std::vector<double> phi(kSamples), force(kSamples);
  for (std::size_t k = 0; k < kSamples; ++k) {
    phi[k] = 0.014 * std::sin(1.5708 * static_cast<double>(k) * 1e-3);
    force[k] = 200.0 * phi[k] / 0.03;
  }
  std::size_t k = 0;
  for (auto _ : state) {
    est.update(force[k], phi[k]);
    benchmark::DoNotOptimize(det.step(est));
    benchmark::DoNotOptimize(obs.update(force[k], phi[k], model));
    k = k + 1 == kSamples ? 0 : k + 1;
  }
}
BENCHMARK(BM_AnkleEstimatorAndDetectorStep)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
