#include "seactl/config/run_config.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "seactl/config/discrete_filter_file.h"
#include "seactl/config/epos_homing_config.h"
#include "seactl/config/input_file.h"
#include "seactl/config/patient.h"
#include "seactl/config/rotary_joint.h"
#include "seactl/config/rrdmjls_design_config.h"
#include "seactl/config/rrdmjls_gain_table_file.h"
#include "seactl/config/srpar_platform.h"
#include "seactl/config/telemetry_url.h"
#include "seactl/config/urdf_model.h"
#include "seactl/control/sea_tuning_rules.h"

namespace seactl::config {
namespace {

/// The longest time a run file may name (a run's duration, a step, a sweep): 30 days. A run
/// longer than that is a mistake, and its cycle count stays exact.
constexpr double kMaxRunTime = 30.0 * 86400.0;  // [s]

/// A number for an error message: 6 significant digits ("523.6", not "523.600000").
std::string short_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

/// supervisor.compliant_stop (every key optional), after the rig is known.
void parse_compliant_stop(const Node& sup, RunConfig& rc) {
  CompliantStopSpec& c = rc.supervisor.compliant_stop;
  const std::optional<Node> n = sup.find("compliant_stop");
  if (!n) return;
  if (rc.rig != RigKind::kSrpar) {
    n->fail_expected(
        "no compliant_stop section: the rotary joint's position cascade holds its payload, so "
        "its controlled stop is the braking stop (supervisor.braking_stop, docs/safety.md)");
  }
  n->expect_keys({"ramp_time", "timeout", "rest_force"});
  // Long enough that the ramp's rate (pi F_d / 2 T) asks nothing sudden of the drive, short
  // enough that a stop is a stop.
  c.ramp_time = n->number_or("ramp_time", c.ramp_time, Range::closed(0.05, 5.0, "s"));
  c.timeout = n->number_or(
      "timeout", c.timeout,
      Range{c.ramp_time, 30.0, false, true, "s, above compliant_stop.ramp_time and at most 30"});
  const double force_limit = rc.srpar->ankle.effort / rc.srpar->platform.jacobian;
  c.rest_force =
      n->number_or("rest_force", c.rest_force,
                   Range{0.0, 0.5 * force_limit, false, true,
                         "N, above 0 and at most half the spring-force limit (URDF effort / J)"});
}

/// supervisor.braking_stop (every key optional), after the rig is known: the rotary joint's.
void parse_braking_stop(const Node& sup, RunConfig& rc) {
  BrakingStopSpec& b = rc.supervisor.braking_stop;
  const std::optional<Node> n = sup.find("braking_stop");
  if (!n) return;
  if (rc.rig != RigKind::kRotaryJoint) {
    n->fail_expected(
        "no braking_stop section: the SRPAR's controlled stop is the compliant stop "
        "(supervisor.compliant_stop, docs/safety.md)");
  }
  n->expect_keys({"timeout", "rest_velocity", "deceleration"});
  // Long enough for the brake from the URDF velocity on the trajectory's deceleration, short
  // enough that a stop is a stop.
  b.timeout = n->number_or("timeout", b.timeout,
                           Range{0.0, 30.0, false, true, "s, above 0 and at most 30"});
  const double v = rc.rotary->urdf_joint.velocity;
  b.rest_velocity = n->number_or(
      "rest_velocity", b.rest_velocity,
      Range{0.0, 0.5 * v, false, true, "rad/s, above 0 and at most half the URDF velocity limit"});
  // At most what the drive's torque gives the motor and the bare link (the trajectory's bound).
  if (n->has("deceleration")) {
    const RotaryRig& r = *rc.rotary;
    const double a_max =
        r.joint.max_torque / (r.joint.motor_inertia + r.urdf_joint.child_axis_inertia);
    b.deceleration = n->number(
        "deceleration", Range{0.0, a_max, false, true,
                              "rad/s^2, at most drive.max_torque / (J_m + J_l of the bare link)"});
  }
}

/// supervisor.watchdogs (every key optional), after the rig is known: the bounds are the rig's.
void parse_watchdogs(const Node& sup, RunConfig& rc) {
  WatchdogSpec& w = rc.supervisor.watchdogs;
  const std::optional<Node> n = sup.find("watchdogs");
  if (!n) return;
  n->expect_keys({"action", "current_window", "current_rms_limit", "i2t_limit",
                  "oscillation_cutoff", "oscillation_window", "oscillation_share",
                  "oscillation_floor", "tracking_bound", "tracking_time"});
  const bool srpar = rc.rig == RigKind::kSrpar;
  if (n->has("action")) {
    w.stop = n->choice<bool>("action", {{"stop", true}, {"report", false}});
    // Only the paper's idealized drive may run on with a watchdog tripped: it has no winding
    // to heat and is nobody's motor; the summary still says when each would have stopped it.
    // On backend epos that is the virtual drive (a canhub's unix: bus; the master also refuses
    // at boot a drive that does not name itself seactl's virtual drive of this plant).
    const bool virtual_bus = rc.backend == BackendKind::kEpos && rc.epos.bus.starts_with("unix:");
    if (!w.stop && (!(rc.backend == BackendKind::kSim || virtual_bus) || !srpar ||
                    rc.sim.drive_model != SimDriveModel::kPaper)) {
      n->at("action").fail_expected(
          "stop: 'report' is for the paper's idealized drive only (sim.drive_model: paper, on "
          "backend sim or the virtual EPOS on a unix: bus); a rig's motor, or a simulation of "
          "one, is stopped");
    }
    rc.epos.require_virtual_drive = !w.stop && rc.backend == BackendKind::kEpos;
  }
  // The motor's current limit (SRPAR: the drive's; rotary: max_torque / (N K_t)); the command
  // limit (SRPAR: the drive's speed; rotary: max_torque).
  const double peak_current =
      srpar ? rc.srpar->platform.drive.current_limit
            : rc.rotary->joint.max_torque /
                  (rc.rotary->joint.gear_ratio * rc.rotary->joint.motor_torque_constant);
  const double command_limit =
      srpar ? rc.srpar->platform.drive.max_speed : rc.rotary->joint.max_torque;
  // A window of 10 ms (ten samples) to a minute: shorter is one cycle's noise, longer lets a
  // loop buzz for a minute.
  w.current_window =
      n->number_or("current_window", w.current_window, Range::closed(0.01, 60.0, "s"));
  if (n->has("current_rms_limit")) {
    w.current_rms_limit = n->number("current_rms_limit", Range::closed(0.01, peak_current,
                                                                       "A (up to the motor's "
                                                                       "current limit)"));
  }
  // Below fold-back (1) and above what a warm motor idles at.
  w.i2t_limit = n->number_or("i2t_limit", w.i2t_limit, Range::closed(0.05, 0.99, ""));
  const double nyquist = 0.5 * rc.loop.rate_hz;
  w.oscillation_cutoff =
      n->number_or("oscillation_cutoff", w.oscillation_cutoff,
                   Range::closed(1.0, 0.9 * nyquist, "Hz (up to 0.9 of the loop's Nyquist)"));
  w.oscillation_window =
      n->number_or("oscillation_window", w.oscillation_window, Range::closed(0.01, 10.0, "s"));
  w.oscillation_share =
      n->number_or("oscillation_share", w.oscillation_share, Range::closed(0.01, 0.99, ""));
  if (n->has("oscillation_floor")) {
    w.oscillation_floor = n->number(
        "oscillation_floor", Range::closed(0.0, 0.5 * command_limit,
                                           srpar ? "rad/s (up to half the drive's speed limit)"
                                                 : "N m (up to half drive.max_torque)"));
  }
  if (n->has("tracking_bound")) {
    // SRPAR: a force error up to the spring-force limit (URDF effort / J); rotary: a position
    // error up to the URDF joint's range.
    const double hi = srpar ? rc.srpar->ankle.effort / rc.srpar->platform.jacobian
                            : rc.rotary->urdf_joint.upper - rc.rotary->urdf_joint.lower;
    w.tracking_bound = n->number("tracking_bound",
                                 Range{0.0, hi, false, false,
                                       srpar ? "N (up to the spring-force limit, URDF effort / J)"
                                             : "rad (up to the URDF joint's range)"});
  }
  w.tracking_time = n->number_or("tracking_time", w.tracking_time, Range::closed(0.01, 60.0, "s"));
}

}  // namespace

// sim.simulated_patient: the simulated person (the simulator's file, not a therapist's nor the
// patient model's): their own torque per mode through the muscles' activation lag, each no
// faster than the patient file's push_rate. The impedance estimator's bound on tau_h' is that
// push rate; a simulated patient who pushed faster would test the estimator against a person it
// was not set up for.
void load_simulated_patient(const std::filesystem::path& file, const Patient& patient,
                            SimOptions& s) {
  const Node root = Node::load_file(file);
  root.expect_keys({"name", "patient", "voluntary_torque"});
  root.string("name");
  const std::string of = root.string("patient");
  if (of != patient.name) {
    root.at("patient").fail_expected("the run's patient '" + patient.name + "'");
  }
  const Node vt = root.at("voluntary_torque");
  vt.expect_keys({"activation_time_constant", "fixed", "resistive", "passive"});
  // Muscle activation and deactivation take 10-100 ms (Hill-type activation dynamics).
  s.activation_time_constant =
      vt.number_or("activation_time_constant", 0.0, Range::closed(0.0, 1.0, "s"));
  for (OperationMode m : kAllOperationModes) {
    if (!vt.has(mode_name(m))) continue;
    SignalProfile& p = s.voluntary_torque[mode_index(m)];
    p = parse_voluntary_torque(vt.at(mode_name(m)));
    if (m == OperationMode::kFixed) continue;  // the ankle is locked: nothing is estimated
    const double rate = p.max_rate(s.activation_time_constant);
    const double bound = patient.push_rate[mode_index(m)];
    if (!(rate <= bound * (1.0 + 1e-9))) {
      vt.at(mode_name(m))
          .fail("expected a torque no faster than the patient file's push_rate." +
                std::string(mode_name(m)) + " (" + short_text(bound) +
                " N m/s, the estimator's bound), got one changing at up to " +
                (std::isfinite(rate)
                     ? short_text(rate) + " N m/s"
                     : std::string("infinite N m/s (steps with no activation_time_constant)")));
    }
  }
}

SignalProfile parse_signal_profile(const Node& node, const std::string& unit, double max_abs,
                                   const std::string& limit, double sample_time,
                                   double step_transition) {
  // Every number two-sided: magnitudes within the limit the caller names (the drive's, the
  // URDF's, a person's), frequencies below the Nyquist frequency of the loop (a sine at or above
  // it is sampled as another frequency or not at all), phases within a turn either way, times
  // from 0 (or one loop period, for a sweep) to kMaxRunTime.
  const Range value = Range::closed(-max_abs, max_abs, unit + ", within " + limit);
  const Range amplitude = Range::closed(0.0, max_abs, unit + ", within " + limit);
  const double nyquist = 0.5 / sample_time;
  const std::string below_nyquist = "Hz, below the Nyquist frequency (half the loop rate)";
  SignalProfile s;
  using T = SignalProfile::Type;
  const T type = node.choice<T>("type", {{"zero", T::kZero},
                                         {"constant", T::kConstant},
                                         {"sine", T::kSine},
                                         {"chirp", T::kChirp},
                                         {"steps", T::kSteps}});
  if (type == T::kZero) {
    node.expect_keys({"type"});
    s.type = SignalProfile::Type::kZero;
  } else if (type == T::kConstant) {
    node.expect_keys({"type", "value"});
    s.type = SignalProfile::Type::kConstant;
    s.offset = node.number("value", value);
  } else if (type == T::kSine) {
    node.expect_keys({"type", "amplitude", "frequency", "offset", "phase"});
    s.type = SignalProfile::Type::kSine;
    s.amplitude = node.number("amplitude", amplitude);
    s.frequency = node.number("frequency", Range{0.0, nyquist, false, false, below_nyquist});
    s.offset = node.number_or("offset", 0.0, value);
    s.phase = node.number_or("phase", 0.0,
                             Range::closed(-2.0 * std::numbers::pi, 2.0 * std::numbers::pi,
                                           "rad, within a turn either way"));
  } else if (type == T::kChirp) {
    node.expect_keys({"type", "amplitude", "f_start", "f_end", "sweep_time", "offset"});
    s.type = SignalProfile::Type::kChirp;
    s.amplitude = node.number("amplitude", amplitude);
    s.f_start = node.number("f_start", Range{0.0, nyquist, true, false, below_nyquist});
    s.f_end = node.number("f_end", Range{0.0, nyquist, true, false, below_nyquist});
    s.sweep_time = node.number("sweep_time", Range::closed(sample_time, kMaxRunTime,
                                                           "s, from one loop period to 30 days"));
    s.offset = node.number_or("offset", 0.0, value);
  } else {
    node.expect_keys({"type", "times", "values", "transition_time"});
    s.type = SignalProfile::Type::kSteps;
    s.transition_time = node.number_or(
        "transition_time", step_transition,
        Range::closed(0.0, 10.0, "s, from 0 (sharp steps) to 10 s (each step's blend)"));
    const auto times =
        node.numbers("times", 0, Range::closed(0.0, kMaxRunTime, "s, from 0 to 30 days"));
    const auto values = node.numbers("values", times.size(), value);
    if (times.size() > SignalProfile::kMaxSteps) {
      node.at("times").fail_expected("at most " + std::to_string(SignalProfile::kMaxSteps) +
                                     " steps");
    }
    for (std::size_t i = 0; i < times.size(); ++i) {
      if (i > 0 && !(times[i] > times[i - 1])) {
        node.at("times")[i].fail_expected("times strictly increasing");
      }
      s.step_times[i] = times[i];
      s.step_values[i] = values[i];
    }
    s.num_steps = times.size();
  }
  return s;
}

namespace {

OperationMode parse_mode(const Node& n) {
  const std::string name = n.as_enum({"fixed", "resistive", "passive"});
  return *mode_from_name(name);
}

ModeSwitching parse_mode_switching(const Node& n, double sample_time) {
  ModeSwitching ms;
  ms.type = n.choice<ModeSwitching::Type>("type", {{"schedule", ModeSwitching::Type::kSchedule},
                                                   {"markov", ModeSwitching::Type::kMarkov}});
  if (ms.type == ModeSwitching::Type::kSchedule) {
    n.expect_keys({"type", "times", "modes"});
    ms.type = ModeSwitching::Type::kSchedule;
    ms.times = n.numbers("times", 0, Range::closed(0.0, kMaxRunTime, "s, from 0 to 30 days"));
    const Node modes = n.at("modes");
    if (!modes.is_sequence() || modes.size() != ms.times.size()) {
      modes.fail_expected("a list of " + std::to_string(ms.times.size()) +
                          " modes (one per entry of 'times')");
    }
    for (std::size_t i = 0; i < ms.times.size(); ++i) {
      if (i == 0 && ms.times[0] != 0.0)
        n.at("times")[0].fail_expected("0 (the schedule starts at t = 0)");
      if (i > 0 && !(ms.times[i] > ms.times[i - 1])) {
        n.at("times")[i].fail_expected("times strictly increasing");
      }
      ms.modes.push_back(parse_mode(modes[i]));
    }
  } else {
    n.expect_keys({"type", "initial_mode", "period"});
    ms.type = ModeSwitching::Type::kMarkov;
    ms.initial_mode = parse_mode(n.at("initial_mode"));
    ms.markov_period = n.number(
        "period", Range::closed(sample_time, kMaxRunTime, "s, from one sample time to 30 days"));
    const double ratio = ms.markov_period / sample_time;
    if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
      n.at("period").fail_expected("a whole number of sample times (" +
                                   std::to_string(sample_time) + " s)");
    }
  }
  return ms;
}

// The patient's estimates (Sec. 5.2's future work): impedance estimator, torque observer and the
// impedance detector. controller.mode.estimator is optional; its defaults are the run_default
// values, derived in the README (mode detection): every key is bounded on both sides.
void parse_patient_estimation(const Node& mode, const SrparRig& rig, SrparControllerParams& p) {
  const SrparPlatform& pl = rig.platform;
  const double ts = pl.sample_time;
  const auto& modes = rig.patient.modes;
  const double k_fixed = modes[mode_index(OperationMode::kFixed)].stiffness;
  const double k_res = modes[mode_index(OperationMode::kResistive)].stiffness;
  AnkleImpedanceEstimatorParams& e = p.impedance_estimator;
  e.sample_time = ts;
  e.jacobian = pl.jacobian;
  e.platform_inertia = pl.platform_inertia;
  e.platform_damping = pl.platform_damping;
  e.spring_stiffness = pl.spring_stiffness;
  // angle_error 5e-5 rad: the angle's potentiometer quantization (2.9e-5 rad RMS) and noise
  // (4e-5 rad RMS) per sample, as below; the fit subtracts its covariance (errors in variables).
  e.angle_error = 5e-5;
  // Defaults. filter 10 Hz: 40x the 0.25 Hz therapy motion, a decade below the force loop.
  // memory 0.07 s: the detection delay goal is 150 ms (0.05 / 0.07 / 0.1 s measured: switching
  // agreement 97.3 / 96.1 / 95.8 %, K_h-hat 1 s after a switch 7.2 / 5.0 / 5.8 % off). excitation
  // 2e-4 rad: two steps of the ankle angle the 12-bit potentiometer resolves (1e-4 rad),
  // angle_noise 2e-5 rad: twice the floor the 10 Hz filter leaves of the angle's potentiometer
  // quantization (1e-4 rad steps, 2.9e-5 rad RMS) and 0.5 mV noise (4e-5 rad RMS): their RMS
  // 5e-5 rad times sqrt(17 Hz noise bandwidth / 500 Hz) = 9e-6 rad. load 0.1 N m: 3 steps of the
  // torque the potentiometer resolves (0.03 N m). locked: the geometric mean of
  // the patient's fixed and resistive stiffnesses. min_fit 0.8.
  e.filter_cutoff = 10.0;
  e.memory = 0.07;
  e.excitation_angle = 2e-4;
  e.angle_noise = 2e-5;
  e.load_torque = 0.1;
  e.locked_stiffness = std::sqrt(std::max(k_fixed, 1.0) * std::max(k_res, 1.0));
  e.min_fit = 0.8;
  PatientTorqueObserverParams& o = p.torque_observer;
  o.sample_time = ts;
  o.jacobian = pl.jacobian;
  o.platform_inertia = pl.platform_inertia;
  o.platform_damping = pl.platform_damping;
  o.bandwidth = 5.0;  // above a patient's voluntary torque (<= 3 Hz), below the filter's 10 Hz
  ImpedanceModeDetectorParams& d = p.impedance_detector;
  d.transition = rig.patient.transition_matrix;
  d.sample_time = ts;
  // The CUSUM: a right model leaves the quantization of the torque (0.03 N m per step, through
  // the 10 Hz filter) and its unmodelled dynamics: sigma 0.05 N m; threshold 10, a log-likelihood
  // ratio of e^10. The CUSUM is itself the persistence test: no dwell time on top by default.
  d.dwell_time = 0.0;
  d.residual_noise = 0.05;
  d.threshold = 10.0;
  // Each model's offset (see ImpedanceModeDetector) over the estimator's memory; a restarted
  // one counts after the filter's correlation time (below). The gate: 4 sigma, a prediction
  // difference beyond the residual's noise (measured on 20 + 40 seeds, README).
  d.evidence_gate = 4.0;
  // The patient's fastest push per mode: the patient file's push_rate (a property of the
  // person); the share of K_h-hat it may account for is stiffness_tolerance's default unless
  // the file sets it.
  p.patient_torque_rate = rig.patient.push_rate;
  const double f_max = 0.2 / (2.0 * std::numbers::pi * ts);
  if (mode.has("estimator")) {
    const Node n = mode.at("estimator");
    n.expect_keys({"filter_cutoff", "memory", "excitation_angle", "angle_noise", "load_torque",
                   "locked_stiffness", "min_fit", "observer_bandwidth", "dwell_time",
                   "residual_noise", "threshold", "evidence_gate", "patient_torque_rate",
                   "stiffness_tolerance"});
    const Range filter{0.0, f_max, false, true, "Hz, with 2 pi f T_s <= 0.2"};
    e.filter_cutoff = n.number_or("filter_cutoff", e.filter_cutoff, filter);
    e.memory = n.number_or("memory", e.memory, Range::closed(10.0 * ts, 10.0, "s"));
    e.angle_noise = n.number_or("angle_noise", e.angle_noise, Range::closed(1e-7, 1e-2, "rad"));
    e.excitation_angle =
        n.number_or("excitation_angle", e.excitation_angle, Range::closed(1e-6, 0.1, "rad"));
    if (!(e.excitation_angle > e.angle_noise)) {
      n.at(n.has("excitation_angle") ? "excitation_angle" : "angle_noise")
          .fail_expected("excitation_angle above angle_noise (" + std::to_string(e.angle_noise) +
                         " rad)");
    }
    e.load_torque =
        n.number_or("load_torque", e.load_torque, Range{0.0, 100.0, false, true, "N m"});
    e.locked_stiffness = n.number_or("locked_stiffness", e.locked_stiffness,
                                     Range{0.0, 1e9, false, true, "N m/rad"});
    e.min_fit = n.number_or("min_fit", e.min_fit, Range{0.0, 1.0, false, false, "share"});
    o.bandwidth = n.number_or("observer_bandwidth", o.bandwidth, filter);
    d.dwell_time = n.number_or("dwell_time", d.dwell_time, Range::closed(0.0, 1.0, "s"));
    d.residual_noise =
        n.number_or("residual_noise", d.residual_noise, Range{0.0, 10.0, false, true, "N m"});
    d.threshold = n.number_or("threshold", d.threshold, Range{0.0, 1e6, false, true, "-"});
    d.evidence_gate =
        n.number_or("evidence_gate", d.evidence_gate, Range::closed(0.0, 100.0, "residual_noise"));
    p.stiffness_tolerance = n.number_or("stiffness_tolerance", p.stiffness_tolerance,
                                        Range{0.0, 1.0, false, true, "share of K_h-hat"});
    if (n.has("patient_torque_rate")) {
      const Node r = n.at("patient_torque_rate");
      r.expect_keys({"resistive", "passive"});
      for (OperationMode m : {OperationMode::kResistive, OperationMode::kPassive}) {
        double& rate = p.patient_torque_rate[mode_index(m)];
        rate = r.number_or(mode_name(m), rate, Range::closed(0.0, 1e4, "N m/s"));
      }
    }
  }
  d.offset_memory = e.memory;
  // The state-variable filter's correlation time 1 / (zeta w_c) in samples (23 at 10 Hz).
  d.min_offset_samples =
      std::max(1, static_cast<int>(std::lround(1.0 / (StateVariableFilter::kZeta * 2.0 *
                                                      std::numbers::pi * e.filter_cutoff * ts))));
  const AnkleImpedance& initial = modes[mode_index(p.initial_mode)];
  e.initial_stiffness = initial.stiffness;
  e.initial_damping = initial.damping;
  e.initial_inertia = initial.inertia;
  for (OperationMode m : kAllOperationModes) {
    d.stiffness[mode_index(m)] = modes[mode_index(m)].stiffness;
    d.damping[mode_index(m)] = modes[mode_index(m)].damping;
    d.inertia[mode_index(m)] = modes[mode_index(m)].inertia;
    p.patient_inertia[mode_index(m)] = modes[mode_index(m)].inertia;
    p.patient_damping[mode_index(m)] = modes[mode_index(m)].damping;
    p.patient_stiffness[mode_index(m)] = modes[mode_index(m)].stiffness;
  }
  p.estimate_patient = true;
  if (p.detector_kind == ModeDetectorKind::kImpedance) {
    if (const char* why = ImpedanceModeDetector::check(d)) {
      mode.at("detector")
          .fail_expected(std::string("a patient the impedance detector can tell "
                                     "apart: ") +
                         why);
    }
  }
  // What the constructors would refuse, refused here with the file named (cannot happen with
  // the ranges above; kept so the two checks cannot drift apart).
  if (const char* why = AnkleImpedanceEstimator::check(e)) mode.fail_expected(why);
  if (const char* why = PatientTorqueObserver::check(o)) mode.fail_expected(why);
}

EposOptions parse_epos(const Node& n) {
  n.expect_keys({"bus",
                 "node_id",
                 "master_node_id",
                 "device",
                 "device_description",
                 "velocity_notation",
                 "quick_stop_deceleration",
                 "sdo_timeout_ms",
                 "sdo_retries",
                 "boot_timeout_ms",
                 "boot_attempts",
                 "heartbeat_producer_ms",
                 "drive_heartbeat_consumer_ms",
                 "drive_heartbeat_ms",
                 "heartbeat_timeout_ms",
                 "sync_window_us",
                 "lockstep_window_ms",
                 "homing",
                 "home_check",
                 "restart_after_power_cycle",
                 "emergency_stop_input"});
  EposOptions e;
  e.bus = n.string("bus");
  const bool unix_bus = e.bus.starts_with("unix:") && e.bus.size() > 5 && e.bus.size() < 5 + 108;
  const bool can_bus = e.bus.starts_with("socketcan:") && e.bus.size() > 10 && e.bus.size() < 26;
  if (!unix_bus && !can_bus) {
    n.at("bus").fail_expected(
        "'unix:PATH' (a seactl canhub) or 'socketcan:IFACE' (e.g. socketcan:can0)");
  }
  e.node_id = static_cast<int>(n.integer("node_id", 1, 127));
  const auto optional_int = [&n](std::string_view key, int fallback, long long lo, long long hi) {
    return n.has(key) ? static_cast<int>(n.integer(key, lo, hi)) : fallback;
  };
  e.master_node_id = optional_int("master_node_id", 127, 1, 127);
  if (e.master_node_id == e.node_id) {
    n.at("master_node_id").fail_expected("a node-ID other than the drive's node_id");
  }
  if (n.has("device")) {
    e.device = n.choice<EposDevice>("device",
                                    {{"epos4", EposDevice::kEpos4}, {"epos2", EposDevice::kEpos2}});
  }
  if (n.has("emergency_stop_input")) {
    // The bit of the drive's digital-input object the operator's switch sets, on a
    // normally-closed circuit (1 while released); checked against the device in
    // check_emergency_stop_bit, once the device is known to suit the rig.
    const Node in = n.at("emergency_stop_input");
    in.expect_keys({"bit"});
    e.emergency_stop_bit = static_cast<int>(in.integer("bit", 0, 31));
  }
  if (n.has("device_description")) {
    const std::filesystem::path p = n.path("device_description");
    std::error_code ec;
    if (!std::filesystem::is_regular_file(p, ec)) {
      n.at("device_description")
          .fail_expected("an EDS or DCF file (the drive's device description, CiA 306); '" +
                         p.string() + "' is not a regular file");
    }
    e.device_description = p.string();
  }
  e.velocity_notation =
      optional_int("velocity_notation", e.device == EposDevice::kEpos4 ? -1 : 0, -3, 0);
  if (e.device == EposDevice::kEpos2 && e.velocity_notation != 0) {
    n.at("velocity_notation").fail_expected("0 for an EPOS2 (its velocity unit is rpm)");
  }
  e.sdo_timeout_ms = optional_int("sdo_timeout_ms", 50, 1, 10000);
  e.sdo_retries = optional_int("sdo_retries", 2, 0, 10);
  e.boot_timeout_ms = optional_int("boot_timeout_ms", 2000, 10, 60000);
  e.boot_attempts = optional_int("boot_attempts", 3, 1, 20);
  e.heartbeat_producer_ms = optional_int("heartbeat_producer_ms", 10, 1, 65535);
  e.drive_heartbeat_consumer_ms = optional_int("drive_heartbeat_consumer_ms", 50, 1, 65535);
  if (e.drive_heartbeat_consumer_ms <= e.heartbeat_producer_ms) {
    n.at(n.has("drive_heartbeat_consumer_ms") ? "drive_heartbeat_consumer_ms"
                                              : "heartbeat_producer_ms")
        .fail_expected(
            "drive_heartbeat_consumer_ms above heartbeat_producer_ms (CiA 301: the consumer "
            "time must exceed the producer time)");
  }
  e.drive_heartbeat_ms = optional_int("drive_heartbeat_ms", 10, 1, 65535);
  e.heartbeat_timeout_ms = optional_int("heartbeat_timeout_ms", 50, 1, 65535);
  if (e.heartbeat_timeout_ms <= e.drive_heartbeat_ms) {
    n.at(n.has("heartbeat_timeout_ms") ? "heartbeat_timeout_ms" : "drive_heartbeat_ms")
        .fail_expected("heartbeat_timeout_ms above drive_heartbeat_ms");
  }
  e.sync_window_us = optional_int("sync_window_us", 800, 50, 1000);
  if (n.has("quick_stop_deceleration")) {
    // From a motor's crawl (10 rad/s^2: 5,000 rpm in 52 s) to what no motor does (1e6).
    e.quick_stop_deceleration =
        n.number("quick_stop_deceleration", Range::closed(10.0, 1e6, "rad/s^2"));
  }
  e.lockstep_window_ms = optional_int("lockstep_window_ms", 200, 1, 10000);
  parse_epos_homing(n, e);
  return e;
}

/// EPOS4: 0x60FD, whose bits 16-31 are the manufacturer's (the inputs configured as general
/// purpose by 0x3142 show there; 0-2 are the limit and home switches, 3-15 reserved, CiA 402);
/// EPOS2: 0x2071:01, 16 bits of input functionalities.
void check_emergency_stop_bit(const Node& epos, const EposOptions& e) {
  if (!e.emergency_stop_bit) return;
  const bool epos4 = e.device == EposDevice::kEpos4;
  const int bit = *e.emergency_stop_bit;
  if (epos4 ? bit >= 16 : bit <= 15) return;
  epos.at("emergency_stop_input")
      .at("bit")
      .fail_expected(epos4
                         ? "a bit in [16, 31] of the EPOS4's 0x60FD (its manufacturer bits, where "
                           "the general-purpose inputs show; 0-2 are the limit and home "
                           "switches, 3-15 reserved)"
                         : "a bit in [0, 15] of the EPOS2's 0x2071:01 (16 bits of input "
                           "functionalities)");
}

SimOptions parse_sim(const Node& n, const RunConfig& rc, double sample_time) {
  const bool srpar = rc.rig == RigKind::kSrpar;
  SimOptions s;
  if (srpar) {
    n.expect_keys({"seed", "substeps", "drive_model", "command_delay", "mode_switching",
                   "patient_torque", "simulated_patient", "voluntary_torque", "sensors",
                   "emergency_stop", "platform", "patient"});
    s.drive_model = n.choice<SimDriveModel>(
        "drive_model", {{"paper", SimDriveModel::kPaper}, {"rig", SimDriveModel::kRig}});
  } else {
    n.expect_keys({"seed", "substeps", "command_delay", "external_torque", "sensors",
                   "coulomb_friction", "backlash", "emergency_stop", "payload"});
  }
  s.command_delay = static_cast<int>(n.integer("command_delay", 0, 4));
  s.seed = static_cast<std::uint64_t>(n.integer("seed", 0, (1LL << 62)));
  s.substeps = static_cast<int>(n.integer("substeps", 1, 1000));
  if (srpar) {
    s.mode_switching = parse_mode_switching(n.at("mode_switching"), sample_time);
    // The patient's torque on the ankle: a healthy adult's maximal plantarflexion is ~150 N m.
    s.disturbance_torque = parse_signal_profile(
        n.at("patient_torque"), "N m", 150.0,
        "a person's ankle torque (maximal plantarflexion ~150 N m)", sample_time);
    s.simulated_patient_file = n.path("simulated_patient");
    load_simulated_patient(s.simulated_patient_file, rc.srpar->patient, s);
    if (n.has("platform")) {
      // The plant's own platform: the same loop rate as the run's (the models are sampled at it).
      s.platform_file = n.path("platform");
      s.platform = load_srpar_platform(s.platform_file);
      if (s.platform->sample_time != rc.srpar->platform.sample_time) {
        n.at("platform")
            .fail_expected("a platform with the run's sample_time (" +
                           std::to_string(rc.srpar->platform.sample_time) + " s)");
      }
    }
    if (n.has("patient")) {
      // The simulated person's ankle, checked as any patient file is.
      s.patient_file = n.path("patient");
      s.patient = load_patient(s.patient_file, sample_time).patient;
    }
    if (n.has("voluntary_torque")) {
      s.patient_voluntary_torque =
          n.choice<bool>("voluntary_torque", {{"patient", true}, {"none", false}});
    }
  } else {
    // A torque from outside on the link: beyond the joint's URDF effort it breaks the joint.
    const UrdfJoint& u = rc.rotary->urdf_joint;
    s.disturbance_torque = parse_signal_profile(
        n.at("external_torque"), "N m", u.effort,
        "the URDF effort limit of joint '" + u.name + "' (" + short_text(u.effort) + " N m)",
        sample_time);
    s.coulomb_friction = n.boolean("coulomb_friction");
    s.backlash = n.boolean("backlash");
    if (n.has("payload")) {
      // The payload the simulated joint carries, checked as any payload file is.
      s.payload_file = n.path("payload");
      s.link_inertia = u.child_axis_inertia + load_payload(s.payload_file).axis_inertia;
    }
  }
  const Node sensors = n.at("sensors");
  if (srpar) {
    sensors.expect_keys({"quantize", "potentiometer_noise", "measurement_delay"});
    // Noise at the ADC input: at most the potentiometer's full scale (its supply voltage).
    const double full_scale = rc.srpar->platform.spring_potentiometer.supply_voltage;
    s.potentiometer_noise = sensors.number(
        "potentiometer_noise",
        Range::closed(0.0, full_scale,
                      "V rms, at most the potentiometer's full scale (its supply_voltage, " +
                          short_text(full_scale) + " V)"));
  } else {
    sensors.expect_keys({"quantize", "measurement_delay"});
  }
  s.quantize = sensors.boolean("quantize");
  s.measurement_delay = static_cast<int>(sensors.integer("measurement_delay", 0, 1));
  if (n.has("emergency_stop")) {
    // The simulated rig's switch: present (wired, released) with the section, pressed or lost
    // at a time of the run. A time past the run's end would never happen: refused.
    const Node e = n.at("emergency_stop");
    e.expect_keys({"press_at", "lost_at"});
    s.emergency_stop.wired = true;
    const Range within = Range::closed(0.0, rc.loop.duration,
                                       "s from the loop's start, within the run (loop.duration)");
    if (e.has("press_at")) s.emergency_stop.press_at = e.number("press_at", within);
    if (e.has("lost_at")) s.emergency_stop.lost_at = e.number("lost_at", within);
  }
  return s;
}

/// The tuning rules' box, checked where J_l enters: a payload outside it is refused at load.
void check_tuning_box(const RotaryJoint& j, double link_inertia, int velocity_crossover,
                      const Node& at, const std::string& what) {
  const RotaryJointLinearModel m = linear_model(j, link_inertia);
  const TuningStatus s = validate_tuning_input(m, velocity_crossover);
  if (s == TuningStatus::kOk) return;
  const ReducedJoint r = reduce_joint(m);
  at.fail(what + " gives J_l = " + std::to_string(link_inertia) + " kg m^2, J_l-hat = " +
          std::to_string(r.link_inertia) + ", f_m-hat = " + std::to_string(r.motor_friction) +
          ", h-hat = " + std::to_string(r.spring_damping) + ": " + std::string(to_string(s)) +
          " (Eqs. 6, 17-18; the rules are not extrapolated)");
}

TrapezoidTrajectoryParams parse_trapezoid(const Node& n, const UrdfJoint& urdf,
                                          const Range& acceleration) {
  enum class TrajectoryType : std::uint8_t { kTrapezoid };
  n.choice<TrajectoryType>("type", {{"trapezoid", TrajectoryType::kTrapezoid}});
  n.expect_keys({"type", "waypoints", "max_velocity", "max_acceleration", "start", "dwell"});
  TrapezoidTrajectoryParams t;
  const std::vector<double> w = n.numbers(
      "waypoints", 0,
      Range::closed(-2.0 * std::numbers::pi, 2.0 * std::numbers::pi, "rad, within a turn"));
  if (w.size() > TrapezoidTrajectoryParams::kMaxWaypoints) {
    n.at("waypoints").fail_expected("at most 16 waypoints");
  }
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (w[i] < urdf.lower || w[i] > urdf.upper) {
      n.at("waypoints")[i].fail_expected(
          "a position within the URDF limits [" + std::to_string(urdf.lower) + ", " +
          std::to_string(urdf.upper) + "] rad of joint '" + urdf.name + "'");
    }
    t.waypoints[i] = w[i];
  }
  t.num_waypoints = w.size();
  t.max_velocity = n.number("max_velocity", Range::positive_up_to(1e3, "rad/s"));
  if (t.max_velocity > urdf.velocity) {
    n.at("max_velocity")
        .fail_expected("at most the URDF velocity limit " + std::to_string(urdf.velocity) +
                       " rad/s of joint '" + urdf.name + "'");
  }
  t.max_acceleration = n.number("max_acceleration", acceleration);
  t.start = n.number("start", Range::closed(0.0, kMaxRunTime, "s, from 0 to 30 days"));
  t.dwell = n.number("dwell", Range::closed(0.0, kMaxRunTime, "s, from 0 to 30 days"));
  return t;
}

