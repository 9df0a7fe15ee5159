#include "seactl/experiments/closed_loop_verification.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "seactl/config/patient.h"
#include "seactl/config/rrdmjls_design_config.h"
#include "seactl/config/rrdmjls_gain_table_file.h"
#include "seactl/experiments/srpar_experiments.h"

namespace seactl::experiments {
namespace {

double db(double x) { return 20.0 * std::log10(x); }

/// The first frequency at which |G| falls below -3 dB, interpolated in dB over log f between
/// the two lines around it; 0 if it never does.
double bandwidth_of(const std::vector<VerifiedLine>& lines) {
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const double g = db(std::abs(lines[i].measured.response));
    if (g >= -3.0) continue;
    if (i == 0) return lines[0].measured.frequency;
    const double g0 = db(std::abs(lines[i - 1].measured.response));
    const double f0 = std::log(lines[i - 1].measured.frequency);
    const double f1 = std::log(lines[i].measured.frequency);
    return std::exp(f0 + (f1 - f0) * (-3.0 - g0) / (g - g0));
  }
  return 0.0;
}

/// The design the run's gain table was made from, on the rig as the run has it.
struct DesignBasis {
  SrparPlatform platform;
  Patient patient;
  Eigen::Matrix2d measurement_noise;
  std::optional<SrparDriveLag> drive;
  int delay = 0;
};

DesignBasis design_basis(const config::RunConfig& rc) {
  // The patient the table was designed for: the run's own where the table says so.
  const bool run_patient =
      config::rrdmjls_gain_table_patient(rc.controller.rrdmjls_gains).has_value();
  const config::RrDmjlsDesign d =
      config::load_rrdmjls_design(rc.controller.rrdmjls_design, nullptr, nullptr,
                                  rc.srpar->identification ? &*rc.srpar->identification : nullptr,
                                  run_patient ? &rc.srpar->patient_file : nullptr);
  if (d.plant != config::RrDmjlsDesign::Plant::kSrparRig) {
    throw std::invalid_argument("verify: the run's design " +
                                rc.controller.rrdmjls_design.string() +
                                " is not a rig design (plant: srpar_rig): it predicts no rig loop");
  }
  DesignBasis b;
  b.platform = config::design_platform(d);
  b.patient = config::load_patient(d.patient_file, b.platform.sample_time).patient;
  b.measurement_noise = d.rig.measurement_noise;
  b.drive = d.rig.drive;
  b.delay = d.rig.delay();
  return b;
}

}  // namespace

config::RunConfig verification_config(config::RunConfig rc, OperationMode mode,
                                      const VerificationOptions& o) {
  if (!rc.srpar) throw std::invalid_argument("verify: an SRPAR run file");
  // The run file's clock (on a rig, real time: a lock-step clock there is not the plant's
  // time), its telemetry log, if it writes one to a file, as build/verify_<mode>.lcmlog.
  if (rc.telemetry.enabled && rc.telemetry.url.starts_with("file://")) {
    rc.telemetry.url = "file://build/verify_";
    rc.telemetry.url.append(mode_name(mode));
    rc.telemetry.url += ".lcmlog?mode=w";
  }
  SrparControllerParams& p = rc.controller.srpar;
  p.reference = ReferenceType::kForce;
  p.force_reference = identification::make_multisine(o.excitation, o.rest_time, rc.sample_time());
  // The feedback loop the design predicts: the reference not known ahead, as the impedance
  // law's is on the rig (a profile's early feedforward would hide the loop behind itself: the
  // force followed the multisine within 0.3 dB to 30 Hz where the loop alone peaks at +3 dB).
  p.force_reference_online = true;
  p.wall = VirtualWallParams{};  // the reference is the multisine alone
  p.mode_source = ModeSource::kConstant;
  p.initial_mode = mode;
  rc.sim.mode_switching.type = config::ModeSwitching::Type::kSchedule;
  rc.sim.mode_switching.times = {0.0};
  rc.sim.mode_switching.modes = {mode};
  rc.sim.patient_voluntary_torque = false;  // the loop's response, not the patient's push
  rc.loop.duration = o.rest_time + p.force_reference.sweep_time + 0.2;
  return rc;
}

