#include "seactl/experiments/srpar_experiments.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "seactl/hal/backends.h"

namespace seactl::experiments {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

SignalProfile steps(std::initializer_list<double> times, std::initializer_list<double> values) {
  SignalProfile s;
  s.type = SignalProfile::Type::kSteps;
  std::size_t i = 0;
  for (double t : times) s.step_times[i++] = t;
  i = 0;
  for (double v : values) s.step_values[i++] = v;
  s.num_steps = i;
  return s;
}

void schedule(config::RunConfig& rc, std::vector<double> times, std::vector<OperationMode> modes) {
  rc.sim.mode_switching.type = config::ModeSwitching::Type::kSchedule;
  rc.sim.mode_switching.times = std::move(times);
  rc.sim.mode_switching.modes = std::move(modes);
}

std::size_t sample_at(const config::RunConfig& rc, double t) {
  return static_cast<std::size_t>(std::llround(t * rc.loop.rate_hz));
}

double rms(const std::vector<double>& v, std::size_t b, std::size_t e) {
  double s = 0.0;
  for (std::size_t i = b; i < e; ++i) s += v[i] * v[i];
  return std::sqrt(s / static_cast<double>(e - b));
}

/// The switching experiments' common set-up: 30 s of a 50 N 0.2 Hz force sine, the detector
/// choosing the gain row from the resistive mode.
void detector_run_with_force_sine(config::RunConfig& rc) {
  rc.loop.duration = 30.0;
  SrparControllerParams& p = rc.controller.srpar;
  p.reference = ReferenceType::kForce;
  p.force_reference = SignalProfile{};
  p.force_reference.type = SignalProfile::Type::kSine;
  p.force_reference.amplitude = 50.0;
  p.force_reference.frequency = 0.2;
  p.mode_source = ModeSource::kDetector;
  p.initial_mode = OperationMode::kResistive;
}

}  // namespace

void prepare_experiment(config::RunConfig& rc, const std::string& name) {
  if (rc.backend == config::BackendKind::kSim) rc.loop.clock = config::ClockKind::kSimulated;
  std::string& url = rc.telemetry.url;
  if (rc.telemetry.enabled && url.starts_with("file://")) {
    url = "file://build/experiment_" + name + ".lcmlog?mode=w";
  }
}

SrparRun record_srpar_run(const config::RunConfig& rc, const run::RunHooks& hooks) {
  SrparRun r;
  SrparTraceRecorder recorder(static_cast<std::size_t>(rc.cycles()) + 1, rc.sample_time());
  run::RunHooks h = hooks;
  h.observers.insert(h.observers.begin(), &recorder);
  r.run = hal::run_rig(rc, h);
  r.trace = std::move(recorder.trace());
  return r;
}

double normalized_mean_error(const SrparTrace& tr, std::size_t b, std::size_t e) {
  e = std::min(e, tr.t.size());
  double fmax = 0.0;
  for (std::size_t i = b; i < e; ++i) fmax = std::max(fmax, tr.force_reference[i]);
  double sum = 0.0;
  for (std::size_t i = b; i < e; ++i) sum += std::abs(tr.force_reference[i] - tr.force[i]);
  return 100.0 * sum / (static_cast<double>(e - b) * fmax);
}

// The step's own values (from, to: what the experiment asked for), not the reference at the
// window's end: where the ankle reaches the prescription's virtual wall, the wall takes force
// off the reference (a soft passive ankle, 10 N m/rad, moves 0.25 rad under 100 N and the
// reference settles at 84 N), and a figure against that end value counted the wall's work as
// the loop's overshoot (20 %, issue 21: F_s reached 100.7 N, then followed the wall's 84).
// The wall is reported beside the figures.
double rise_time(const SrparTrace& tr, std::size_t at, std::size_t until, double from, double to) {
  until = std::min(until, tr.t.size());
  // The step is at the first change of the reference at or after `at`.
  while (at > 0 && at < until && tr.force_reference[at] == tr.force_reference[at - 1]) ++at;
  if (at == 0 || at >= until) return kNaN;
  if (to == from) return kNaN;
  const double lo = from + 0.1 * (to - from), hi = from + 0.9 * (to - from);
  const double sign = to > from ? 1.0 : -1.0;
  double t10 = kNaN;
  for (std::size_t i = at; i < until; ++i) {
    if (std::isnan(t10) && sign * (tr.force[i] - lo) >= 0.0) t10 = tr.t[i];
    if (sign * (tr.force[i] - hi) >= 0.0) return tr.t[i] - t10;
  }
  return kNaN;
}

