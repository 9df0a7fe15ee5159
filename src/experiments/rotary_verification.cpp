#include "seactl/experiments/rotary_verification.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "seactl/experiments/srpar_trace.h"
#include "seactl/experiments/trapezoid_experiment.h"
#include "seactl/hal/backends.h"

namespace seactl::experiments {
namespace {

double db(double x) { return 20.0 * std::log10(x); }

/// The controller's approach tolerance (rotary_joint_controller.cpp): a link farther than this
/// from the first waypoint at the first cycle is moved there first.
constexpr double kAtTheWaypoint = 1e-3;

}  // namespace

config::RunConfig rotary_verification_config(const config::RunConfig& base,
                                             const RotaryVerificationOptions& o) {
  // The run file's payload, gains scheduled for it, no payload change (trapezoid_config checks
  // that it is a rotary cascade run and that the rules take its J_l).
  config::RunConfig rc = trapezoid_config(base, std::nullopt, false);
  // The run file's clock (on a rig, real time) and its telemetry log, if it writes one to a
  // file, as build/verify_fourbythree.lcmlog.
  rc.loop.clock = base.loop.clock;
  rc.telemetry.url = base.telemetry.url;
  if (rc.telemetry.enabled && rc.telemetry.url.starts_with("file://")) {
    rc.telemetry.url = "file://build/verify_fourbythree.lcmlog?mode=w";
  }
  RotaryCascadeParams& c = rc.controller.rotary.cascade;
  SignalProfile p = identification::make_multisine(o.excitation, o.rest_time, rc.sample_time());
  p.offset = c.trajectory.waypoints[0];  // about the pose the run starts at
  c.position_reference = p;
  rc.loop.duration = o.rest_time + p.sweep_time + 0.2;
  return rc;
}

LoopSampling rotary_loop_sampling(const config::RunConfig& rc) {
  LoopSampling s;
  s.sampled = true;
  s.sample_time = rc.sample_time();
  s.velocity_cutoff = rc.controller.rotary.velocity_cutoff;
  s.delay_samples = rc.backend == config::BackendKind::kEpos
                        ? 1
                        : rc.sim.command_delay + rc.sim.measurement_delay;
  return s;
}

namespace {

/// Over a window of the run (the measured periods): the motor's speed rms (the drive's), where
/// the Coulomb friction's equivalent viscous friction is taken, and the drive's mean torque,
/// what holds the preload (over whole periods the inertia's, the viscous friction's and, for a
/// motion symmetric about its mean, the Coulomb friction's torques average out).
class MeasuredPeriodsStats final : public loop::LoopObserver {
 public:
  MeasuredPeriodsStats(double from, double to, double ts) : from_(from), to_(to), ts_(ts) {}
  void on_cycle(const loop::CycleRecord& r) noexcept override {
    const double t = static_cast<double>(r.timing.cycle) * ts_;
    if (!r.controlled || t < from_ || t >= to_) return;
    speed_squares_ += r.sample.motor_velocity * r.sample.motor_velocity;
    torque_ += r.sample.command;
    ++n_;
  }
  double motor_speed_rms() const { return n_ > 0 ? std::sqrt(speed_squares_ / count()) : 0.0; }
  double mean_torque() const { return n_ > 0 ? torque_ / count() : 0.0; }