VerificationReport verify_srpar(const config::RunConfig& base, const VerificationOptions& o,
                                const run::RunHooks& hooks) {
  if (!base.srpar || base.controller.srpar.type != ControllerType::kRrDmjls ||
      base.controller.srpar.gain_table.structure != RrDmjlsGainTable::Structure::kRig) {
    throw std::invalid_argument(
        "verify: the run's force law must be RR-DMJLS with a rig design's gain table "
        "(controller.rrdmjls: design_rrdmjls_rig.yaml and its gains): verify compares the loop "
        "with that design's prediction");
  }
  const DesignBasis basis = design_basis(base);
  const RrDmjlsRigRows& rows = base.controller.srpar.gain_table.rig;
  const double ts = base.sample_time();
  VerificationReport report;
  report.design_file = base.controller.rrdmjls_design.string();
  report.delay = basis.delay;
  report.pass = true;
  for (OperationMode mode : o.modes) {
    ModeVerification m;
    m.mode = mode;
    const config::RunConfig rc = verification_config(base, mode, o);
    const SignalProfile& excitation = rc.controller.srpar.force_reference;
    SrparRun run = record_srpar_run(rc, hooks);
    m.run = run.run;
    SmallSignalLimits limits;
    limits.current_limit = rc.srpar->platform.drive.current_limit;
    limits.current_fraction = o.current_share;
    limits.i2t_fraction = o.i2t_limit;
    m.limits = small_signal_check(run.trace, run.run, limits);
    const AnkleImpedance& ankle = basis.patient.mode(mode);
    m.prediction = predict_rig_loop(basis.platform, ankle, rows, mode, basis.measurement_noise,
                                    basis.delay, 0.0, basis.drive);
    m.predicted_bandwidth_hz = m.prediction.bandwidth_hz;
    m.predicted_peak_db = db(m.prediction.peak_gain);
    std::string why;
    const auto differs = [&why](const std::string& s) {
      if (!why.empty()) why += "; ";
      why += s;
    };
    if (!run.completed()) {
      differs("the run did not complete: " + run.run.stop_reason);
    } else if (!m.limits.ok) {
      differs("a limit bound, so the response is the limit's, not the loop's: " + m.limits.why);
    } else {
      // The trace holds the controlled cycles; the line analysis wants sample n at n T_s.
      const std::size_t n = static_cast<std::size_t>(rc.cycles()) + 1;
      const std::vector<double> u = at_cycles(run.trace, run.trace.force_reference, n, ts);
      const std::vector<double> y = at_cycles(run.trace, run.trace.force, n, ts);
      const std::vector<identification::LineResponse> measured =
          identification::line_responses(excitation, u, y, ts);
      m.tracking_noise = identification::unexcited_rms(excitation, y, ts);
      for (const identification::LineResponse& l : measured) {
        m.lines.push_back(
            verify_line(l,
                        predict_rig_loop(basis.platform, ankle, rows, mode, basis.measurement_noise,
                                         basis.delay, l.frequency, basis.drive)
                            .probe_gain,
                        o.tolerance()));
      }
      const LinesVerdict v = judge_lines(m.lines);
      m.measured_bandwidth_hz = bandwidth_of(m.lines);
      m.measured_peak_db = v.measured_peak_db;
      m.peak_frequency_hz = v.peak_frequency_hz;
      m.worst_gain_excess_db = v.worst_gain_excess_db;
      m.worst_phase_excess_deg = v.worst_phase_excess_deg;
      m.worst_gain_hz = v.worst_gain_hz;
      m.worst_phase_hz = v.worst_phase_hz;
      const std::string lines_why = lines_verdict_text(m.lines, v, o.tolerance(), "the force");
      if (!lines_why.empty()) differs(lines_why);
    }
    m.pass = why.empty();
    m.why = why;
    report.pass = report.pass && m.pass;
    report.modes.push_back(std::move(m));
  }
  return report;
}

double worst_gain_error_db(const ModeVerification& m) { return worst_gain_error_db(m.lines); }

double worst_phase_error_deg(const ModeVerification& m) { return worst_phase_error_deg(m.lines); }

std::string verification_yaml(const VerificationReport& r, const config::RunConfig& base,
                              const VerificationOptions& o) {
  std::ostringstream y;
  y.precision(10);
  y << "# seactl verify: the force loop F_s / F_d measured in closed loop (a multisine on the "
       "force\n# reference, the user held in each mode) beside its design's prediction.\n";
  y << "kind: seactl_verification\n";
  y << "rig: srpar\n";
  y << "run_file: " << base.file.string() << "\n";
  y << "config_hash: " << base.config_hash << "\n";
  y << "backend: " << (base.backend == config::BackendKind::kEpos ? "epos" : "sim") << "\n";
  y << "design: " << r.design_file << "\n";
  y << "delay: " << r.delay << "   # the design's, samples\n";
  y << "excitation: {rms: " << o.excitation.rms << ", f_min: " << o.excitation.f_min
    << ", f_max: " << o.excitation.f_max << ", lines: " << o.excitation.lines
    << ", period: " << o.excitation.period << ", periods: " << o.excitation.periods << "}\n";
  y << "tolerance: {gain_db: " << o.gain_tolerance_db << ", phase_deg: " << o.phase_tolerance_deg
    << ", to_hz: " << o.compare_to_hz << ", plus: 3 standard errors}\n";
  y << "pass: " << (r.pass ? "true" : "false") << "\n";
  y << "modes:\n";
  for (const ModeVerification& m : r.modes) {
    y << "  " << mode_name(m.mode) << ":\n";
    y << "    pass: " << (m.pass ? "true" : "false") << "\n";
    std::string why = m.why;
    for (char& c : why) {
      if (c == '"') c = '\'';
    }
    y << "    why: \"" << why << "\"\n";
    y << "    peak_current_a: " << m.limits.peak_current << "\n";
    y << "    i2t: " << m.limits.peak_i2t << "\n";
    y << "    tracking_noise_n: " << m.tracking_noise << "\n";
    y << "    measured_peak_db: " << m.measured_peak_db << "\n";
    y << "    predicted_peak_db: " << m.predicted_peak_db << "\n";
    y << "    # [f Hz, measured re, im, standard error, predicted re, im, compared]\n";
    y << "    lines:\n";
    for (const VerifiedLine& v : m.lines) {
      y << "      - [" << v.measured.frequency << ", " << v.measured.response.real() << ", "
        << v.measured.response.imag() << ", " << v.measured.standard_error << ", "
        << v.predicted.real() << ", " << v.predicted.imag() << ", "
        << (v.compared ? "true" : "false") << "]\n";
    }
  }
  return y.str();
}

}  // namespace seactl::experiments