// Beyond the step's value, or where the wall acts beyond the value plus the wall's share of
// the reference, tau_w / J (what the loop was asked for then: the step's 0 less the wall's
// push as the ankle leaves it, -4 N, is not an overshoot of the loop either).
double overshoot(const SrparTrace& tr, std::size_t at, std::size_t until, double from, double to,
                 double jacobian) {
  until = std::min(until, tr.t.size());
  if (at == 0 || at >= until) return kNaN;
  const double height = to - from;
  if (height == 0.0) return kNaN;
  // The spring's true force where the plant is simulated: the potentiometer's quantization
  // (0.9 N steps near 100 N) and noise are not an overshoot of the loop.
  const std::vector<double>& f = std::isfinite(tr.true_force[at]) ? tr.true_force : tr.force;
  double beyond = 0.0;
  for (std::size_t i = at; i < until; ++i) {
    const double target = to + tr.wall_torque[i] / jacobian;
    beyond = std::max(beyond, (f[i] - target) / height);
  }
  return 100.0 * beyond;
}

config::RunConfig force_steps_config(config::RunConfig rc, OperationMode mode,
                                     const ForceStepOptions& options) {
  prepare_experiment(rc, "force_steps");
  // 100, 0, -100 N over 8 s (Sec. 4.1), in thirds. The first sample holds 0 so the step at
  // t = 1 ms has a defined start.
  const double third = 8.0 / 3.0;
  rc.loop.duration = 8.0;
  SrparControllerParams& p = rc.controller.srpar;
  p.reference = ReferenceType::kForce;
  p.force_reference = steps({0.0, 0.001, third, 2.0 * third}, {0.0, 100.0, 0.0, -100.0});
  p.force_reference.transition_time = options.transition_time;
  p.mode_source = ModeSource::kConstant;
  p.initial_mode = mode;
  schedule(rc, {0.0}, {mode});
  return rc;
}

namespace {

ForceStepReport force_step_figures(const config::RunConfig& rc, const run::RunHooks& hooks) {
  ForceStepReport r;
  static_cast<SrparRun&>(r) = record_srpar_run(rc, hooks);
  const std::size_t n = r.trace.size();
  if (n < 2) return r;
  const double third = 8.0 / 3.0;
  r.e_qc = normalized_mean_error(r.trace, 0, n);
  const std::size_t s1 = 1, s2 = sample_at(rc, third), s3 = sample_at(rc, 2.0 * third);
  // The steps of force_steps_config: 0 -> 100 -> 0 -> -100 N.
  r.rise_times = {rise_time(r.trace, s1, s2, 0.0, 100.0), rise_time(r.trace, s2, s3, 100.0, 0.0),
                  rise_time(r.trace, s3, n, 0.0, -100.0)};
  const double jac = rc.srpar->platform.jacobian;
  r.overshoots = {overshoot(r.trace, s1, s2, 0.0, 100.0, jac),
                  overshoot(r.trace, s2, s3, 100.0, 0.0, jac),
                  overshoot(r.trace, s3, n, 0.0, -100.0, jac)};
  r.max_abs_wall_torque = r.trace.max_abs_wall_torque;
  r.transition_time = rc.controller.srpar.force_reference.transition_time;
  for (double f : r.trace.force) r.max_abs_force = std::max(r.max_abs_force, std::abs(f));
  return r;
}

}  // namespace