/// controller.cascade of a rotary run file: the rules' w_dv, the gains' schedule, the trapezoid
/// and the payload changes, every J_l checked against the tuning rules' box.
void parse_cascade(const Node& n, const RunConfig& rc, ControllerSpec& c, double ts,
                   const Node& prescription) {
  if (n.has("payload_schedule")) {
    n.at("payload_schedule")
        .fail_expected(
            "no payload_schedule here: the payload changes a task plans are its prescription's "
            "(the run file's prescription: payload_schedule)");
  }
  n.expect_keys(
      {"velocity_crossover", "gains", "bumpless_time_constant", "trajectory", "inertia_estimate"});
  const RotaryRig& rig = *rc.rotary;
  RotaryCascadeParams& p = c.rotary.cascade;
  p.velocity_crossover =
      static_cast<int>(n.integer("velocity_crossover", TuningRuleBox::kVelocityCrossoverMin,
                                 TuningRuleBox::kVelocityCrossoverMax));
  p.gains = n.choice<GainSchedule>(
      "gains", {{"scheduled", GainSchedule::kScheduled}, {"frozen", GainSchedule::kFrozen}});
  const bool scheduled = p.gains == GainSchedule::kScheduled;
  p.link_inertia = rig.link_inertia;
  // Frozen gains are the no-payload ones: J_l of the URDF link alone.
  p.gain_link_inertia = scheduled ? rig.link_inertia : rig.urdf_joint.child_axis_inertia;
  if (scheduled) {
    const RotaryJointLinearModel m = linear_model(rig.joint, p.gain_link_inertia);
    const TuningStatus s = validate_tuning_input(m, p.velocity_crossover);
    if (s != TuningStatus::kOk) {
      prescription.at("payload").fail_expected(
          "a payload within the tuning rules' box: payload '" + rig.payload.name +
          "' gives J_l = " + std::to_string(p.gain_link_inertia) +
          " kg m^2, J_l-hat = " + std::to_string(reduce_joint(m).link_inertia) + ": " +
          std::string(to_string(s)) + " (Eqs. 6, 17-18; the rules are not extrapolated)");
    }
  } else {
    check_tuning_box(rig.joint, p.gain_link_inertia, p.velocity_crossover, n.at("gains"),
                     "the link without payload");
  }
  p.law.sample_time = ts;
  p.law.max_torque = rig.joint.max_torque;
  p.law.bumpless_time_constant =
      n.number("bumpless_time_constant", Range{0.0, 10.0, false, true, "s"});
  // The most the drive's torque gives the motor and the bare link (the payload only slows it):
  // an acceleration beyond it is not one the joint can follow.
  const double a_max =
      rig.joint.max_torque / (rig.joint.motor_inertia + rig.urdf_joint.child_axis_inertia);
  const Range acceleration{0.0, a_max, false, true,
                           "rad/s^2, at most drive.max_torque / (J_m + J_l of the bare link)"};
  p.trajectory = parse_trapezoid(n.at("trajectory"), rig.urdf_joint, acceleration);
  if (const std::optional<Node> ie = n.find("inertia_estimate")) {
    // Beyond the paper: the link-inertia estimate driving the schedule (README, rotary joint).
    ie->expect_keys({"enabled", "filter_cutoff", "memory", "confident_residual", "check_window",
                     "min_acceleration", "min_change", "rate"});
    InertiaScheduleParams& s = p.inertia_estimate;
    s.enabled = ie->boolean("enabled");
    if (s.enabled && !scheduled) {
      ie->at("enabled").fail_expected("false with 'gains: frozen' (frozen gains follow nothing)");
    }
    LinkInertiaEstimatorParams& e = s.estimator;
    e.filter_cutoff = ie->number("filter_cutoff", Range{0.0, 0.2 / (2.0 * 3.14159265358979 * ts),
                                                        false, true, "Hz, with 2 pi f T_s <= 0.2"});
    e.memory = ie->number("memory", Range{10.0 * ts, 100.0, true, true, "s"});
    e.confident_residual =
        ie->number("confident_residual", Range{0.0, 1.0, false, false, "share of the torque"});
    e.check_window = ie->number("check_window", Range{ts, 10.0, true, true, "s"});
    e.min_acceleration = ie->number("min_acceleration", acceleration);
    e.initial_inertia = rig.link_inertia;
    s.min_change = ie->number("min_change", Range{0.0, 1.0, true, false, "relative"});
    // At most the tuning rules' whole J_l range ((2.0 - 0.5) J_m) in one loop period: a faster
    // rate is no rate limit at all.
    const double max_rate = (TuningRuleBox::kLinkInertiaMax - TuningRuleBox::kLinkInertiaMin) *
                            rig.joint.motor_inertia / ts;
    s.rate = ie->number(
        "rate", Range{0.0, max_rate, false, true,
                      "kg m^2/s, at most the tuning rules' whole J_l range (1.5 J_m) per loop "
                      "period"});
  }
  // The payload changes the prescription plans: within the run, each J_l inside the rules' box.
  const RotaryPrescription& rx = rig.prescription;
  for (std::size_t i = 0; i < rx.payload_schedule.size(); ++i) {
    const PlannedPayload& e = rx.payload_schedule[i];
    const Node en = prescription.at("payload_schedule")[i];
    if (!(e.time < rc.loop.duration)) {
      en.at("time").fail_expected("a time within the run's duration (loop.duration " +
                                  std::to_string(rc.loop.duration) + " s of " + rc.file.string() +
                                  ")");
    }
    const double jl = rig.urdf_joint.child_axis_inertia + e.payload.axis_inertia;
    check_tuning_box(rig.joint, jl, p.velocity_crossover, en.at("payload"),
                     "payload '" + e.payload.name + "' (" + e.file.string() + ")");
    p.payload_schedule[i] = {e.time, jl};
    c.payload_changes.push_back({e.time, jl});
    c.payload_files.push_back(e.file);
  }
  p.num_payload_changes = rx.payload_schedule.size();
  // The task's limits against its motion: the trapezoid inside the range of motion and below
  // the prescribed speed, and the braking stop from that speed at the range's edge at rest
  // before the device's: a half-cosine brake from v stops within pi v^2 / (4 a).
  const Node traj = n.at("trajectory");
  for (std::size_t i = 0; i < p.trajectory.num_waypoints; ++i) {
    const double w = p.trajectory.waypoints[i];
    if (w < rx.angle_lower || w > rx.angle_upper) {
      traj.at("waypoints")[i].fail_expected(
          "a position within the prescription's range of motion [" +
          std::to_string(rx.angle_lower) + ", " + std::to_string(rx.angle_upper) + "] rad");
    }
  }
  if (!(p.trajectory.max_velocity < rx.max_link_speed)) {
    traj.at("max_velocity")
        .fail_expected("a speed below the prescription's max_link_speed (" +
                       std::to_string(rx.max_link_speed) + " rad/s)");
  }
  p.braking_deceleration =
      rc.supervisor.braking_stop.deceleration.value_or(p.trajectory.max_acceleration);
  const double braking_distance =
      std::numbers::pi * rx.max_link_speed * rx.max_link_speed / (4.0 * p.braking_deceleration);
  const double room =
      std::min(rig.urdf_joint.upper - rx.angle_upper, rx.angle_lower - rig.urdf_joint.lower);
  if (!(braking_distance <= room)) {
    prescription.at("range_of_motion")
        .fail_expected(
            "edges at least the braking distance inside the URDF's [" +
            std::to_string(rig.urdf_joint.lower) + ", " + std::to_string(rig.urdf_joint.upper) +
            "] rad: from max_link_speed " + std::to_string(rx.max_link_speed) +
            " rad/s on the braking stop's deceleration " + std::to_string(p.braking_deceleration) +
            " rad/s^2 (supervisor.braking_stop.deceleration, else the trajectory's "
            "max_acceleration) the link needs pi v^2 / (4 a) = " +
            std::to_string(braking_distance) + " rad, the range leaves " + std::to_string(room) +
            " rad (a narrower range, a lower speed or a harder brake)");
  }
}

