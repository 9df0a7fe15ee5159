// seactl verify: the rig's force loop against its design's prediction (issue 21, item 3).
// Parsing and printing only: the runs and the comparison are
// experiments/closed_loop_verification.h.
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "commands.h"
#include "commissioning_run.h"
#include "json_writer.h"
#include "output_file.h"
#include "seactl/config/run_config.h"
#include "seactl/experiments/closed_loop_verification.h"
#include "seactl/experiments/rotary_verification.h"

namespace seactl::apps {
namespace {

constexpr OutputKind kVerificationKind{"kind: seactl_verification", false,
                                       "a verification written by `seactl verify`"};

std::string band_text(double hz, double up_to) {
  char b[64];
  if (hz > 0.0) {
    std::snprintf(b, sizeof b, "%.1f Hz", hz);
  } else {
    std::snprintf(b, sizeof b, "none to %.0f Hz", up_to);
  }
  return b;
}

/// The rotary joint's verification: the cascade's tracking against the rules' prediction.
int verify_rotary(const Args& args, const config::RunConfig& rc) {
  experiments::RotaryVerificationOptions o;
  // The position multisine's rms [rad]: from where the encoders' counts (4.8e-5 rad) are a
  // fiftieth of it to where the shipped joint's torque passes half its limit (0.05 rad).
  const std::optional<double> rms =
      number_option(args, "rms", o.excitation.rms, 0.0025, 0.05, "rad (the link's multisine)");
  if (!rms) return kExitBadInput;
  o.excitation.rms = *rms;
  const double max_torque = rc.rotary->joint.max_torque;
  const std::optional<double> preload =
      number_option(args, "preload", 0.0, -max_torque, max_torque, "N m (the link's preload)");
  if (!preload) return kExitBadInput;
  o.preload = *preload;
  if (!args.json) {
    std::printf(
        "seactl verify: %s on the %s backend: a %.3f rad rms multisine on the link's position "
        "reference, %.2f-%.0f Hz (each line the same speed), %d periods of %.3f s, payload %s, "
        "preload %.2f N m\n",
        args.config.c_str(), rc.backend == config::BackendKind::kEpos ? "epos" : "sim",
        o.excitation.rms, o.excitation.f_min, o.excitation.f_max, o.excitation.periods,
        o.excitation.period, rc.rotary->payload.name.c_str(), o.preload);
  }
  experiments::RotaryVerificationReport r;
  try {
    r = experiments::verify_rotary(rc, o);
  } catch (const config::ConfigError& e) {
    return report_config_error(e, e.file(), e.key_path(), args.json);
  } catch (const std::invalid_argument& e) {
    return bad_input(args.config + ": " + e.what());
  }
  const double gain_error = experiments::worst_gain_error_db(r.lines);
  const double phase_error = experiments::worst_phase_error_deg(r.lines);
  if (args.json) {
    JsonWriter j;
    j.begin().key("verify").value(std::string("fourbythree_joint")).key("pass").value(r.pass);
    j.key("why").value(r.why).key("payload").value(r.payload);
    j.key("link_inertia").value(r.link_inertia);
    j.key("delay").value(static_cast<long long>(r.sampling.delay_samples));
    j.key("measured_peak_db").value(r.measured_peak_db);
    j.key("predicted_peak_db").value(r.predicted_peak_db);
    j.key("peak_frequency_hz").value(r.peak_frequency_hz);
    j.key("worst_gain_error_db").value(gain_error);
    j.key("worst_phase_error_deg").value(phase_error);
    j.key("tracking_noise_rad").value(r.tracking_noise);
    j.key("linear_gain_error_db").value(r.linear_gain_error_db);
    j.key("linear_phase_error_deg").value(r.linear_phase_error_deg);
    j.key("motor_speed_rms").value(r.motor_speed_rms);
    j.key("equivalent_friction").value(r.equivalent_friction);
    j.key("equivalent_gain_error_db").value(r.equivalent_gain_error_db);
    j.key("equivalent_phase_error_deg").value(r.equivalent_phase_error_deg);
    j.key("peak_torque_nm").value(r.peak_torque).key("i2t").value(r.i2t_peak);
    j.key("preload_nm").value(r.preload);
    j.key("measured_preload_nm").value(r.measured_preload);
    j.key("spring_torque_min_nm").value(r.spring_torque_min);
    j.key("spring_torque_max_nm").value(r.spring_torque_max);
    j.key("crosses_gap").value(r.crosses_gap());
    j.end();
    std::printf("%s\n", j.str().c_str());
  } else {
    std::printf(
        "  against the tuning rules' gains for J_l %.4f kg m^2 (K_p,v %.3f, K_p,p %.4f), the "
        "loops closed at %.0f Hz with %d sample%s of delay\n",
        r.link_inertia, r.gains.kp_v, r.gains.kp_p, 1.0 / r.sampling.sample_time,
        r.sampling.delay_samples, r.sampling.delay_samples == 1 ? "" : "s");
    std::printf(
        "  %s: peak %+.2f dB at %.2f Hz (predicted %+.2f); worst line %.2f dB, %.1f deg off the "
        "prediction (allowed %.1f dB, %.0f deg, and 3 standard errors); tracking noise %.2e "
        "rad; torque %.2f N m of %.1f, I2t %.3f\n",
        r.pass ? "PASS" : "FAIL", r.measured_peak_db, r.peak_frequency_hz, r.predicted_peak_db,
        gain_error, phase_error, o.gain_tolerance_db, o.phase_tolerance_deg, r.tracking_noise,
        r.peak_torque, r.torque_limit, r.i2t_peak);
    if (!r.pass) std::printf("    %s\n", r.why.c_str());
    if (!r.lines.empty()) {
      // The backlash scatters some lines from period to period: their bands are wide, so the
      // worst line's error says less than how near any line came to its band.
      std::printf(
          "  the line nearest its band: %.2f dB (at %.2f Hz) and %.1f deg (at %.2f Hz) %s it\n",
          std::fabs(r.worst_gain_excess_db), r.worst_gain_hz, std::fabs(r.worst_phase_excess_deg),
          r.worst_phase_hz,
          r.worst_gain_excess_db <= 0.0 && r.worst_phase_excess_deg <= 0.0 ? "inside" : "beyond");
    }
    if (!r.lines.empty()) {
      // Where the spring's torque changes sign the link crosses the backlash's gap, and the
      // small signal is the backlash's as much as the loop's.
      if (r.crosses_gap()) {
        std::printf(
            "  the spring's torque went from %+.2f to %+.2f N m over a period (the preload the "
            "drive held, %.2f N m, less J_l q''): it crossed the backlash's gap%s\n",
            r.spring_torque_min, r.spring_torque_max, r.measured_preload,
            r.backlash > 0.0 ? "; a preload beyond the excitation's J_l q'' keeps it on one side"
                             : "");
      } else {
        std::printf(
            "  the spring's torque stayed between %+.2f and %+.2f N m over a period (the preload "
            "the drive held, %.2f N m, less J_l q''): on one side of the backlash's gap\n",
            r.spring_torque_min, r.spring_torque_max, r.measured_preload);
      }
    }
    if (!r.linear.empty()) {
      std::printf(
          "  the prediction is the joint file's model simulated (backlash %.4f rad, Coulomb "
          "friction %.2f N m); the tuning rules' linear model is %.2f dB, %.1f deg off the "
          "measured loop at its worst line\n",
          r.backlash, r.coulomb_friction, r.linear_gain_error_db, r.linear_phase_error_deg);
      if (r.coulomb_friction > 0.0) {
        std::printf(
            "  with the Coulomb friction as the viscous friction it is at the motor's %.3f rad/s "
            "rms (f_m + C_m sqrt(2/pi) / sigma = %.1f N m s/rad), %.2f dB, %.1f deg\n",
            r.motor_speed_rms, r.equivalent_friction, r.equivalent_gain_error_db,
            r.equivalent_phase_error_deg);
      }
    }
    std::printf(r.pass ? "PASS: the joint's loop is the one its gains predict\n"
                       : "FAIL: the joint's loop is not the one its gains predict. Do not use "
                         "these gains on this joint: identify it (seactl identify), tune from "
                         "the identification (design tune --identified) and verify again\n");
  }
  if (const int e = write_output_file(args.out, experiments::rotary_verification_yaml(r, rc, o),
                                      args.json, rc.input_files, kVerificationKind)) {
    return e;
  }
  return r.pass ? kExitOk : kExitBadInput;
}

}  // namespace

int verify(const Args& args) {
  if (args.words.size() != 1) return bad_input("'verify' takes no subcommand");
  if (!expect_options(args, {"rms", "preload"})) return kExitBadInput;
  if (args.config.empty()) return bad_input("verify needs --config RUN.yaml (the rig's run file)");
  config::RunConfig rc;
  if (const int e = load_srpar_commissioning_run(args, "verification", kVerificationKind, rc, true))
    return e;
  if (rc.rotary) return verify_rotary(args, rc);
  experiments::VerificationOptions o;
  const std::optional<double> rms = number_option(args, "rms", o.excitation.rms, 0.1, 20.0, "N");
  if (!rms) return kExitBadInput;
  o.excitation.rms = *rms;
  if (args.option("preload")) {
    return bad_input(
        "--preload is the rotary joint's (a weight on its link); the SRPAR's platform carries "
        "the patient");
  }
  if (!args.json) {
    std::printf(
        "seactl verify: %s on the %s backend: a %.1f N rms multisine on the force reference, "
        "%.0f-%.0f Hz, %d periods of %.3f s, the user held in each mode\n",
        args.config.c_str(), rc.backend == config::BackendKind::kEpos ? "epos" : "sim",
        o.excitation.rms, o.excitation.f_min, o.excitation.f_max, o.excitation.periods,
        o.excitation.period);
  }
  experiments::VerificationReport r;
  try {
    r = experiments::verify_srpar(rc, o);
  } catch (const config::ConfigError& e) {
    return report_config_error(e, e.file(), e.key_path(), args.json);
  } catch (const std::invalid_argument& e) {
    return bad_input(args.config + ": " + e.what());
  }
  if (args.json) {
    JsonWriter j;
    j.begin().key("verify").value(std::string("srpar")).key("pass").value(r.pass);
    j.key("design").value(r.design_file).key("delay").value(static_cast<long long>(r.delay));
    j.key("modes").object();
    for (const experiments::ModeVerification& m : r.modes) {
      j.key(std::string(mode_name(m.mode))).object();
      j.key("pass").value(m.pass).key("why").value(m.why);
      j.key("measured_bandwidth_hz").value(m.measured_bandwidth_hz);
      j.key("predicted_bandwidth_hz").value(m.predicted_bandwidth_hz);
      j.key("measured_peak_db").value(m.measured_peak_db);
      j.key("predicted_peak_db").value(m.predicted_peak_db);
      j.key("worst_gain_error_db").value(experiments::worst_gain_error_db(m));
      j.key("worst_phase_error_deg").value(experiments::worst_phase_error_deg(m));
      j.key("tracking_noise_n").value(m.tracking_noise);
      j.key("peak_current_a").value(m.limits.peak_current).key("i2t").value(m.limits.peak_i2t);
      j.end_object();
    }
    j.end_object();
    j.end();
    std::printf("%s\n", j.str().c_str());
  } else {
    std::printf("  against %s (its prediction: delay %d samples, the design's plant)\n",
                r.design_file.c_str(), r.delay);
    for (const experiments::ModeVerification& m : r.modes) {
      const double last = m.lines.empty() ? o.excitation.f_max : m.lines.back().measured.frequency;
      std::printf(
          "  %-9s %s: peak %+.2f dB at %.1f Hz (predicted %+.2f), -3 dB at %s (predicted %s); "
          "worst line %.2f dB, %.1f deg off the prediction (allowed %.1f dB, %.0f deg, and 3 "
          "standard errors); tracking noise %.3f N; current %.2f A, I2t %.3f\n",
          std::string(mode_name(m.mode)).c_str(), m.pass ? "PASS" : "FAIL", m.measured_peak_db,
          m.peak_frequency_hz, m.predicted_peak_db,
          band_text(m.measured_bandwidth_hz, last).c_str(),
          band_text(m.predicted_bandwidth_hz, 250.0).c_str(), experiments::worst_gain_error_db(m),
          experiments::worst_phase_error_deg(m), o.gain_tolerance_db, o.phase_tolerance_deg,
          m.tracking_noise, m.limits.peak_current, m.limits.peak_i2t);
      if (!m.pass) std::printf("            %s\n", m.why.c_str());
    }
    std::printf(r.pass ? "PASS: the loop is the one its design predicts in every mode\n"
                       : "FAIL: the loop is not the one its design predicts. Do not use this "
                         "design on this rig: identify the rig (seactl identify), design from "
                         "the identification (design rrdmjls --identified) and verify again\n");
  }
  if (const int e = write_output_file(args.out, experiments::verification_yaml(r, rc, o), args.json,
                                      rc.input_files, kVerificationKind)) {
    return e;
  }
  return r.pass ? kExitOk : kExitBadInput;
}

}  // namespace seactl::apps