ForceStepReport experiment_force_steps(const config::RunConfig& base, OperationMode mode,
                                       const ForceStepOptions& options,
                                       const run::RunHooks& hooks) {
  ForceStepReport r = force_step_figures(force_steps_config(base, mode, options), hooks);
  r.mode = mode;
  return r;
}

config::RunConfig force_steps_switch_config(config::RunConfig base,
                                            const ForceStepOptions& options) {
  config::RunConfig rc = force_steps_config(std::move(base), OperationMode::kResistive, options);
  prepare_experiment(rc, "force_steps_switch");
  // Fig. 6C: the Markov chain moves between modes 2 and 3; here the user turns passive half
  // way (in the 0 N third, so the jump is not hidden in a step) and the detector follows.
  rc.controller.srpar.mode_source = ModeSource::kDetector;
  schedule(rc, {0.0, 4.0}, {OperationMode::kResistive, OperationMode::kPassive});
  return rc;
}

ForceStepReport experiment_force_steps_switch(const config::RunConfig& base,
                                              const ForceStepOptions& options,
                                              const run::RunHooks& hooks) {
  ForceStepReport r = force_step_figures(force_steps_switch_config(base, options), hooks);
  r.mode = OperationMode::kPassive;
  r.switched = true;
  return r;
}

config::RunConfig markov_switch_config(config::RunConfig rc) {
  prepare_experiment(rc, "markov_switch");
  // Fig. 7: a sinusoidal force reference; the user resistive for 15 s, then passive.
  detector_run_with_force_sine(rc);
  schedule(rc, {0.0, 15.0}, {OperationMode::kResistive, OperationMode::kPassive});
  return rc;
}

MarkovSwitchReport experiment_markov_switch(const config::RunConfig& base,
                                            const run::RunHooks& hooks) {
  const config::RunConfig rc = markov_switch_config(base);
  MarkovSwitchReport r;
  static_cast<SrparRun&>(r) = record_srpar_run(rc, hooks);
  const std::size_t jump = sample_at(rc, 15.0), n = r.trace.size();
  r.detection_delay = kNaN;
  if (n < sample_at(rc, 20.0) + 1) return r;  // stopped early: no figures
  r.e_qc_resistive = normalized_mean_error(r.trace, sample_at(rc, 5.0), jump);
  r.e_qc_passive = normalized_mean_error(r.trace, sample_at(rc, 20.0), n);
  const auto error = [&](std::size_t i) {
    return std::abs(r.trace.force_reference[i] - r.trace.force[i]);
  };
  for (std::size_t i = jump - sample_at(rc, 2.0); i < jump; ++i) {
    r.max_error_before_jump = std::max(r.max_error_before_jump, error(i));
  }
  for (std::size_t i = jump; i < std::min(n, jump + sample_at(rc, 2.0)); ++i) {
    r.max_error_after_jump = std::max(r.max_error_after_jump, error(i));
  }
  for (std::size_t i = jump; i < n; ++i) {
    if (r.trace.controller_mode[i] == static_cast<int>(OperationMode::kPassive)) {
      r.detection_delay = r.trace.t[i] - 15.0;
      break;
    }
  }
  return r;
}

config::RunConfig random_switching_config(config::RunConfig rc, double period, std::uint64_t seed) {
  prepare_experiment(rc, "random_switching");
  detector_run_with_force_sine(rc);
  rc.sim.mode_switching.type = config::ModeSwitching::Type::kMarkov;
  rc.sim.mode_switching.initial_mode = OperationMode::kResistive;
  rc.sim.mode_switching.markov_period = period;
  rc.sim.seed = seed;
  return rc;
}