ControllerSpec parse_controller(const Node& ctl, const RunConfig& rc, const PatientFile* patient,
                                double ts, const Node* rotary_prescription) {
  ControllerSpec c;
  const bool srpar = rc.rig == RigKind::kSrpar;
  const ControllerType type =
      srpar ? ctl.choice<ControllerType>("type", {{"open_loop", ControllerType::kOpenLoop},
                                                  {"rrdmjls", ControllerType::kRrDmjls},
                                                  {"hinf", ControllerType::kHinf}})
            : ctl.choice<ControllerType>("type", {{"open_loop", ControllerType::kOpenLoop},
                                                  {"cascade", ControllerType::kCascade}});
  const Node est = ctl.at("estimator");
  est.expect_keys({"velocity_cutoff"});
  // From 1 Hz (a slower rate filter lags the motion it measures, a 0.25 Hz therapy or the
  // supervisor's stop, by more than 0.16 s) to below the Nyquist frequency.
  const double velocity_cutoff =
      est.number("velocity_cutoff", Range{1.0, 0.5 / ts, true, false,
                                          "Hz, from 1 Hz (slower lags the motion by more than "
                                          "0.16 s) to below the Nyquist frequency"});
  if (!srpar) {
    c.rotary.type = type;
    c.rotary.velocity_cutoff = velocity_cutoff;
    if (type == ControllerType::kOpenLoop) {
      ctl.expect_keys({"type", "command", "estimator"});
      c.rotary.open_loop_command = parse_signal_profile(
          ctl.at("command"), "N m", rc.rotary->joint.max_torque,
          "the drive's max_torque (" + short_text(rc.rotary->joint.max_torque) + " N m)", ts);
      // What the supervisor would refuse mid-run is refused here.
      if (c.rotary.open_loop_command.max_abs() > rc.rotary->joint.max_torque) {
        ctl.at("command").fail_expected("a torque profile within the drive's max_torque (" +
                                        std::to_string(rc.rotary->joint.max_torque) + " N m)");
      }
      if (!rc.rotary->prescription.payload_schedule.empty()) {
        rotary_prescription->at("payload_schedule")
            .fail_expected(
                "no payload changes with controller.type open_loop (" + rc.file.string() +
                "): its torque profile knows no payload (a prescription without payload_schedule)");
      }
    } else {
      ctl.expect_keys({"type", "estimator", "cascade"});
      parse_cascade(ctl.at("cascade"), rc, c, ts, *rotary_prescription);
    }
    return c;
  }
  SrparControllerParams& p = c.srpar;
  p.type = type;
  p.velocity_cutoff = velocity_cutoff;
  // The patient file's therapy settings are the detector's and the impedance law's parameters.
  p.detector.thresholds = patient->mode_detector;
  p.detector.transition = rc.srpar->patient.transition_matrix;
  p.detector.sample_time = ts;
  // The prescription's: the impedance law's gains, its torque limited to the prescribed
  // interaction torque (narrower than the URDF effort), and the virtual wall.
  const Prescription& rx = rc.srpar->prescription;
  p.impedance.gains = rx.impedance;
  p.impedance.jacobian = rc.srpar->platform.jacobian;
  p.impedance.effort_limit = rx.max_interaction_torque;
  p.wall = rx.wall();
  if (type == ControllerType::kOpenLoop) {
    ctl.expect_keys({"type", "command", "estimator"});
    p.open_loop_command = parse_signal_profile(
        ctl.at("command"), "rad/s", rc.srpar->platform.drive.max_speed,
        "the drive's max_speed (" + short_text(rc.srpar->platform.drive.max_speed) + " rad/s)", ts);
    if (p.open_loop_command.max_abs() > rc.srpar->platform.drive.max_speed) {
      ctl.at("command").fail_expected("a velocity profile within the drive's max_speed (" +
                                      std::to_string(rc.srpar->platform.drive.max_speed) +
                                      " rad/s)");
    }
    return c;
  }
  ctl.expect_keys({"type", "estimator", "output_limit", "rrdmjls", "hinf", "mode", "reference"});
  // M_u (Eq. 52): above the supervisor's standstill velocity (a controller held below it could
  // not move the motor faster than what the supervisor counts as standing still), at most the
  // drive's max_speed.
  p.output_limit = ctl.number(
      "output_limit",
      Range{rc.supervisor.standstill_velocity, rc.srpar->platform.drive.max_speed, false, true,
            "rad/s, above supervisor.standstill_velocity and at most the drive's max_speed"});
  if (type == ControllerType::kRrDmjls) {
    const Node r = ctl.at("rrdmjls");
    r.expect_keys({"design", "gains"});
    c.rrdmjls_design = r.path("design");
    c.rrdmjls_gains = r.path("gains");
    // The table must have been made from this run's platform and patient, and from its
    // identification (if it names one).
    const SrparIdentificationFile* identified =
        rc.srpar->identification ? &*rc.srpar->identification : nullptr;
    // A table designed for the patient of this run (design rrdmjls --patient) says so: the
    // design is then the run's own patient file's, not the one its design file names.
    const std::optional<std::string> table_patient = rrdmjls_gain_table_patient(c.rrdmjls_gains);
    if (table_patient && *table_patient != rc.srpar->patient.name) {
      r.at("gains").fail("is a table designed for the patient '" + *table_patient +
                         "', expected one for the run's patient '" + rc.srpar->patient.name +
                         "' (seactl design rrdmjls --patient " + rc.srpar->patient_file.string() +
                         ")");
    }
    const RrDmjlsDesign d =
        load_rrdmjls_design(c.rrdmjls_design, &rc.srpar->platform, &rc.srpar->patient, identified,
                            table_patient ? &rc.srpar->patient_file : nullptr);
    p.gain_table = load_rrdmjls_gain_table(c.rrdmjls_gains, hash_string(d.inputs_hash), identified);
    if (const auto& comp = p.gain_table.rig.compensation) {
      try {
        (void)DriveLagCompensator(comp->measured, comp->target, ts);
      } catch (const std::invalid_argument& e) {
        r.at("gains").fail("has a drive_compensation the run cannot apply at its sample time: " +
                           std::string(e.what()));
      }
    }
    p.current_limit = rc.srpar->platform.drive.current_limit;
  } else {
    const Node h = ctl.at("hinf");
    h.expect_keys({"filter"});
    c.hinf_filter = h.path("filter");
    const DiscreteFilterFile filter = load_discrete_filter(c.hinf_filter, ts);
    p.hinf_filter = filter.model;
    c.hinf_source = filter.source_file;
  }
  const Node mode = ctl.at("mode");
  mode.expect_keys({"source", "initial", "detector", "estimator"});
  p.mode_source = mode.choice<ModeSource>(
      "source", {{"detector", ModeSource::kDetector}, {"constant", ModeSource::kConstant}});
  p.initial_mode = parse_mode(mode.at("initial"));
  if (mode.has("detector")) {
    p.detector_kind = mode.choice<ModeDetectorKind>(
        "detector",
        {{"paper", ModeDetectorKind::kPaper}, {"impedance", ModeDetectorKind::kImpedance}});
  }
  parse_patient_estimation(mode, *rc.srpar, p);
  const Node ref = ctl.at("reference");
  p.reference = ref.choice<ReferenceType>(
      "type", {{"force", ReferenceType::kForce}, {"impedance", ReferenceType::kImpedance}});
  if (p.reference == ReferenceType::kForce) {
    ref.expect_keys({"type", "force"});
    const double force_limit = rc.srpar->ankle.effort / rc.srpar->platform.jacobian;
    p.force_reference = parse_signal_profile(
        ref.at("force"), "N", force_limit,
        "the spring-force limit (" + short_text(force_limit) + " N, URDF ankle effort / J)", ts,
        kReferenceStepTransition);
    // The supervisor stops the rig above the URDF effort over the Jacobian: refuse a reference
    // that asks for more.
    const double limit = rc.srpar->ankle.effort / rc.srpar->platform.jacobian;
    if (p.force_reference.max_abs() > limit) {
      ref.at("force").fail_expected("a force reference within the spring-force limit of " +
                                    std::to_string(limit) + " N (URDF ankle effort / J)");
    }
    // And above the prescribed interaction torque over the Jacobian.
    const double rx_limit = rx.max_interaction_torque / rc.srpar->platform.jacobian;
    if (p.force_reference.max_abs() > rx_limit) {
      ref.at("force").fail_expected(
          "a force reference within the prescription's max_interaction_torque / J = " +
          short_text(rx_limit) + " N (" + short_text(rx.max_interaction_torque) + " N m)");
    }
  } else {
    ref.expect_keys({"type", "trajectory"});
    const UrdfJoint& ankle = rc.srpar->ankle;
    p.impedance.trajectory =
        parse_signal_profile(ref.at("trajectory"), "rad", std::min(-ankle.lower, ankle.upper),
                             "the ankle's URDF limits [" + short_text(ankle.lower) + ", " +
                                 short_text(ankle.upper) + "] rad",
                             ts, kReferenceStepTransition);
    if (p.impedance.trajectory.max_abs() > std::min(-ankle.lower, ankle.upper)) {
      ref.at("trajectory")
          .fail_expected("a trajectory within the ankle's URDF limits [" +
                         std::to_string(ankle.lower) + ", " + std::to_string(ankle.upper) +
                         "] rad");
    }
    // And within the prescribed range of motion (the supervisor stops the rig outside it).
    if (p.impedance.trajectory.max_abs() > std::min(-rx.angle_lower, rx.angle_upper)) {
      ref.at("trajectory")
          .fail_expected("a trajectory within the prescription's range of motion [" +
                         short_text(rx.angle_lower) + ", " + short_text(rx.angle_upper) + "] rad");
    }
  }
  return c;
}

}  // namespace

