// seactl identify: the rig's plant measured from its own data (issue 21, item 1). Parsing and
// printing only: the run, the analysis and the file are experiments/drive_identification.h.
#include <cstdio>
#include <stdexcept>
#include <string>

#include "commands.h"
#include "commissioning_run.h"
#include "json_writer.h"
#include "output_file.h"
#include "seactl/config/run_config.h"
#include "seactl/experiments/drive_identification.h"
#include "seactl/experiments/patient_identification.h"
#include "seactl/experiments/rotary_identification.h"

namespace seactl::apps {
namespace {

constexpr OutputKind kIdentificationKind{"kind: seactl_identification", false,
                                         "an identification written by `seactl identify`"};

void estimate_json(JsonWriter& j, const char* key, const identification::Estimate& e) {
  j.key(key).object().key("value").value(e.value).key("ci95").value(e.ci95).end_object();
}

/// The rotary joint's identification as `command` ("identify", "identify payload") runs it:
/// says what it runs, then runs it into `id`; false (said: nothing written) if refused.
bool run_rotary_identification(const Args& args, const config::RunConfig& rc, const char* command,
                               const experiments::RotaryIdentificationOptions& o,
                               experiments::RotaryIdentification& id) {
  if (!args.json) {
    std::printf(
        "seactl %s: %s on the %s backend: Sec. 4's trapezoid with the payload mounted (the run "
        "file's gains, for %s), both encoders recorded\n",
        command, args.config.c_str(), rc.backend == config::BackendKind::kEpos ? "epos" : "sim",
        rc.rotary->payload.name.c_str());
  }
  try {
    id = experiments::identify_rotary(rc, o);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "seactl: %s refused: %s; nothing written\n", command, e.what());
    return false;
  }
  return true;
}

/// The rotary joint's identification: the trapezoid of its run file, the link side fitted.
int identify_rotary(const Args& args, const config::RunConfig& rc) {
  if (args.option("rms") || args.option("f-max") || args.option("periods")) {
    return bad_input(
        "--rms, --f-max and --periods are the SRPAR's multisine; the rotary joint's "
        "identification runs its run file's trapezoid");
  }
  const experiments::RotaryIdentificationOptions o;
  experiments::RotaryIdentification id;
  if (!run_rotary_identification(args, rc, "identify", o, id)) return kExitBadInput;
  if (args.json) {
    JsonWriter j;
    j.begin().key("identify").value(std::string("fourbythree_joint"));
    j.key("completed").value(id.completed()).key("stop_reason").value(id.run.stop_reason);
    j.key("limits_bound").value(id.limits_bound).key("limits").value(id.limits);
    j.key("peak_torque_n_m").value(id.peak_torque).key("torque_limit_n_m").value(id.torque_limit);
    j.key("i2t").value(id.i2t_peak).key("samples").value(static_cast<long long>(id.samples));
    j.key("payload").value(id.payload).key("file_link_inertia_kg_m2").value(id.file_inertia);
    j.key("payload_differs").value(id.payload_differs);
    if (id.completed()) {
      j.key("link").object();
      estimate_json(j, "inertia_kg_m2", id.link.inertia);
      estimate_json(j, "spring_damping_n_m_s_rad", id.link.damping);
      estimate_json(j, "backlash_rad", id.link.backlash);
      j.key("residual_share").value(id.link.residual_share);
      j.key("acceleration_rms_rad_s2").value(id.link.excitation);
      j.end_object();
      j.key("motor").object();
      estimate_json(j, "inertia_kg_m2", id.motor.inertia);
      estimate_json(j, "viscous_friction_n_m_s_rad", id.motor.viscous);
      estimate_json(j, "coulomb_friction_n_m", id.motor.coulomb);
      j.key("residual_share").value(id.motor.residual_share);
      j.key("rows").value(static_cast<long long>(id.motor.rows));
      j.end_object();
    }
    j.end();
    std::printf("%s\n", j.str().c_str());
  } else {
    std::printf(
        "  small signal: peak torque %.2f N m of %.1f (bound %.0f %%), I2t %.3f (bound "
        "%.2f)%s\n",
        id.peak_torque, id.torque_limit, 100.0 * o.torque_share, id.i2t_peak, o.i2t_limit,
        id.limits_bound ? "" : ": no limit bound");
  }
  if (!id.completed()) {
    std::fprintf(stderr,
                 "seactl: identification refused: the run ended early: %s; nothing "
                 "written\n",
                 id.run.stop_reason.c_str());
    return kExitFault;
  }
  if (id.limits_bound) {
    std::fprintf(stderr,
                 "seactl: identification refused: %s (a motion at the joint's limits measures "
                 "the limits); nothing written\n",
                 id.limits.c_str());
    return kExitBadInput;
  }
  if (!args.json) {
    const RotaryJoint& jt = rc.rotary->joint;
    std::printf(
        "  link:             J_l %.4f +- %.4f kg m^2 (the payload file's %s: %.4f), h %.3f +- "
        "%.3f N m s/rad (the joint file's %.3f), backlash %.4f +- %.4f rad (the joint file's "
        "%.4f); %.1f %% of the link's acceleration unexplained, %zu samples\n",
        id.link.inertia.value, id.link.inertia.ci95, id.payload.c_str(), id.file_inertia,
        id.link.damping.value, id.link.damping.ci95, jt.spring_damping, id.link.backlash.value,
        id.link.backlash.ci95, jt.backlash, 100.0 * id.link.residual_share, id.samples);
    std::printf(
        "  motor:            J_m %.4f +- %.4f kg m^2 (the joint file's %.4f), f_m %.3f +- %.3f "
        "N m s/rad (%.3f), C_m %.3f +- %.3f N m (%.3f); %.1f %% of its torque unexplained, %zu "
        "samples moving\n",
        id.motor.inertia.value, id.motor.inertia.ci95, jt.motor_inertia, id.motor.viscous.value,
        id.motor.viscous.ci95, jt.motor_viscous, id.motor.coulomb.value, id.motor.coulomb.ci95,
        jt.motor_coulomb, 100.0 * id.motor.residual_share, id.motor.rows);
  }
  if (id.payload_differs) {
    std::fprintf(stderr,
                 "seactl: warning: the link measures J_l %.4f +- %.4f kg m^2, the URDF's link and "
                 "the payload file %s give %.4f (%+.1f %%): is the payload mounted the file's? "
                 "design tune --identified takes the measured J_l\n",
                 id.link.inertia.value, id.link.inertia.ci95, id.payload.c_str(), id.file_inertia,
                 100.0 * (id.link.inertia.value / id.file_inertia - 1.0));
  }
  return write_output_file(args.out, experiments::rotary_identification_yaml(id, rc, o), args.json,
                           rc.input_files, kIdentificationKind);
}

constexpr OutputKind kPatientKind{experiments::kPatientIdentificationMarker, false,
                                  "a patient file written by `seactl identify patient`"};

/// --name: the name a written file gives what it describes (`what`: "patient", "payload"), 1 to
/// 64 letters, digits, '_' or '-'; `fallback` without it; nullopt (said) for another.
std::optional<std::string> name_option(const Args& args, const char* what,
                                       const std::string& fallback) {
  const std::string* n = args.option("name");
  if (n == nullptr) return fallback;
  const bool plain = !n->empty() && n->size() <= 64 &&
                     n->find_first_not_of(
                         "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                         "0123456789_-") == std::string::npos;
  if (!plain) {
    bad_input("--name '" + *n + "': expected a " + what +
              " name of 1 to 64 letters, digits, '_' or '-'");
    return std::nullopt;
  }
  return *n;
}

/// seactl identify patient: the patient's ankle per mode, written as their patient file.
int identify_patient(const Args& args) {
  if (!expect_options(args, {"rms", "periods", "name"})) return kExitBadInput;
  if (args.config.empty()) {
    return bad_input(
        "identify patient needs --config RUN.yaml (the run file of the patient on "
        "the rig)");
  }
  experiments::PatientIdentificationOptions o;
  const std::optional<double> rms = number_option(args, "rms", o.excitation.rms, 0.5, 20.0, "N");
  const std::optional<std::uint64_t> periods = integer_option(args, "periods", 4, 2, 50);
  if (!rms || !periods) return kExitBadInput;
  o.excitation.rms = *rms;
  o.excitation.periods = static_cast<int>(*periods);
  // --name: the written file's patient `name` (a new person's; their prescription names it).
  const std::optional<std::string> name = name_option(args, "patient", "");
  if (!name) return kExitBadInput;
  config::RunConfig rc;
  if (const int e = load_srpar_commissioning_run(args, "patient identification", kPatientKind, rc))
    return e;
  if (!args.json) {
    std::printf(
        "seactl identify patient: %s on the %s backend, patient %s: a %.2f N rms multisine on "
        "the force reference, %.2f-%.0f Hz, %d periods of %.3f s, per mode (ask the patient to "
        "hold the platform for resistive, to let it lead for passive)\n",
        args.config.c_str(), rc.backend == config::BackendKind::kEpos ? "epos" : "sim",
        rc.srpar->patient.name.c_str(), o.excitation.rms, o.excitation.f_min, o.excitation.f_max,
        o.excitation.periods, o.excitation.period);
  }
  experiments::PatientIdentification id;
  try {
    id = experiments::identify_srpar_patient(rc, o);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "seactl: patient identification refused: %s; nothing written\n", e.what());
    return kExitBadInput;
  }
  if (!name->empty()) id.measured.name = *name;
  const Patient& was = rc.srpar->patient;
  if (args.json) {
    JsonWriter j;
    j.begin().key("identify").value(std::string("patient"));
    j.key("patient").value(id.measured.name).key("ok").value(id.ok);
    j.key("modes").object();
    for (const experiments::AnkleModeIdentification& m : id.modes) {
      j.key(std::string(mode_name(m.mode))).object();
      j.key("ok").value(m.ok).key("why").value(m.why);
      j.key("completed").value(m.run.outcome == run::RunOutcome::kCompleted);
      j.key("peak_current_a").value(m.limits.peak_current).key("i2t").value(m.limits.peak_i2t);
      if (!m.impedance.empty()) {
        estimate_json(j, "inertia_kg_m2", m.inertia);
        estimate_json(j, "damping_n_m_s_rad", m.damping);
        estimate_json(j, "stiffness_n_m_rad", m.stiffness);
        j.key("fit_rms_relative_error").value(m.load.rms_relative_error);
        j.key("angle_rms_rad").value(m.angle_rms);
      }
      const AnkleImpedance& f = was.mode(m.mode);
      j.key("file").object().key("inertia_kg_m2").value(f.inertia);
      j.key("damping_n_m_s_rad").value(f.damping).key("stiffness_n_m_rad").value(f.stiffness);
      j.end_object().end_object();
    }
    j.end_object().end();
    std::printf("%s\n", j.str().c_str());
  } else {
    for (const experiments::AnkleModeIdentification& m : id.modes) {
      const AnkleImpedance& f = was.mode(m.mode);
      std::printf("  %-9s small signal: peak current %.2f A, I2t %.3f\n",
                  std::string(mode_name(m.mode)).c_str(), m.limits.peak_current, m.limits.peak_i2t);
      if (!m.impedance.empty()) {
        std::printf(
            "            K_h %.4g +- %.2g N m/rad, J_h %.4g +- %.2g kg m^2, C_h %.4g +- %.2g N m "
            "s/rad (the patient file's: %.4g, %.4g, %.4g); the fit misses the lines by %.1f %% "
            "rms, motion %.2g rad rms\n",
            m.stiffness.value, m.stiffness.ci95, m.inertia.value, m.inertia.ci95, m.damping.value,
            m.damping.ci95, f.stiffness, f.inertia, f.damping, 100.0 * m.load.rms_relative_error,
            m.angle_rms);
      }
    }
  }
  if (!id.ok) {
    for (const experiments::AnkleModeIdentification& m : id.modes) {
      if (m.ok) continue;
      std::fprintf(stderr, "seactl: patient identification refused in the %s mode: %s\n",
                   std::string(mode_name(m.mode)).c_str(), m.why.c_str());
    }
    std::fprintf(stderr, "seactl: nothing written\n");
    return kExitBadInput;
  }
  return write_output_file(args.out, experiments::patient_identification_yaml(id, rc, o), args.json,
                           rc.input_files, kPatientKind);
}

constexpr OutputKind kPayloadKind{experiments::kPayloadIdentificationMarker, false,
                                  "a payload file written by `seactl identify payload`"};

/// seactl identify payload: the rotary joint's mounted payload, written as its payload file.
int identify_payload(const Args& args) {
  if (!expect_options(args, {"mass", "name"})) return kExitBadInput;
  if (args.config.empty()) {
    return bad_input(
        "identify payload needs --config RUN.yaml (the run file of the joint carrying it)");
  }
  if (!args.option("mass")) {
    return bad_input(
        "identify payload needs --mass KG, the payload's weighed mass: the joint measures its "
        "inertia, not its mass");
  }
  const std::optional<double> mass = number_option(args, "mass", 0.0, 0.0, 20.0, "kg");
  if (!mass) return kExitBadInput;
  const std::optional<std::string> name = name_option(args, "payload", "identified_payload");
  if (!name) return kExitBadInput;
  config::RunConfig rc;
  if (const int e =
          load_srpar_commissioning_run(args, "payload identification", kPayloadKind, rc, true))
    return e;
  if (!rc.rotary) {
    return bad_input(args.config +
                     ": identify payload is the rotary joint's (a run file with rig: "
                     "fourbythree_joint); the SRPAR's patient is `identify patient`");
  }
  experiments::RotaryIdentification id;
  if (!run_rotary_identification(args, rc, "identify payload", {}, id)) return kExitBadInput;
  const experiments::IdentifiedPayload p = experiments::identified_payload(id, rc, *mass, *name);
  if (args.json) {
    JsonWriter j;
    j.begin().key("identify").value(std::string("payload")).key("ok").value(p.ok);
    j.key("why").value(p.why).key("name").value(p.payload.name);
    j.key("mass_kg").value(p.payload.mass).key("axis_inertia_kg_m2").value(p.payload.axis_inertia);
    estimate_json(j, "link_inertia_kg_m2", id.link.inertia);
    j.key("urdf_link_inertia_kg_m2").value(p.urdf_link_inertia);
    j.key("peak_torque_n_m").value(id.peak_torque).key("i2t").value(id.i2t_peak);
    j.end();
    std::printf("%s\n", j.str().c_str());
  } else if (p.ok) {
    std::printf(
        "  the link: J_l %.4f +- %.4f kg m^2, of which the URDF's link %.4f: the payload %s adds "
        "%.4f kg m^2 about the axis (mass %.3g kg, as given); peak torque %.2f N m, I2t %.3f\n",
        p.link_inertia, p.link_inertia_ci95, p.urdf_link_inertia, p.payload.name.c_str(),
        p.payload.axis_inertia, p.payload.mass, id.peak_torque, id.i2t_peak);
  }
  if (!p.ok) {
    std::fprintf(stderr, "seactl: payload identification refused: %s; nothing written\n",
                 p.why.c_str());
    return kExitBadInput;
  }
  if (p.within_interval_of_none) {
    std::fprintf(stderr,
                 "seactl: note: the link measures the URDF's link alone, within its "
                 "interval: the payload is written as adding no inertia\n");
  }
  return write_output_file(args.out, experiments::identified_payload_yaml(p, id, rc), args.json,
                           rc.input_files, kPayloadKind);
}

}  // namespace