RandomSwitchReport experiment_random_switching(const config::RunConfig& base, double period,
                                               std::uint64_t seed, const run::RunHooks& hooks) {
  const config::RunConfig rc = random_switching_config(base, period, seed);
  RandomSwitchReport r;
  static_cast<SrparRun&>(r) = record_srpar_run(rc, hooks);
  const std::size_t n = r.trace.size();
  if (n < 2) return r;
  r.e_qc = normalized_mean_error(r.trace, 0, n);
  for (std::size_t i = 0; i < n; ++i) {
    r.max_abs_error =
        std::max(r.max_abs_error, std::abs(r.trace.force_reference[i] - r.trace.force[i]));
    if (i > 0) {
      r.jumps += r.trace.plant_mode[i] != r.trace.plant_mode[i - 1] ? 1 : 0;
      r.detector_jumps += r.trace.controller_mode[i] != r.trace.controller_mode[i - 1] ? 1 : 0;
    }
  }
  return r;
}

config::RunConfig impedance_config(config::RunConfig rc, double bv) {
  prepare_experiment(rc, "impedance");
  // Sec. 4.2: resistive for 10 s, then passive for 10 s, following a sinusoidal trajectory.
  rc.loop.duration = 20.0;
  SrparControllerParams& p = rc.controller.srpar;
  p.reference = ReferenceType::kImpedance;
  p.impedance.trajectory = SignalProfile{};
  p.impedance.trajectory.type = SignalProfile::Type::kSine;
  p.impedance.trajectory.amplitude = 0.2;
  p.impedance.trajectory.frequency = 0.25;
  p.impedance.gains.damping = bv;
  p.mode_source = ModeSource::kDetector;
  p.initial_mode = OperationMode::kResistive;
  schedule(rc, {0.0, 10.0}, {OperationMode::kResistive, OperationMode::kPassive});
  return rc;
}

ImpedanceReport experiment_impedance(const config::RunConfig& base, double bv,
                                     const run::RunHooks& hooks) {
  const config::RunConfig rc = impedance_config(base, bv);
  ImpedanceReport r;
  static_cast<SrparRun&>(r) = record_srpar_run(rc, hooks);
  r.kv = rc.controller.srpar.impedance.gains.stiffness;
  r.bv = bv;
  const double jac = rc.srpar->platform.jacobian;
  const SrparTrace& tr = r.trace;
  const std::size_t n = tr.size();
  std::vector<double> phi_e(n), w_e(n), tau_kv(n), tau_bv(n);
  for (std::size_t i = 0; i < n; ++i) {
    phi_e[i] = tr.desired_angle[i] - tr.ankle_angle[i];
    w_e[i] = tr.desired_velocity[i] - tr.ankle_velocity[i];
    const double tau_plat = jac * tr.force[i];  // platform torque from the measured force
    tau_kv[i] = tau_plat - bv * w_e[i];         // Eq. 56
    tau_bv[i] = tau_plat - r.kv * phi_e[i];
  }
  // Each phase's RMS over its 10 s (Eq. 57), skipping the first second of each for the start
  // transient and the jump.
  // A phase counts only if the run recorded it to its end: a run the supervisor stopped in
  // the passive phase has no passive figures (and none at all if stopped in the first).
  const std::size_t bounds[2][2] = {{sample_at(rc, 1.0), sample_at(rc, 10.0)},
                                    {sample_at(rc, 11.0), n}};
  const bool whole[2] = {n >= bounds[0][1], r.completed()};
  for (int p = 0; p < 2; ++p) {
    const std::size_t b = bounds[p][0], e = std::min(bounds[p][1], n);
    if (!whole[p] || e <= b) continue;
    r.rms_angle_error[p] = rms(phi_e, b, e);
    r.rms_velocity_error[p] = rms(w_e, b, e);
    r.kr[p] = rms(tau_kv, b, e) / r.rms_angle_error[p];  // Eq. 58
    r.e_kv[p] = 100.0 * std::abs((r.kv - r.kr[p]) / r.kv);
    if (bv > 0.0) {
      r.br[p] = rms(tau_bv, b, e) / r.rms_velocity_error[p];
      r.e_bv[p] = 100.0 * std::abs((bv - r.br[p]) / bv);
    } else {
      r.br[p] = kNaN;
      r.e_bv[p] = kNaN;
    }
  }
  return r;
}

}  // namespace seactl::experiments