RunConfig load_run_config(const std::filesystem::path& file) {
  take_warnings();  // this load's own, from here
  const Node root = Node::load_file(file);
  RunConfig rc;
  rc.file = file;
  rc.rig = root.choice<RigKind>(
      "rig", {{"srpar", RigKind::kSrpar}, {"fourbythree_joint", RigKind::kRotaryJoint}});
  const bool srpar = rc.rig == RigKind::kSrpar;
  if (srpar) {
    root.expect_keys({"rig", "platform", "identification", "patient", "prescription", "loop",
                      "supervisor", "telemetry", "backend", "sim", "epos", "controller"});
  } else {
    if (root.has("payload")) {
      root.at("payload").fail_expected(
          "no payload here: the payloads a task mounts are its prescription's (prescription: a "
          "file with payload and payload_schedule, config/fourbythree/prescriptions/)");
    }
    root.expect_keys({"rig", "joint", "prescription", "loop", "supervisor", "telemetry", "backend",
                      "sim", "epos", "controller"});
  }

  const Node loop = root.at("loop");
  loop.expect_keys({"rate", "duration", "clock", "realtime", "overrun"});
  rc.loop.rate_hz = loop.number("rate", Range::closed(1.0, 20000.0, "Hz"));
  // From one loop period to 30 days: a run longer than that is a mistake, and its cycle count
  // stays exact.
  rc.loop.duration =
      loop.number("duration", Range::closed(1.0 / rc.loop.rate_hz, kMaxRunTime,
                                            "s, from one loop period to 30 days (2592000 s)"));
  rc.loop.clock = loop.choice<ClockKind>(
      "clock", {{"realtime", ClockKind::kRealtime}, {"simulated", ClockKind::kSimulated}});
  const Node rt = loop.at("realtime");
  rt.expect_keys({"priority", "cpu", "lock_memory", "required"});
  rc.loop.priority = static_cast<int>(rt.integer("priority", 0, 99));
  rc.loop.cpu = static_cast<int>(rt.integer("cpu", -1, 1023));
  rc.loop.lock_memory = rt.boolean("lock_memory");
  rc.loop.realtime_required = rt.boolean("required");
  const Node ov = loop.at("overrun");
  ov.expect_keys({"policy", "fault_after"});
  rc.loop.overrun_policy =
      ov.choice<loop::OverrunPolicy>("policy", {{"catch_up", loop::OverrunPolicy::kCatchUp},
                                                {"skip", loop::OverrunPolicy::kSkip},
                                                {"fault", loop::OverrunPolicy::kFault}});
  rc.loop.overrun_fault_after = static_cast<int>(ov.integer("fault_after", 1, 1000000));

  const Node sup = root.at("supervisor");
  sup.expect_keys({"stale_cycles", "stop_timeout", "standstill_velocity", "watchdogs",
                   "compliant_stop", "braking_stop"});
  rc.supervisor.stale_cycles = static_cast<int>(sup.integer("stale_cycles", 1, 1000));
  rc.supervisor.stop_timeout = sup.number("stop_timeout", Range::closed(0.001, 10.0, "s"));

  const Node tel = root.at("telemetry");
  tel.expect_keys({"enabled", "url", "channel_prefix", "accept_commands"});
  rc.telemetry.enabled = tel.boolean("enabled");
  rc.telemetry.url = tel.string("url");
  rc.telemetry.channel_prefix = tel.string("channel_prefix");
  validate_channel_prefix(tel.at("channel_prefix"));
  rc.telemetry.accept_commands = tel.boolean("accept_commands");
  if (rc.telemetry.accept_commands) {
    tel.at("accept_commands")
        .fail_expected(
            "false: seactl does not take commands over LCM yet, and a rehabilitation "
            "robot must not move because a network message said so");
  }

  double platform_ts = 0.0;
  std::string platform_file;
  std::optional<PatientFile> patient_file;
  std::optional<Node> rotary_prescription;
  if (srpar) {
    SrparRig r;
    platform_file = root.path("platform").string();
    r.platform = load_srpar_platform(root.path("platform"));
    if (root.has("identification")) {
      // The rig as measured (seactl identify): its K_s replaces the data sheet's.
      r.identification = load_srpar_identification(root.path("identification"), r.platform);
      r.platform = identified_platform(r.platform, *r.identification, platform_file);
    }
    platform_ts = r.platform.sample_time;
    r.patient_file = root.path("patient");
    patient_file = load_patient(r.patient_file, platform_ts);
    r.patient = patient_file->patient;
    r.ankle = load_urdf_joint(r.platform.urdf_file, r.platform.ankle_joint);
    if (r.ankle.child_link != r.platform.foot_link) {
      throw ConfigError(r.platform.urdf_file.string(), "joint[@name='" + r.ankle.name + "']/child",
                        "expected the foot link '" + r.platform.foot_link + "' named by " +
                            platform_file + ", got '" + r.ankle.child_link + "'");
    }
    // One source of truth, checked: the URDF's foot-plate inertia must be Table 1's J_plat.
    if (std::abs(r.ankle.child_axis_inertia - r.platform.platform_inertia) >
        1e-9 * r.platform.platform_inertia) {
      throw ConfigError(
          r.platform.urdf_file.string(), "link[@name='" + r.ankle.child_link + "']/inertial",
          "inertia about the ankle axis is " + std::to_string(r.ankle.child_axis_inertia) +
              " kg m^2, expected " + std::to_string(r.platform.platform_inertia) +
              " (platform.inertia of " + platform_file + ")");
    }
    // The therapist's prescription, checked against the device: the URDF's limits and the
    // spring's stiffness as the ankle sees it, K_s J^2.
    const PrescriptionDevice device{
        r.ankle, r.platform.spring_stiffness * r.platform.jacobian * r.platform.jacobian,
        r.platform.urdf_file.string()};
    r.prescription = load_prescription(root.path("prescription"), device, r.patient.name);
    rc.srpar = std::move(r);
  } else {
    RotaryRig r;
    platform_file = root.path("joint").string();
    r.joint = load_rotary_joint(root.path("joint"));
    platform_ts = r.joint.sample_time;
    r.urdf_joint = load_urdf_joint(r.joint.urdf_file, r.joint.joint);
    if (r.urdf_joint.child_link != r.joint.link) {
      throw ConfigError(r.joint.urdf_file.string(), "joint[@name='" + r.joint.joint + "']/child",
                        "expected the link '" + r.joint.link + "' named by " + platform_file +
                            ", got '" + r.urdf_joint.child_link + "'");
    }
    // The task's prescription, checked against the device (the URDF's limits): its payloads and
    // the supervisor's limits for it.
    rotary_prescription = Node::load_file(root.path("prescription"));
    r.prescription = load_rotary_prescription(*rotary_prescription, r.urdf_joint,
                                              r.joint.urdf_file.string(), r.joint.name);
    r.payload = r.prescription.payload;
    r.link_inertia = r.urdf_joint.child_axis_inertia + r.payload.axis_inertia;
    if (r.joint.max_torque > r.urdf_joint.effort) {
      throw ConfigError(platform_file, "drive.max_torque",
                        "expected at most the URDF effort limit of joint '" + r.joint.joint +
                            "' (" + std::to_string(r.urdf_joint.effort) + " N m), got " +
                            std::to_string(r.joint.max_torque));
    }
    rc.rotary = std::move(r);
  }

  // Below the supervisor's motor speed limit (above it, any speed it lets run would count as
  // standing still and end a quick stop at once).
  const double speed_limit =
      srpar ? rc.srpar->platform.drive.max_speed : rc.rotary->urdf_joint.velocity;
  rc.supervisor.standstill_velocity = sup.number(
      "standstill_velocity",
      Range{0.0, speed_limit, false, false,
            srpar ? "rad/s, below the drive's max_speed (the supervisor's motor speed limit)"
                  : "rad/s, below the URDF velocity limit (the supervisor's speed limit)"});

  // The loop rate and the sample time the models were designed for must agree exactly.
  if (std::abs(rc.loop.rate_hz * platform_ts - 1.0) > 1e-9) {
    loop.at("rate").fail_expected(std::to_string(1.0 / platform_ts) +
                                  " Hz, the rate of sample_time " + std::to_string(platform_ts) +
                                  " s in " + platform_file);
  }

  rc.backend = root.choice<BackendKind>("backend",
                                        {{"sim", BackendKind::kSim}, {"epos", BackendKind::kEpos}});
  if (rc.backend == BackendKind::kEpos) {
    rc.epos = parse_epos(root.at("epos"));
    rc.epos.standstill_velocity = rc.supervisor.standstill_velocity;
    // The rotary joint's drive runs Cyclic Synchronous Torque (mode 10), an EPOS4 mode.
    if (!srpar && rc.epos.device != EposDevice::kEpos4) {
      root.at("epos").at("device").fail_expected(
          "epos4 for the rotary joint (its torque drive runs CST, mode 10, which the EPOS2 lacks)");
    }
    check_emergency_stop_bit(root.at("epos"), rc.epos);
    // Homing, the home check and the restart after a power cycle are the SRPAR's: its ankle
    // angle rests on the motor encoder's zero. The rotary joint reads its link angle from the
    // link encoder, and a restart would need its motor encoder's zero restored too (not built).
    for (const char* key : {"homing", "home_check", "restart_after_power_cycle"}) {
      if (!srpar && root.at("epos").has(key)) {
        root.at("epos").at(key).fail(
            "is the SRPAR's (its ankle angle rests on the motor encoder's zero); the rotary "
            "joint's torque drive is not homed and not restarted after a power cycle");
      }
    }
  } else if (root.has("epos")) {
    root.at("epos").fail("an 'epos' section needs backend: epos");
  }
  rc.sim = parse_sim(root.at("sim"), rc, platform_ts);
  // On backend epos the sim section is the virtual drive's plant: its switch reaches the master
  // only through the drive's input.
  if (rc.backend == BackendKind::kEpos && rc.sim.emergency_stop.wired &&
      !rc.epos.emergency_stop_bit) {
    root.at("sim")
        .at("emergency_stop")
        .fail_expected(
            "epos.emergency_stop_input as well (on backend epos the switch is read through the "
            "drive's "
            "digital input: name its bit)");
  }
  parse_watchdogs(sup, rc);
  parse_compliant_stop(sup, rc);
  parse_braking_stop(sup, rc);

  rc.controller =
      parse_controller(root.at("controller"), rc, patient_file ? &*patient_file : nullptr,
                       platform_ts, rotary_prescription ? &*rotary_prescription : nullptr);
  if (rc.rotary) {
    rc.rotary->payload_changes = rc.controller.payload_changes;
    rc.rotary->payload_change_files = rc.controller.payload_files;
  }

  // The files the simulated plant is made of: the platform (or joint), patient (or payload and
  // the payloads it changes to) and URDF.
  std::vector<std::filesystem::path> plant_files;
  if (rc.srpar) {
    plant_files = {root.path("platform"), root.path("patient"), rc.srpar->platform.urdf_file};
  } else {
    plant_files = {root.path("joint"), rc.rotary->prescription.payload_file,
                   rc.rotary->joint.urdf_file};
    for (const auto& f : rc.rotary->payload_change_files) plant_files.push_back(f);
  }
  InputsHash hash, plant;
  std::vector<std::filesystem::path> inputs;
  const auto add_file = [&hash, &inputs](const std::filesystem::path& f) {
    const std::string text = read_input_file(f, "file");
    hash.add(text);
    inputs.push_back(f);
    return text;
  };
  add_file(file);
  for (const auto& f : plant_files) plant.add(add_file(f));
  if (rc.srpar) plant.add(add_file(rc.sim.simulated_patient_file));  // the simulated person
  if (rc.srpar && rc.sim.platform) plant.add(add_file(rc.sim.platform_file));      // its mechanics
  if (rc.srpar && rc.sim.patient) plant.add(add_file(rc.sim.patient_file));        // its person
  if (rc.rotary && rc.sim.link_inertia) plant.add(add_file(rc.sim.payload_file));  // its load
  add_file(root.path("prescription"));  // the therapist's (the task's): not the plant's
  if (!rc.controller.rrdmjls_gains.empty()) add_file(rc.controller.rrdmjls_gains);
  if (!rc.controller.hinf_filter.empty()) add_file(rc.controller.hinf_filter);
  if (!rc.controller.rrdmjls_design.empty()) inputs.push_back(rc.controller.rrdmjls_design);
  // Read, not hashed (the filter records the source's hash; the backend checks the drive
  // against its device description).
  if (!rc.controller.hinf_source.empty()) inputs.push_back(rc.controller.hinf_source);
  if (!rc.epos.device_description.empty()) inputs.push_back(rc.epos.device_description);
  rc.input_files = inputs;
  // The URL last: it may not point at any of the files read above.
  rc.telemetry.url = validate_telemetry_url(tel.at("url"), inputs, file.parent_path());
  rc.config_hash = hash_string(hash.value());
  // The plant: its files, the payload schedule that moves the simulated joint's inertia
  // (RotaryRig::payload_changes) and the sim section.
  if (rc.rotary) {
    for (const auto& c : rc.rotary->payload_changes) plant.add(c.time);
  }
  plant.add(root.at("sim").dump());
  rc.plant_hash = hash_string(plant.value());
  rc.epos.plant_hash = rc.plant_hash;
  rc.warnings = take_warnings();
  return rc;
}

std::uint64_t RunConfig::cycles() const {
  return static_cast<std::uint64_t>(std::llround(loop.duration * loop.rate_hz));
}

}  // namespace seactl::config