int identify(const Args& args) {
  if (args.words.size() == 2 && args.words[1] == "patient") return identify_patient(args);
  if (args.words.size() == 2 && args.words[1] == "payload") return identify_payload(args);
  if (args.words.size() != 1) {
    return bad_input("'identify' takes one subcommand: patient (SRPAR) or payload (rotary joint)");
  }
  if (!expect_options(args, {"rms", "f-max", "periods"})) return kExitBadInput;
  if (args.config.empty())
    return bad_input("identify needs --config RUN.yaml (the rig's run file)");
  experiments::DriveIdentificationOptions o;
  const std::optional<double> rms = number_option(args, "rms", 5.0, 0.01, 100.0, "rad/s");
  const std::optional<double> f_max = number_option(args, "f-max", 200.0, 5.0, 450.0, "Hz");
  const std::optional<std::uint64_t> periods = integer_option(args, "periods", 5, 2, 50);
  if (!rms || !f_max || !periods) return kExitBadInput;
  o.excitation.rms = *rms;
  o.excitation.f_max = *f_max;
  o.excitation.periods = static_cast<int>(*periods);
  config::RunConfig rc;
  if (const int e =
          load_srpar_commissioning_run(args, "identification", kIdentificationKind, rc, true))
    return e;
  if (rc.rotary) return identify_rotary(args, rc);
  if (!args.json) {
    std::printf(
        "seactl identify: %s on the %s backend: a %.2f rad/s rms multisine to %.0f Hz, "
        "%d periods of %.3f s, the platform locked\n",
        args.config.c_str(), rc.backend == config::BackendKind::kEpos ? "epos" : "sim",
        o.excitation.rms, o.excitation.f_max, o.excitation.periods, o.excitation.period);
  }
  const experiments::SrparIdentification id = experiments::identify_srpar(rc, o);
  const experiments::DriveIdentificationRecord& r = id.record;
  const identification::DriveResponseFit& d = id.drive;
  if (args.json) {
    JsonWriter j;
    j.begin().key("identify").value(std::string("srpar"));
    j.key("limits_bound").value(r.limits_bound).key("limits").value(r.limits);
    j.key("deflection_share").value(r.deflection_share);
    j.key("platform_moved").value(r.platform_moved);
    j.key("peak_current_a").value(r.peak_current).key("current_limit_a").value(r.current_limit);
    j.key("i2t").value(r.i2t_peak);
    if (!r.velocity_response.empty()) {
      j.key("drive").object();
      estimate_json(j, "gain", d.gain);
      estimate_json(j, "delay_s", d.delay);
      estimate_json(j, "natural_frequency_hz", d.natural_frequency);
      estimate_json(j, "damping", d.damping);
      estimate_json(j, "bandwidth_hz", d.bandwidth);
      estimate_json(j, "equivalent_delay_s", d.equivalent_delay);
      j.key("equivalent_delay_samples").value(id.equivalent_delay_samples);
      j.key("transport_samples").value(r.transport_samples);
      j.key("drive_delay_samples").value(static_cast<long long>(id.drive_delay_samples));
      j.key("fit_rms_relative_error").value(d.rms_relative_error);
      j.end_object();
      j.key("motor_load").object();
      estimate_json(j, "spring_stiffness_n_m", id.spring_stiffness);
      estimate_json(j, "inertia_kg_m2", id.load.inertia);
      estimate_json(j, "damping_n_m_s_rad", id.load.damping);
      j.end_object();
      j.key("noise").object();
      j.key("spring_force_n").value(r.force_noise);
      j.key("motor_velocity_rad_s").value(r.motor_velocity_noise);
      j.key("current_a").value(r.current_noise).end_object();
    }
    j.end();
    std::printf("%s\n", j.str().c_str());
  } else {
    std::printf(
        "  small signal: peak current %.2f A of %.1f (bound %.0f %%), I2t %.3f (bound %.2f)%s\n",
        r.peak_current, r.current_limit, 100.0 * o.current_share, r.i2t_peak, o.i2t_limit,
        r.limits_bound ? "" : ": no limit bound");
  }
  if (r.platform_moved && !r.velocity_response.empty()) {
    std::fprintf(stderr,
                 "seactl: identification refused: the platform moved: the spring's deflection "
                 "is %.1f %% of the nut's travel below 12 Hz, where a locked platform gives "
                 "100 %% (within %.0f %%); the motor then sees the spring in series with the "
                 "ankle, not the spring. Lock the foot plate (on the virtual EPOS: its run file's "
                 "sim.mode_switching in the fixed mode); nothing written\n",
                 100.0 * r.deflection_share, 100.0 * r.kLockTolerance);
    return kExitBadInput;
  }
  if (r.limits_bound || r.velocity_response.empty()) {
    std::fprintf(
        stderr,
        "seactl: identification refused: %s (a response measured while a limit binds is "
        "not the plant's; lower --rms); nothing written\n",
        r.limits.empty() ? "the run stopped before the excitation ended" : r.limits.c_str());
    return kExitBadInput;
  }
  if (!args.json) {
    const double ts = rc.sample_time();
    std::printf(
        "  drive (w_m / u):  gain %.4f +- %.4f, bandwidth %.1f +- %.1f Hz, equivalent delay "
        "%.3f +- %.3f ms (%.2f samples: %.0f transport + %d the drive's, rounded)\n",
        d.gain.value, d.gain.ci95, d.bandwidth.value, d.bandwidth.ci95,
        1e3 * d.equivalent_delay.value, 1e3 * d.equivalent_delay.ci95,
        d.equivalent_delay.value / ts, r.transport_samples, id.drive_delay_samples);
    std::printf(
        "                    tau %.3f ms, f_n %.1f Hz, zeta %.3f; fit %.1f %% rms (%.1f %% "
        "worst line)\n",
        1e3 * d.delay.value, d.natural_frequency.value, d.damping.value,
        100.0 * d.rms_relative_error, 100.0 * d.max_relative_error);
    std::printf(
        "  motor load:       K_s %.0f +- %.0f N/m (the run's platform: %.0f), J %.4g +- "
        "%.2g kg m^2, c %.4g +- %.2g N m s/rad at the motor\n",
        id.spring_stiffness.value, id.spring_stiffness.ci95, id.nominal_spring_stiffness,
        id.load.inertia.value, id.load.inertia.ci95, id.load.damping.value, id.load.damping.ci95);
    std::printf(
        "  noise at rest:    spring force %.3f N rms, drive velocity %.3g rad/s rms, "
        "current %.3g A rms\n",
        r.force_noise, r.motor_velocity_noise, r.current_noise);
  }
  return write_output_file(args.out, experiments::identification_yaml(id, rc, o), args.json,
                           rc.input_files, kIdentificationKind);
}

}  // namespace seactl::apps
