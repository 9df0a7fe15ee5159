#include "seactl/experiments/chirp_experiments.h"

#include <cmath>
#include <limits>
#include <string>

namespace seactl::experiments {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

SignalProfile chirp(const ChirpOptions& o) {
  SignalProfile s;
  s.type = SignalProfile::Type::kChirp;
  s.amplitude = o.amplitude;
  s.f_start = 0.0;
  s.f_end = o.f_end;
  s.sweep_time = o.sweep();
  s.end_after_sweep = true;
  // Two periods of the top frequency fade the sweep out (SignalProfile::taper_time): its end is
  // a zero crossing of the value, but its rate would step there.
  s.taper_time = 2.0 / o.f_end;
  return s;
}

/// The user held in `mode`, the controller told so.
void hold_mode(config::RunConfig& rc, OperationMode mode) {
  SrparControllerParams& p = rc.controller.srpar;
  p.mode_source = ModeSource::kConstant;
  p.initial_mode = mode;
  rc.sim.mode_switching.type = config::ModeSwitching::Type::kSchedule;
  rc.sim.mode_switching.times = {0.0};
  rc.sim.mode_switching.modes = {mode};
}

/// force_chirp_passive, ... (appended, not operator+: GCC 12 warns a false -Wrestrict there)
std::string log_name(const char* experiment, OperationMode mode) {
  std::string s(experiment);
  s += '_';
  s.append(mode_name(mode));
  return s;
}

std::vector<double> evaluated(const ChirpOptions& o) {
  return log_frequencies(o.f_lo, o.f_end, o.points);
}

}  // namespace

double ChirpOptions::sweep() const {
  const double t = sweep_time > 0.0 ? sweep_time : 4.0 * f_end;
  // Whole cycles of 1 / f_end, to 1e-9 so that 32.000000001 s stays 32 s.
  return std::ceil(t * f_end - 1e-9) / f_end;
}

config::RunConfig force_chirp_config(config::RunConfig rc, OperationMode mode,
                                     const ChirpOptions& o) {
  prepare_experiment(rc, log_name("force_chirp", mode));
  rc.loop.duration = o.sweep() + o.rest;
  SrparControllerParams& p = rc.controller.srpar;
  p.reference = ReferenceType::kForce;
  p.force_reference = chirp(o);
  hold_mode(rc, mode);
  return rc;
}

SmallSignalLimits chirp_limits(const config::RunConfig& rc) {
  SmallSignalLimits l;
  // At the limit is bound; below it the current loop still follows its set-point.
  l.current_limit = rc.srpar ? rc.srpar->platform.drive.current_limit : 0.0;
  l.current_fraction = 1.0;
  l.i2t_fraction = 1.0;  // the fold-back: below it the drive's current limit is its peak
  return l;
}

ForceChirpReport experiment_force_chirp(const config::RunConfig& base, OperationMode mode,
                                        const ChirpOptions& o, const run::RunHooks& hooks) {
  const config::RunConfig rc = force_chirp_config(base, mode, o);
  ForceChirpReport r;
  static_cast<SrparRun&>(r) = record_srpar_run(rc, hooks);
  r.mode = mode;
  r.options = o;
  // A stopped run has no frequency response: every figure NaN (printed "not measured").
  r.figures = {kNaN, kNaN, kNaN, kNaN};
  r.limits = small_signal_check(r.trace, r.run, chirp_limits(rc));
  if (!r.completed() || r.trace.size() < 2) return r;
  r.response = estimate_frequency_response(r.trace.force_reference, r.trace.force, rc.sample_time(),
                                           evaluated(o));
  if (r.limits.ok) r.figures = closed_loop_figures(r.response);
  return r;
}

config::RunConfig impedance_chirp_config(config::RunConfig rc, OperationMode mode, double bv,
                                         const ChirpOptions& o) {
  prepare_experiment(rc, log_name("impedance_chirp", mode));
  rc.loop.duration = o.sweep() + o.rest;
  SrparControllerParams& p = rc.controller.srpar;
  p.reference = ReferenceType::kImpedance;
  p.impedance.trajectory = chirp(o);
  p.impedance.gains.damping = bv;
  hold_mode(rc, mode);
  return rc;
}

ImpedanceChirpReport experiment_impedance_chirp(const config::RunConfig& base, OperationMode mode,
                                                double bv, const ChirpOptions& o,
                                                const run::RunHooks& hooks) {
  const config::RunConfig rc = impedance_chirp_config(base, mode, bv, o);
  ImpedanceChirpReport r;
  static_cast<SrparRun&>(r) = record_srpar_run(rc, hooks);
  r.mode = mode;
  r.options = o;
  r.kv = rc.controller.srpar.impedance.gains.stiffness;
  r.bv = bv;
  r.stiffness_low = r.flat_until = r.force_error_at_1hz = kNaN;
  const SrparTrace& tr = r.trace;
  const std::size_t n = tr.size();
  r.limits = small_signal_check(tr, r.run, chirp_limits(rc));
  if (!r.completed() || n < 2) return r;
  const double jac = rc.srpar->platform.jacobian;
  std::vector<double> phi_e(n), torque(n);
  for (std::size_t i = 0; i < n; ++i) {
    phi_e[i] = tr.desired_angle[i] - tr.ankle_angle[i];
    torque[i] = jac * tr.force[i];
  }
  const std::vector<double> f = evaluated(o);
  r.impedance = estimate_frequency_response(phi_e, torque, rc.sample_time(), f);
  r.force = estimate_frequency_response(tr.force_reference, tr.force, rc.sample_time(), f);
  if (!r.limits.ok) return r;
  r.stiffness_low = std::abs(r.impedance.response.front());
  for (std::size_t i = 0; i < r.impedance.size(); ++i) {
    if (std::abs(std::abs(r.impedance.response[i]) / r.kv - 1.0) > 0.1) {
      r.flat_until = f[i];
      break;
    }
  }
  if (o.f_end >= 1.0) {
    const FrequencyResponse at1 =
        estimate_frequency_response(tr.force_reference, tr.force, rc.sample_time(), {1.0});
    r.force_error_at_1hz = 100.0 * std::abs(at1.response[0] - 1.0);
  }
  return r;
}

}  // namespace seactl::experiments
