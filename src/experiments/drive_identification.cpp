#include "seactl/experiments/drive_identification.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "seactl/config/identification_file.h"
#include "seactl/experiments/identification_text.h"
#include "seactl/experiments/record_statistics.h"
#include "seactl/hal/backends.h"
#include "seactl/loop/loop_observer.h"

namespace seactl::experiments {
namespace {

/// Every cycle's command (as written), motor angle, drive velocity, spring force and current,
/// from cycle 0, sized up front (on_cycle() allocates nothing; cycles beyond are dropped).
class IdentificationRecorder final : public loop::LoopObserver {
 public:
  explicit IdentificationRecorder(std::size_t n)
      : command(n, 0.0),
        motor_angle(n, 0.0),
        motor_velocity(n, 0.0),
        force(n, 0.0),
        current(n, 0.0) {}
  void on_cycle(const loop::CycleRecord& r) noexcept override {
    const std::size_t k = static_cast<std::size_t>(r.timing.cycle);
    if (k >= command.size()) return;
    command[k] = r.sample.command;
    motor_angle[k] = r.sample.motor_angle;
    motor_velocity[k] = r.sample.motor_velocity;
    force[k] = r.sample.spring_force;
    current[k] = r.sample.motor_current;
    peak_current = std::max(peak_current, std::abs(r.sample.motor_current));
    if (r.truth != nullptr && r.truth->current_limited) ++current_limited;
    if (r.truth != nullptr && r.truth->voltage_limited) ++voltage_limited;
    if (r.truth != nullptr && r.truth->setpoint_rate_limited) ++rate_limited;
    recorded = std::max(recorded, k + 1);
  }
  std::vector<double> command, motor_angle, motor_velocity, force, current;
  double peak_current = 0.0;
  std::uint64_t current_limited = 0, voltage_limited = 0, rate_limited = 0;
  std::size_t recorded = 0;
};

}  // namespace

config::RunConfig drive_identification_config(config::RunConfig rc,
                                              const DriveIdentificationOptions& o) {
  if (!rc.srpar) throw std::invalid_argument("identify: an SRPAR run file");
  const double ts = rc.sample_time();
  SrparControllerParams& c = rc.controller.srpar;
  c.type = ControllerType::kOpenLoop;
  c.open_loop_command = identification::make_multisine(o.excitation, o.rest_time, ts);
  rc.controller.rrdmjls_gains.clear();
  rc.controller.rrdmjls_design.clear();
  rc.controller.hinf_filter.clear();
  rc.controller.hinf_source.clear();
  // The excitation and a rest after it (the fade-out ends at rest; the stop follows).
  rc.loop.duration = o.rest_time + c.open_loop_command.sweep_time + 0.2;
  // The simulated patient holds the platform locked (the fixed mode: K_h = 4e5 N m/rad) and
  // does nothing of their own accord.
  rc.sim.mode_switching.type = config::ModeSwitching::Type::kSchedule;
  rc.sim.mode_switching.times = {0.0};
  rc.sim.mode_switching.modes = {OperationMode::kFixed};
  rc.sim.patient_voluntary_torque = false;
  rc.sim.disturbance_torque = SignalProfile{};
  return rc;
}

DriveIdentificationRecord identify_srpar_drive(const config::RunConfig& base,
                                               const DriveIdentificationOptions& o,
                                               const run::RunHooks& hooks) {
  const config::RunConfig rc = drive_identification_config(base, o);
  const double ts = rc.sample_time();
  DriveIdentificationRecord r;
  r.excitation = rc.controller.srpar.open_loop_command;
  IdentificationRecorder rec(static_cast<std::size_t>(rc.cycles()) + 1);
  run::RunHooks h = hooks;
  h.observers.insert(h.observers.begin(), &rec);
  r.run = hal::run_rig(rc, h);
  r.transport_samples = rc.backend == config::BackendKind::kEpos ? 1.0 : rc.sim.command_delay;

  // The small-signal check: the current and I2t the supervisor saw, the simulator's truth.
  r.current_limit = rc.srpar->platform.drive.current_limit;
  r.peak_current = rec.peak_current;
  r.i2t_peak = r.run.watchdog_peaks.i2t_load;
  r.true_current_limited =
      rec.recorded > 0 ? static_cast<double>(rec.current_limited) / rec.recorded : 0.0;
  char b[200];
  const auto bound = [&r](const char* what) {
    if (!r.limits.empty()) r.limits += "; ";
    r.limits += what;
    r.limits_bound = true;
  };
  if (r.peak_current >= o.current_share * r.current_limit) {
    std::snprintf(b, sizeof b, "current peaked at %.2f A, at or above %.0f %% of the %.1f A limit",
                  r.peak_current, 100.0 * o.current_share, r.current_limit);
    bound(b);
  }
  if (r.i2t_peak >= o.i2t_limit) {
    std::snprintf(b, sizeof b, "I2t reached %.3f of fold-back, at or above %.2f", r.i2t_peak,
                  o.i2t_limit);
    bound(b);
  }
  if (rec.current_limited > 0) {
    std::snprintf(b, sizeof b, "the drive held its current limit in %llu cycles (simulator)",
                  static_cast<unsigned long long>(rec.current_limited));
    bound(b);
  }
  if (rec.voltage_limited > 0) {
    std::snprintf(b, sizeof b, "the drive's voltage at the supply in %llu cycles (simulator)",
                  static_cast<unsigned long long>(rec.voltage_limited));
    bound(b);
  }
  if (rec.rate_limited > 0) {
    std::snprintf(b, sizeof b,
                  "the drive's profile acceleration held the set-point back in %llu cycles "
                  "(simulator)",
                  static_cast<unsigned long long>(rec.rate_limited));
    bound(b);
  }
  r.voltage_limited_cycles = rec.voltage_limited;
  r.rate_limited_cycles = rec.rate_limited;
  if (r.run.outcome != run::RunOutcome::kCompleted) {
    bound(("the run did not complete: " + r.run.stop_reason).c_str());
  }
  const std::size_t needed = static_cast<std::size_t>(
      std::lround((r.excitation.start_time + r.excitation.sweep_time) / ts));
  if (rec.recorded < needed) return r;  // stopped early: nothing to analyse

  // w_m / u: the encoder's angle through j w, the continuous-time velocity response (below
  // Nyquist the sampled angle's spectrum is the continuous one's), its delay counted as the
  // force law's design counts it (design_rrdmjls_rig.yaml: 3 ms, of which 1 ms is the
  // transport). (A forward difference instead reads half a sample less: it centres on k + 1/2.)
  const std::vector<identification::LineResponse> angle =
      identification::line_responses(r.excitation, rec.command, rec.motor_angle, ts);
  r.velocity_response = angle;
  for (identification::LineResponse& l : r.velocity_response) {
    const double w = 2.0 * 3.14159265358979323846 * l.frequency;
    const std::complex<double> d(0.0, w);
    l.response *= d;
    l.standard_error *= std::abs(d);
    l.output_amplitude *= std::abs(d);
  }
  r.current_response =
      identification::line_responses(r.excitation, rec.motor_angle, rec.current, ts);
  {
    const SrparPlatform& p = base.srpar->platform;
    const std::vector<identification::LineResponse> force =
        identification::line_responses(r.excitation, rec.motor_angle, rec.force, ts);
    double sum = 0.0;
    int n = 0;
    for (const identification::LineResponse& l : force) {
      if (l.frequency > 12.0) break;
      sum += std::abs(l.response) * p.motor_to_nut() / p.spring_stiffness;
      ++n;
    }
    r.deflection_share = n > 0 ? sum / n : 0.0;
    r.platform_moved = !(std::abs(r.deflection_share - 1.0) <= r.kLockTolerance);
  }
  // The sensors at rest: the rest before the excitation, its first 0.2 s left to settle.
  const std::size_t from = static_cast<std::size_t>(std::lround(0.2 / ts));
  const std::size_t to = static_cast<std::size_t>(std::lround(o.rest_time / ts));
  if (to > from + 10) {
    r.force_noise = rms_about_mean(rec.force, from, to);
    r.motor_velocity_noise = rms_about_mean(rec.motor_velocity, from, to);
    r.current_noise = rms_about_mean(rec.current, from, to);
  }
  return r;
}

SrparIdentification identify_srpar(const config::RunConfig& base,
                                   const DriveIdentificationOptions& o,
                                   const run::RunHooks& hooks) {
  SrparIdentification id;
  // Small enough that no limit binds: where the current or I2t passed its bound, the
  // excitation is scaled down to 80 % of what would have met it (the current grows with the
  // amplitude, I2t with its square) and measured again, at most three times.
  DriveIdentificationOptions now = o;
  for (int attempt = 0;; ++attempt) {
    id.record = identify_srpar_drive(base, now, hooks);
    id.excitation_rms = now.excitation.rms;
    id.attempts = attempt + 1;
    const DriveIdentificationRecord& r = id.record;
    if (!r.limits_bound || r.run.outcome != run::RunOutcome::kCompleted || attempt == 2) break;
    double scale = 1.0;
    if (r.peak_current >= now.current_share * r.current_limit) {
      scale = std::min(scale, now.current_share * r.current_limit / r.peak_current);
    }
    if (r.i2t_peak >= now.i2t_limit) scale = std::min(scale, std::sqrt(now.i2t_limit / r.i2t_peak));
    // The supply voltage or the profile acceleration: no ratio to scale by; halve.
    if (r.voltage_limited_cycles > 0 || r.rate_limited_cycles > 0)
      scale = std::min(scale, 0.5 / 0.8);
    if (!(scale < 1.0)) break;  // bound by the drive's own limit in the simulator: not scalable
    now.excitation.rms *= 0.8 * scale;
  }
  if (id.record.velocity_response.empty()) return id;  // stopped: no figures
  const SrparPlatform& p = base.srpar->platform;
  id.drive = identification::fit_drive_response(id.record.velocity_response);
  for (const identification::LineResponse& l : id.record.velocity_response) {
    const double g = std::abs(l.response) / id.drive.gain.value;
    if (g > id.peak_gain) {
      id.peak_gain = g;
      id.peak_frequency = l.frequency;
    }
  }
  // The motor's load below 12 Hz, where the drive's current report adds no lag of its own.
  id.load = identification::fit_motor_load(id.record.current_response, p.torque_constant, 12.0);
  const double r2 = p.motor_to_nut() * p.motor_to_nut();
  id.spring_stiffness = {id.load.stiffness.value * r2, id.load.stiffness.ci95 * r2};
  id.nominal_spring_stiffness = p.spring_stiffness;
  const double ts = base.sample_time();
  id.equivalent_delay_samples = id.drive.equivalent_delay.value / ts;
  id.drive_delay_samples = config::drive_delay_split(id.equivalent_delay_samples,
                                                     static_cast<int>(id.record.transport_samples));
  return id;
}

namespace {
const auto& num = config::measured_text;
const auto& estimate = identification_estimate;
}  // namespace

std::string identification_yaml(const SrparIdentification& id, const config::RunConfig& base,
                                const DriveIdentificationOptions& o) {
  const DriveIdentificationRecord& r = id.record;
  const identification::DriveResponseFit& d = id.drive;
  const double ts = base.sample_time();
  std::ostringstream y;
  y << "# seactl identify: the SRPAR's drive and the load its motor sees, measured on the rig of\n"
       "# the run file below with an open-loop multisine, the platform locked, no limit bound.\n"
       "# Intervals are 95 % (the fit's covariance, widened by its lack of fit).\n";
  y << "kind: seactl_identification\n";
  y << "rig: srpar\n";
  y << "run_file: " << base.file.string() << "\n";
  y << "config_hash: " << base.config_hash << "\n";
  y << "backend: " << (base.backend == config::BackendKind::kEpos ? "epos" : "sim") << "\n";
  y << "sample_time: " << num(ts) << "\n";
  y << "excitation:\n";
  y << "  type: multisine     # velocity command [rad/s], random phases, seed " << o.excitation.seed
    << "\n";
  y << "  f_min: " << num(o.excitation.f_min) << "\n  f_max: " << num(o.excitation.f_max) << "\n";
  y << "  lines: " << r.excitation.num_lines << "\n  rms: " << num(id.excitation_rms)
    << "   # after " << id.attempts << " attempt(s) (asked: " << num(o.excitation.rms) << ")\n";
  y << "  period: " << num(o.excitation.period) << "\n  periods: " << o.excitation.periods << "\n";
  y << "small_signal:         # each below its bound, or the identification is refused\n";
  y << "  peak_current: " << num(r.peak_current) << "   # [A] of the drive's "
    << num(r.current_limit) << " A limit (bound: " << num(o.current_share) << " of it)\n";
  y << "  i2t: " << num(r.i2t_peak) << "   # of fold-back (bound: " << num(o.i2t_limit) << ")\n";
  y << "  current_limited_share: " << num(r.true_current_limited) << "   # simulator's truth\n";
  y << "  deflection_share: " << num(r.deflection_share)
    << "   # the spring's deflection per nut travel below 12 Hz: 1 on a locked platform\n";
  y << "drive:                # w_m / u = K e^{-s tau} w_n^2 / (s^2 + 2 zeta w_n s + w_n^2)\n";
  y << "  gain: " << estimate(d.gain) << "\n";
  y << "  delay: " << estimate(d.delay) << "   # tau [s]\n";
  y << "  natural_frequency: " << estimate(d.natural_frequency) << "   # [Hz]\n";
  y << "  damping: " << estimate(d.damping) << "\n";
  y << "  bandwidth: " << estimate(d.bandwidth) << "   # [Hz], -3 dB\n";
  y << "  peak: {gain: " << num(id.peak_gain) << ", frequency: " << num(id.peak_frequency)
    << "}   # the largest |w_m / u| / K measured, and where [Hz]\n";
  y << "  equivalent_delay: " << estimate(d.equivalent_delay)
    << "   # [s], tau + 2 zeta / w_n: the phase slope\n";
  y << "  equivalent_delay_samples: " << num(id.equivalent_delay_samples) << "\n";
  y << "  transport_samples: " << num(r.transport_samples) << "   # the command path's, known\n";
  y << "  drive_delay_samples: " << id.drive_delay_samples
    << "   # the design's delay.drive: the rest, rounded\n";
  y << "  fit_rms_relative_error: " << num(d.rms_relative_error) << "\n";
  y << "  fit_max_relative_error: " << num(d.max_relative_error) << "\n";
  y << "motor_load:           # K_t i / theta_m = k - w^2 J + j w c, the platform locked, lines "
       "to 12 Hz\n";
  y << "  spring_stiffness: " << estimate(id.spring_stiffness) << "   # K_s [N/m] (the run's "
    << num(id.nominal_spring_stiffness) << ")\n";
  y << "  inertia: " << estimate(id.load.inertia) << "   # [kg m^2] at the motor\n";
  y << "  damping: " << estimate(id.load.damping) << "   # [N m s/rad] at the motor\n";
  y << "  fit_rms_relative_error: " << num(id.load.rms_relative_error) << "\n";
  y << "noise:                # at rest before the excitation\n";
  y << "  spring_force: " << num(r.force_noise) << "   # [N rms], the potentiometer's\n";
  y << "  motor_velocity: " << num(r.motor_velocity_noise) << "   # [rad/s rms], the drive's\n";
  y << "  current: " << num(r.current_noise) << "   # [A rms]\n";
  y << "# The lines: frequency [Hz], the measured w_m / u (re, im), its standard error, the model's"
       " (re, im).\n";
  y << "velocity_response:\n";
  for (const identification::LineResponse& l : r.velocity_response) {
    const std::complex<double> m = d.model.response(l.frequency);
    y << "  - [" << num(l.frequency) << ", " << num(l.response.real()) << ", "
      << num(l.response.imag()) << ", " << num(l.standard_error) << ", " << num(m.real()) << ", "
      << num(m.imag()) << "]\n";
  }
  return y.str();
}

}  // namespace seactl::experiments
