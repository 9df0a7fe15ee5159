#include "seactl/experiments/patient_identification.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "seactl/config/patient.h"
#include "seactl/control/butterworth_high_pass.h"
#include "seactl/experiments/closed_loop_verification.h"
#include "seactl/experiments/identification_text.h"
#include "seactl/experiments/record_statistics.h"
#include "seactl/experiments/srpar_experiments.h"

namespace seactl::experiments {
namespace {

const auto& num = config::measured_text;

/// y / x at each line, from the two responses to the same reference: the instrument's ratio.
/// Its standard error from both, as independent relative errors.
std::vector<identification::LineResponse> ratio_of(
    const std::vector<identification::LineResponse>& y,
    const std::vector<identification::LineResponse>& x, double scale) {
  std::vector<identification::LineResponse> r(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) {
    identification::LineResponse& l = r[i];
    l.frequency = y[i].frequency;
    l.response = scale * y[i].response / x[i].response;
    l.standard_error =
        std::abs(l.response) * std::hypot(y[i].standard_error / std::abs(y[i].response),
                                          x[i].standard_error / std::abs(x[i].response));
    l.input_amplitude = x[i].output_amplitude;
    l.output_amplitude = scale * y[i].output_amplitude;
  }
  return r;
}

/// The record through ButterworthHighPass4 at `cutoff`, from rest at its first value. Applied
/// to F_s and phi_l alike it leaves their ratio at every line as it is, and takes out of both
/// what the patient does far below the lowest line (Table 1's simulated resistive subject
/// pushes 1 N m at 0.05 Hz, 5 mrad on a 200 N m/rad ankle against the multisine's 0.6 mrad
/// rms): not periodic in the multisine's period, it leaks into every low line.
std::vector<double> high_passed(const std::vector<double>& x, double cutoff, double ts) {
  std::vector<double> y(x.size());
  ButterworthHighPass4 f(cutoff, ts);
  for (std::size_t i = 0; i < x.size(); ++i) y[i] = f.step(x[i] - x.front());
  return y;
}

}  // namespace

config::RunConfig patient_identification_config(config::RunConfig base, OperationMode mode,
                                                const PatientIdentificationOptions& o) {
  VerificationOptions v;
  v.excitation = o.excitation;
  v.rest_time = o.rest_time;
  // The simulated person does what the run file says they do of their own accord (a patient
  // asked to hold still still pushes): the measurement must stand it.
  const bool own_torque = base.sim.patient_voluntary_torque;
  config::RunConfig rc = verification_config(std::move(base), mode, v);
  rc.sim.patient_voluntary_torque = own_torque;
  if (rc.telemetry.enabled && rc.telemetry.url.starts_with("file://")) {
    rc.telemetry.url = "file://build/identify_patient_";
    rc.telemetry.url.append(mode_name(mode));
    rc.telemetry.url += ".lcmlog?mode=w";
  }
  rc.sim.disturbance_torque = SignalProfile{};
  return rc;
}

PatientIdentification identify_srpar_patient(const config::RunConfig& base,
                                             const PatientIdentificationOptions& o,
                                             const run::RunHooks& hooks) {
  if (!base.srpar) throw std::invalid_argument("identify patient: an SRPAR run file");
  if (base.controller.srpar.type != ControllerType::kRrDmjls &&
      base.controller.srpar.type != ControllerType::kHinf) {
    throw std::invalid_argument(
        "identify patient: the run's controller must be a force law (rrdmjls or hinf): the "
        "ankle is measured under the run's own force control");
  }
  const SrparPlatform& p = base.srpar->platform;
  const Patient& file_patient = base.srpar->patient;
  const double ts = base.sample_time();
  PatientIdentification id;
  id.measured = file_patient;
  id.ok = true;
  for (OperationMode mode : o.modes) {
    if (mode == OperationMode::kFixed) {
      throw std::invalid_argument(
          "identify patient: the fixed mode locks the platform: there is no ankle motion to "
          "measure");
    }
    AnkleModeIdentification m;
    m.mode = mode;
    const config::RunConfig rc = patient_identification_config(base, mode, o);
    const SignalProfile& excitation = rc.controller.srpar.force_reference;
    SrparRun run = record_srpar_run(rc, hooks);
    m.run = run.run;
    SmallSignalLimits limits;
    limits.current_limit = p.drive.current_limit;
    limits.current_fraction = o.current_share;
    limits.i2t_fraction = o.i2t_limit;
    m.limits = small_signal_check(run.trace, run.run, limits);
    std::string why;
    const auto refuse = [&why](const std::string& s) {
      if (!why.empty()) why += "; ";
      why += s;
    };
    char b[400];
    if (!run.completed()) {
      refuse("the run did not complete: " + run.run.stop_reason);
    } else if (!m.limits.ok) {
      refuse("a limit bound, so the motion is the limit's, not the ankle's: " + m.limits.why);
    } else {
      const std::size_t n = static_cast<std::size_t>(rc.cycles()) + 1;
      const std::vector<double> u = at_cycles(run.trace, run.trace.force_reference, n, ts);
      const std::vector<double> force = at_cycles(run.trace, run.trace.force, n, ts);
      const std::vector<double> angle = at_cycles(run.trace, run.trace.ankle_angle, n, ts);
      // Half the lowest line: its gain there is 0.997 (and the same on both, which the ratio
      // takes out).
      const double cutoff = 0.5 * o.excitation.f_min;
      const auto f =
          identification::line_responses(excitation, u, high_passed(force, cutoff, ts), ts);
      const auto a =
          identification::line_responses(excitation, u, high_passed(angle, cutoff, ts), ts);
      m.impedance = ratio_of(f, a, p.jacobian);
      const auto from =
          static_cast<std::size_t>(std::llround(identification::measured_start(excitation) / ts));
      const auto to =
          static_cast<std::size_t>(std::llround(identification::measured_end(excitation) / ts));
      m.angle_rms = rms_about_mean(angle, from, std::min(to, n));
      m.load = identification::fit_impedance(m.impedance, 0.0, o.excitation.f_max);
      m.inertia = {m.load.inertia.value - p.platform_inertia, m.load.inertia.ci95};
      m.damping = {m.load.damping.value - p.platform_damping, m.load.damping.ci95};
      m.stiffness = m.load.stiffness;
      if (!(m.load.rms_relative_error <= o.max_fit_error)) {
        std::snprintf(b, sizeof b,
                      "the lines are not a mass, a damper and a spring: the fit misses them by "
                      "%.1f %% rms (at most %.0f %%): the ankle moved on its own or changed "
                      "mode during the measurement",
                      100.0 * m.load.rms_relative_error, 100.0 * o.max_fit_error);
        refuse(b);
      }
      const AnkleImpedance& low = file_patient.lower_limits;
      // The platform's own share is taken off the measured total: an ankle left below the
      // patient file's lower limit says the platform file's share is not the platform's.
      const auto left_below = [&](const char* what, const char* unit, const char* symbol,
                                  double total, double left, double platform, double limit) {
        if (left >= limit) return;
        std::snprintf(b, sizeof b,
                      "the platform and the ankle measure %.4g %s, which leaves %.4g for the "
                      "ankle once the platform file's %s (%.4g) is taken off, below the patient "
                      "file's lower limit %.4g: is the platform's %s its file's?",
                      total, unit, left, symbol, platform, limit, what);
        refuse(b);
      };
      left_below("inertia", "kg m^2", "J_plat", m.load.inertia.value, m.inertia.value,
                 p.platform_inertia, low.inertia);
      left_below("damping", "N m s/rad", "C_plat", m.load.damping.value, m.damping.value,
                 p.platform_damping, low.damping);
      if (!(m.stiffness.value >= low.stiffness)) {
        std::snprintf(b, sizeof b,
                      "the ankle's stiffness measures %.4g +- %.2g N m/rad, below the patient "
                      "file's lower limit %.4g",
                      m.stiffness.value, m.stiffness.ci95, low.stiffness);
        refuse(b);
      }
    }
    m.ok = why.empty();
    m.why = why;
    if (m.ok) {
      id.measured.modes[mode_index(mode)] = {m.inertia.value, m.damping.value, m.stiffness.value};
    }
    id.ok = id.ok && m.ok;
    id.modes.push_back(std::move(m));
  }
  return id;
}

std::string patient_identification_yaml(const PatientIdentification& id,
                                        const config::RunConfig& base,
                                        const PatientIdentificationOptions& o) {
  const config::SrparRig& rig = *base.srpar;
  const config::PatientFile file = config::load_patient(rig.patient_file, base.sample_time());
  const Patient& p = id.measured;
  const std::string from = rig.patient_file.string();
  std::ostringstream y;
  y << kPatientIdentificationMarker << " from the run file " << base.file.string()
    << "\n# (config_hash " << base.config_hash << ", the "
    << (base.backend == config::BackendKind::kEpos ? "epos" : "sim")
    << " backend): the ankle measured in each mode below under the run's force law, a "
    << num(o.excitation.rms) << " N rms\n# multisine on the force reference from "
    << num(o.excitation.f_min) << " to " << num(o.excitation.f_max) << " Hz, "
    << o.excitation.periods << " periods of " << num(o.excitation.period)
    << " s, no limit bound. Z = J F_s / phi_l = K_h - w^2 (J_plat + J_h)\n# + j w (C_plat + "
       "C_h) fitted at the lines; the platform file's J_plat "
    << num(rig.platform.platform_inertia) << " kg m^2 and C_plat "
    << num(rig.platform.platform_damping)
    << " N m s/rad taken off.\n# Intervals are 95 %. What is not measured here (the fixed mode, "
       "the lower limits, the Markov\n# chain, the push rates, the mode detector) is "
    << from << "'s.\n";
  y << "name: " << p.name << "\n\n";
  y << "modes:\n";
  for (OperationMode m : kAllOperationModes) {
    const AnkleImpedance& a = p.mode(m);
    const AnkleModeIdentification* mi = nullptr;
    for (const AnkleModeIdentification& x : id.modes) {
      if (x.mode == m) mi = &x;
    }
    y << "  " << mode_name(m) << ":";
    if (mi == nullptr) {
      y << "   # not measured: " << from << "'s\n";
      y << "    inertia: " << config::exact_text(a.inertia) << "\n";
      y << "    damping: " << config::exact_text(a.damping) << "\n";
      y << "    stiffness: " << config::exact_text(a.stiffness) << "\n";
      continue;
    }
    const AnkleImpedance& was = file.patient.mode(m);
    y << "   # measured: the mass-damper-spring misses the lines by "
      << num(100.0 * mi->load.rms_relative_error) << " % rms; the ankle moved "
      << num(mi->angle_rms) << " rad rms\n";
    y << "    inertia: " << num(a.inertia) << "     # J_h [kg m^2] +- " << num(mi->inertia.ci95)
      << " (" << from << ": " << num(was.inertia) << ")\n";
    y << "    damping: " << num(a.damping) << "     # C_h [N m s/rad] +- " << num(mi->damping.ci95)
      << " (" << from << ": " << num(was.damping) << ")\n";
    y << "    stiffness: " << num(a.stiffness) << "   # K_h [N m/rad] +- "
      << num(mi->stiffness.ci95) << " (" << from << ": " << num(was.stiffness) << ")\n";
  }
  const auto impedance = [&y](const char* key, const AnkleImpedance& a) {
    y << key << ":\n";
    y << "  inertia: " << config::exact_text(a.inertia) << "\n";
    y << "  damping: " << config::exact_text(a.damping) << "\n";
    y << "  stiffness: " << config::exact_text(a.stiffness) << "\n";
  };
  y << "\n";
  impedance("lower_limits", p.lower_limits);
  y << "\ntransition_matrix:   # P of Eq. 36, rows from (fixed, resistive, passive)\n";
  for (int r = 0; r < 3; ++r) {
    y << "  - [" << config::exact_text(p.transition_matrix(r, 0)) << ", "
      << config::exact_text(p.transition_matrix(r, 1)) << ", "
      << config::exact_text(p.transition_matrix(r, 2)) << "]\n";
  }
  y << "\npush_rate:   # [N m/s]\n";
  y << "  resistive: " << config::exact_text(p.push_rate[mode_index(OperationMode::kResistive)])
    << "\n";
  y << "  passive: " << config::exact_text(p.push_rate[mode_index(OperationMode::kPassive)])
    << "\n";
  const ModeDetectorThresholds& d = file.mode_detector;
  y << "\nmode_detector:   # Eqs. 37-38\n";
  y << "  cutoff_frequency: " << config::exact_text(d.cutoff_frequency) << "\n";
  y << "  fixed_max_velocity: " << config::exact_text(d.fixed_max_velocity) << "\n";
  y << "  resistive_max_velocity: " << config::exact_text(d.resistive_max_velocity) << "\n";
  y << "  angle_threshold: " << config::exact_text(d.angle_threshold) << "\n";
  y << "  dwell_time: " << config::exact_text(d.dwell_time) << "\n";
  y << "\n# The lines per mode: frequency [Hz], the measured Z (re, im) [N m/rad], its standard "
       "error.\n";
  for (const AnkleModeIdentification& m : id.modes) {
    y << "# " << mode_name(m.mode) << ":\n";
    for (const identification::LineResponse& l : m.impedance) {
      y << "#   [" << num(l.frequency) << ", " << num(l.response.real()) << ", "
        << num(l.response.imag()) << ", " << num(l.standard_error) << "]\n";
    }
  }
  return y.str();
}

}  // namespace seactl::experiments