 private:
  double count() const { return static_cast<double>(n_); }
  double from_, to_, ts_, speed_squares_ = 0.0, torque_ = 0.0;
  std::uint64_t n_ = 0;
};

/// The highest line of a multisine [Hz].
double excitation_top_hz(const SignalProfile& m) { return m.harmonics[m.num_lines - 1] / m.period; }

/// A tracking run recorded: q_d and the link encoder's q at every controlled cycle, as lines.
struct TrackingRecord {
  run::RunSummary run;
  TrapezoidFigures figures;
  std::vector<identification::LineResponse> lines;
  double noise = 0.0;  ///< q's rms at the bins no line excites [rad]
  double acceleration_min = 0.0, acceleration_max = 0.0;  ///< q'' over a period [rad/s^2]
  double motor_speed_rms = 0.0;                           ///< over the measured periods [rad/s]
  double mean_torque = 0.0;  ///< the drive's, over the measured periods [N m]
  /// q_d at the first controlled cycle: the waypoint, or the link's pose where the controller
  /// first approached the waypoint (which delays the excitation by the approach's duration).
  double start_reference = 0.0;
};

TrackingRecord record_tracking(const config::RunConfig& rc, const run::RunHooks& hooks) {
  const double ts = rc.sample_time();
  SrparTraceRecorder recorder(static_cast<std::size_t>(rc.cycles()) + 1, ts);
  TrapezoidMetrics metrics;
  const SignalProfile& excitation = rc.controller.rotary.cascade.position_reference;
  MeasuredPeriodsStats stats(identification::measured_start(excitation),
                             identification::measured_end(excitation), ts);
  run::RunHooks h = hooks;
  h.observers.insert(h.observers.begin(), &recorder);
  h.observers.insert(h.observers.begin(), &metrics);
  h.observers.insert(h.observers.begin(), &stats);
  TrackingRecord t;
  t.run = hal::run_rig(rc, h);
  t.figures = metrics.figures();
  if (t.run.outcome != run::RunOutcome::kCompleted) return t;
  const SrparTrace& tr = recorder.trace();
  if (tr.desired_angle.empty()) return t;
  t.start_reference = tr.desired_angle.front();
  if (std::abs(t.start_reference - excitation.offset) > kAtTheWaypoint) return t;  // refused
  const std::size_t n = static_cast<std::size_t>(rc.cycles()) + 1;
  const std::vector<double> u = at_cycles(tr, tr.desired_angle, n, ts);
  const std::vector<double> y = at_cycles(tr, tr.ankle_angle, n, ts);  // the link's q
  t.lines = identification::line_responses(excitation, u, y, ts);
  t.noise = identification::unexcited_rms(excitation, y, ts);
  // The link's acceleration over a period: its lines and their distortion to twice the top
  // line (the friction's, the backlash's), the encoder's counts averaged over the periods.
  // Measured on the shipped joint preloaded with 5 N m: the spring's torque from it 0.42 to
  // 9.55 N m, the plant's own 0.45 to 9.54 (the lines alone gave 1.01 to 9.03).
  const std::vector<double> a =
      identification::periodic_waveform(excitation, y, ts, 2, 2.0 * excitation_top_hz(excitation));
  const auto [lo, hi] = std::minmax_element(a.begin(), a.end());
  t.acceleration_min = *lo;
  t.acceleration_max = *hi;
  t.motor_speed_rms = stats.motor_speed_rms();
  t.mean_torque = stats.mean_torque();
  return t;
}

/// The measured lines against a linear model of the joint under the cascade (position_tracking(),
/// sampled as the rig closes the loops): its prediction at each line and the worst errors.
struct LinearDistance {
  std::vector<std::complex<double>> predicted;
  double gain_db = 0.0, phase_deg = 0.0;
};

LinearDistance linear_distance(const std::vector<VerifiedLine>& lines,
                               const RotaryJointLinearModel& m, const CascadeGains& g,
                               const LoopSampling& sampling, const LineTolerance& tol) {
  LinearDistance d;
  std::vector<VerifiedLine> against;
  for (const VerifiedLine& l : lines) {
    const double w = 2.0 * std::numbers::pi * l.measured.frequency;
    d.predicted.push_back(position_tracking(m, g, w, sampling));
    against.push_back(verify_line(l.measured, d.predicted.back(), tol));
  }
  d.gain_db = worst_gain_error_db(against);
  d.phase_deg = worst_phase_error_deg(against);
  return d;
}

}  // namespace

config::RunConfig rotary_model_config(const config::RunConfig& rc, double preload) {
  config::RunConfig m = rc;
  const RotaryJoint& j = m.rotary->joint;
  m.backend = config::BackendKind::kSim;
  m.loop.clock = config::ClockKind::kSimulated;
  m.telemetry.enabled = false;
  config::SimOptions& s = m.sim;
  s.link_inertia.reset();  // the payload the run file names
  s.payload_file.clear();
  s.backlash = j.backlash > 0.0;
  s.coulomb_friction = j.motor_coulomb > 0.0;
  s.command_delay = rotary_loop_sampling(rc).delay_samples;
  s.measurement_delay = 0;
  s.disturbance_torque = SignalProfile{};
  if (preload != 0.0) {
    s.disturbance_torque.type = SignalProfile::Type::kConstant;
    s.disturbance_torque.offset = preload;
  }
  s.emergency_stop = config::SimEmergencyStopOptions{};
  s.substeps = std::max(s.substeps, 10);
  s.quantize = true;  // the encoders' counts are the joint file's
  return m;
}

RotaryVerificationReport verify_rotary(const config::RunConfig& base,
                                       const RotaryVerificationOptions& o,
                                       const run::RunHooks& hooks) {
  const config::RunConfig rc = rotary_verification_config(base, o);
  const RotaryCascadeParams& c = rc.controller.rotary.cascade;
  const double preload_limit = o.torque_share * rc.rotary->joint.max_torque;
  if (!std::isfinite(o.preload) || std::abs(o.preload) >= preload_limit) {
    char m[200];
    std::snprintf(m, sizeof m,
                  "verify: a preload of %g N m: expected a magnitude below %g N m (%g of the "
                  "joint's max_torque %g N m; the excitation's torque adds to it)",
                  o.preload, preload_limit, o.torque_share, rc.rotary->joint.max_torque);
    throw std::invalid_argument(m);
  }
  RotaryVerificationReport r;
  r.preload = o.preload;
  r.payload = rc.rotary->payload.name;
  r.link_inertia = c.link_inertia;
  r.sampling = rotary_loop_sampling(rc);
  r.backlash = rc.rotary->joint.backlash;
  r.coulomb_friction = rc.rotary->joint.motor_coulomb;
  const RotaryJointLinearModel model = linear_model(rc.rotary->joint, c.link_inertia);
  if (tune_cascade(linear_model(rc.rotary->joint, c.gain_link_inertia), c.velocity_crossover,
                   r.gains) != TuningStatus::kOk) {
    throw std::invalid_argument("verify: the tuning rules refuse the run's J_l");  // checked above
  }
  const TrackingRecord measured = record_tracking(rc, hooks);
  r.run = measured.run;
  const TrapezoidFigures& f = measured.figures;
  r.peak_torque = f.max_abs_torque;
  r.torque_limit = rc.rotary->joint.max_torque;
  r.i2t_peak = r.run.watchdog_peaks.i2t_load;
  r.torque_limit_fraction = f.torque_limit_fraction;
  std::string why = rotary_limits_bound(f, r.i2t_peak, r.torque_limit, o.torque_share, o.i2t_limit);
  const auto differs = [&why](const std::string& s) {
    if (!why.empty()) why += "; ";
    why += s;
  };
  char b[320];
  const double waypoint = c.position_reference.offset;
  if (!r.completed()) {
    differs("the run did not complete: " + r.run.stop_reason);
  } else if (std::abs(measured.start_reference - waypoint) > kAtTheWaypoint) {
    std::snprintf(b, sizeof b,
                  "the link started at %.4f rad, %.4f rad from the trajectory's first waypoint "
                  "(%.4f): the approach to it delayed the excitation, and its periods are not "
                  "where they are read. Bring the link to the waypoint (a run of the run file "
                  "ends there) and verify again",
                  measured.start_reference, measured.start_reference - waypoint, waypoint);
    differs(b);
  } else if (!why.empty()) {
    why = "a limit bound, so the response is the limit's, not the loop's: " + why;
  } else {
    // The prediction: the same run on the joint the run file describes (its payload, its
    // backlash and Coulomb friction), simulated, the command as late as the backend's.
    // The torque across the spring over a period (tau_s = preload - J_l q''): with a preload
    // larger than the excitation's J_l q'' it never changes sign, and the gap is not crossed.
    // The preload the drive held: over whole periods the motor's mean torque is minus the
    // spring's (J_m theta'' = tau_s + tau - f_m theta' - C_m sgn theta', the inertia's and
    // the viscous friction's means 0 over whole periods, the Coulomb friction's near 0 for a
    // motion symmetric about its mean), and the spring's the link's load (J_l q'' = tau_ext -
    // tau_s). Measured on the simulated joint: 4.88-4.98 N m for 5 (the Coulomb friction's
    // bias, at 0.010 and 0.015 rad rms, every disk), -0.10 with none.
    r.measured_preload = -measured.mean_torque;
    if (std::abs(r.measured_preload - o.preload) > o.preload_tolerance) {
      std::snprintf(b, sizeof b,
                    "the drive held the link with %.2f N m on average over the measured periods, "
                    "where the prediction has a preload of %.2f N m (allowed +-%.2f): is the "
                    "weight on the link the one declared (--preload, its mass and lever)?",
                    r.measured_preload, o.preload, o.preload_tolerance);
      differs(b);
    }
    r.spring_torque_min = r.measured_preload - c.link_inertia * measured.acceleration_max;
    r.spring_torque_max = r.measured_preload - c.link_inertia * measured.acceleration_min;
    const TrackingRecord predicted = record_tracking(rotary_model_config(rc, o.preload), {});
    if (predicted.run.outcome != run::RunOutcome::kCompleted ||
        predicted.lines.size() != measured.lines.size()) {
      throw std::logic_error("verify: the joint file's model did not complete the run: " +
                             predicted.run.stop_reason);
    }
    const LineTolerance tol = o.tolerance();
    r.predicted_peak_db = -1e300;
    for (std::size_t i = 0; i < measured.lines.size(); ++i) {
      const identification::LineResponse& l = measured.lines[i];
      const std::complex<double> p = predicted.lines[i].response;
      r.predicted_peak_db = std::max(r.predicted_peak_db, db(std::abs(p)));
      r.lines.push_back(verify_line(l, p, tol, predicted.lines[i].standard_error));
    }
    r.tracking_noise = measured.noise;
    const LinesVerdict v = judge_lines(r.lines);
    r.measured_peak_db = v.measured_peak_db;
    r.peak_frequency_hz = v.peak_frequency_hz;
    r.worst_gain_excess_db = v.worst_gain_excess_db;
    r.worst_phase_excess_deg = v.worst_phase_excess_deg;
    r.worst_gain_hz = v.worst_gain_hz;
    r.worst_phase_hz = v.worst_phase_hz;
    const std::string lines_why = lines_verdict_text(r.lines, v, tol, "the link");
    if (!lines_why.empty()) differs(lines_why);
    // The rules' linear loop's distance: the same comparison, against it.
    LinearDistance linear = linear_distance(r.lines, model, r.gains, r.sampling, tol);
    r.linear = std::move(linear.predicted);
    r.linear_gain_error_db = linear.gain_db;
    r.linear_phase_error_deg = linear.phase_deg;
    // The Coulomb friction as a viscous one: for a speed that is a sum of many lines of random
    // phases (near Gaussian, rms sigma) a relay C_m sgn(v) passes C_m sqrt(2 / pi) / sigma of it
    // (Booton's random-input describing function, E[v C_m sgn v] / sigma^2), so the linear model
    // with f_m + that in place of f_m says how much of its distance the friction is.
    r.motor_speed_rms = measured.motor_speed_rms;
    RotaryJointLinearModel equivalent = model;
    if (r.coulomb_friction > 0.0 && r.motor_speed_rms > 0.0) {
      equivalent.fm += r.coulomb_friction * std::sqrt(2.0 / std::numbers::pi) / r.motor_speed_rms;
    }
    r.equivalent_friction = equivalent.fm;
    const LinearDistance eq = linear_distance(r.lines, equivalent, r.gains, r.sampling, tol);
    r.equivalent_gain_error_db = eq.gain_db;
    r.equivalent_phase_error_deg = eq.phase_deg;
  }
  r.pass = why.empty();
  r.why = why;
  return r;
}

std::string rotary_verification_yaml(const RotaryVerificationReport& r,
                                     const config::RunConfig& base,
                                     const RotaryVerificationOptions& o) {
  std::ostringstream y;
  y.precision(10);
  y << "# seactl verify: the rotary joint's tracking q / q_d measured in closed loop (a multisine "
       "on the\n# position reference) beside the cascade's prediction for the run file's joint "
       "and payload.\n";
  y << "kind: seactl_verification\n";
  y << "rig: fourbythree_joint\n";
  y << "run_file: " << base.file.string() << "\n";
  y << "config_hash: " << base.config_hash << "\n";
  y << "backend: " << (base.backend == config::BackendKind::kEpos ? "epos" : "sim") << "\n";
  y << "payload: " << r.payload << "\n";
  y << "link_inertia: " << r.link_inertia << "   # [kg m^2], the prediction's\n";
  y << "delay: " << r.sampling.delay_samples << "   # samples, the prediction's\n";
  y << "excitation: {rms: " << o.excitation.rms << ", f_min: " << o.excitation.f_min
    << ", f_max: " << o.excitation.f_max << ", lines: " << o.excitation.lines
    << ", period: " << o.excitation.period << ", periods: " << o.excitation.periods
    << ", amplitude_exponent: " << o.excitation.amplitude_exponent << "}\n";
  y << "tolerance: {gain_db: " << o.gain_tolerance_db << ", phase_deg: " << o.phase_tolerance_deg
    << ", to_hz: " << o.compare_to_hz << ", plus: 3 standard errors}\n";
  y << "pass: " << (r.pass ? "true" : "false") << "\n";
  std::string why = r.why;
  for (char& ch : why) {
    if (ch == '"') ch = '\'';
  }
  y << "why: \"" << why << "\"\n";
  y << "peak_torque_nm: " << r.peak_torque << "\n";
  y << "i2t: " << r.i2t_peak << "\n";
  y << "tracking_noise_rad: " << r.tracking_noise << "\n";
  y << "preload_nm: " << r.preload << "\n";
  y << "measured_preload_nm: " << r.measured_preload << "   # minus the drive's mean torque\n";
  y << "spring_torque_nm: [" << r.spring_torque_min << ", " << r.spring_torque_max
    << "]   # over a period: tau_s = preload - J_l q''\n";
  y << "crosses_gap: " << (r.crosses_gap() ? "true" : "false") << "\n";
  y << "# [f Hz, measured re, im, standard error, predicted re, im, compared, linear re, im,\n"
       "#  predicted standard error]:\n"
       "# predicted by the joint file's model simulated (its backlash and Coulomb friction), "
       "linear\n"
       "# the tuning rules' model (position_tracking)\n";
  y << "lines:\n";
  for (std::size_t i = 0; i < r.lines.size(); ++i) {
    const VerifiedLine& v = r.lines[i];
    y << "  - [" << v.measured.frequency << ", " << v.measured.response.real() << ", "
      << v.measured.response.imag() << ", " << v.measured.standard_error << ", "
      << v.predicted.real() << ", " << v.predicted.imag() << ", " << (v.compared ? "true" : "false")
      << ", " << r.linear[i].real() << ", " << r.linear[i].imag() << ", "
      << v.predicted_standard_error << "]\n";
  }
  return y.str();
}

}  // namespace seactl::experiments
