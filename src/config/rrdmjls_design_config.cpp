#include "seactl/config/rrdmjls_design_config.h"

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "seactl/config/number_text.h"
#include "seactl/config/patient.h"
#include "seactl/config/srpar_platform.h"
#include "seactl/control/rrdmjls_gain_table.h"

namespace seactl::config {
namespace {

// The design's numbers are weights and model entries of a recursion in double precision (16
// digits), each bounded on both sides. Model entries (F, B, H, E_F, E_B of an explicit design,
// H of Eq. 33): |x| <= 1e12, which keeps 4 digits of unit-size entries next to it.
const Range kEntry = Range::closed(-1e12, 1e12, "-, a model entry of magnitude at most 1e12");
// Weights (Q, R) and the terminal P(N): positive and at most 1e12, as the rig design's.
const Range kWeight = Range::positive_up_to(1e12, "-, a weight of at most 1e12");
// mu and lambda (Eq. 44; the paper's: 1e7, 1e17): lambda must exceed mu ||H^T H||. At most
// 1e30, 1e18 times the largest weight, beyond which no digit of the weights is left next to it.
const Range kPenalty = Range{1e-12, 1e30, true, true, "-, a penalty in [1e-12, 1e30]"};

Eigen::MatrixXd matrix_any(const Node& n, std::string_view key, Eigen::Index rows,
                           Eigen::Index cols) {
  return n.matrix(key, rows, cols, kEntry);
}

/// Reads a matrix whose shape is given by the YAML itself (a list of equal-length rows).
Eigen::MatrixXd matrix_free(const Node& n, std::string_view key) {
  const Node m = n.at(key);
  m.expect_sequence();
  if (m.size() == 0) m.fail_expected("a non-empty matrix");
  const Node row0 = m[0];
  row0.expect_sequence();
  return matrix_any(n, key, static_cast<Eigen::Index>(m.size()),
                    static_cast<Eigen::Index>(row0.size()));
}

RrDmjlsMode explicit_mode(const Node& md) {
  md.expect_keys({"name", "f", "b", "h", "e_f", "e_b", "q", "r", "p_terminal"});
  RrDmjlsMode m;
  m.f = matrix_free(md, "f");
  const Eigen::Index n = m.f.rows();
  if (m.f.cols() != n) md.at("f").fail_expected("a square matrix");
  m.b = matrix_free(md, "b");
  if (m.b.rows() != n) md.at("b").fail_expected("a matrix with " + std::to_string(n) + " rows");
  m.h = matrix_free(md, "h");
  if (m.h.rows() != n) md.at("h").fail_expected("a matrix with " + std::to_string(n) + " rows");
  m.e_f = matrix_free(md, "e_f");
  if (m.e_f.cols() != n) {
    md.at("e_f").fail_expected("a matrix with " + std::to_string(n) + " columns");
  }
  m.e_b = matrix_any(md, "e_b", m.e_f.rows(), m.b.cols());
  m.q = matrix_any(md, "q", n, n);
  m.r = matrix_any(md, "r", m.b.cols(), m.b.cols());
  m.p_terminal = matrix_any(md, "p_terminal", n, n);
  return m;
}

void hash_physics(InputsHash& hash, const SrparPlatform& p, const Patient& patient) {
  for (double v :
       {p.sample_time, p.pulley_ratio, p.screw_lead, p.jacobian, p.nut_mass, p.nut_damping,
        p.pulley_inertia, p.pulley_damping, p.motor_inertia, p.motor_damping, p.torque_constant,
        p.spring_stiffness, p.platform_inertia, p.platform_damping}) {
    hash.add(v);
  }
  for (const AnkleImpedance& a : patient.modes) {
    hash.add(a.inertia);
    hash.add(a.damping);
    hash.add(a.stiffness);
  }
  hash.add(Eigen::MatrixXd(patient.transition_matrix));
}

std::uint64_t physics_hash(const SrparPlatform& p, const Patient& patient) {
  InputsHash h;
  hash_physics(h, p, patient);
  return h.value();
}

/// The platform and patient a design is made for. `seactl design` reads the files the design
/// names; at run time the run's own platform and patient are given, and the files the design
/// names are read all the same: they must be a valid platform and patient file (every key and
/// range checked) describing the same physics as the run's, or the design file is refused
/// naming the entry. (Otherwise anything there would be accepted at run time, and a design
/// that names another rig or patient would pass until its gain table's inputs_hash is checked.)
struct DesignPlant {
  SrparPlatform platform;
  Patient patient;
};
DesignPlant design_plant(const Node& root, RrDmjlsDesign& d, const SrparPlatform* platform,
                         const Patient* patient, const SrparIdentificationFile* identification,
                         const std::filesystem::path* patient_file) {
  d.platform_file = root.path("platform");
  d.patient_file = root.path("patient");
  d.design_file_patient = d.patient_file;
  if (patient_file) {
    // The design file's own patient is read and checked all the same (a valid patient file).
    (void)load_patient(d.patient_file, load_srpar_platform(d.platform_file).sample_time);
    d.patient_file = *patient_file;
    d.patient_given = true;
  }
  DesignPlant own{load_srpar_platform(d.platform_file), {}};
  if (identification) {
    own.platform = identified_platform(own.platform, *identification, d.platform_file.string());
  }
  own.patient = load_patient(d.patient_file, own.platform.sample_time).patient;
  d.patient_name = own.patient.name;
  if (!platform && !patient) return own;
  DesignPlant run{platform ? *platform : own.platform, patient ? *patient : own.patient};
  const std::uint64_t want = physics_hash(run.platform, run.patient);
  if (physics_hash(own.platform, run.patient) != want) {
    root.at("platform")
        .fail("names " + d.platform_file.string() + " ('" + own.platform.name +
              "'), whose physics differ from the run's platform ('" + run.platform.name +
              "'): expected the platform the run uses (the design's gains are for its platform)");
  }
  if (physics_hash(run.platform, own.patient) != want) {
    if (d.patient_given) {
      // Only a run's own patient file is given at run time: it is that file.
      root.at("patient").fail("the patient " + d.patient_file.string() +
                              " has other modes or transition matrix than the run's ('" +
                              run.patient.name + "'): expected the patient the run uses");
    }
    root.at("patient").fail(
        "names " + d.patient_file.string() + " ('" + own.patient.name +
        "'), whose modes or transition matrix differ from the run's patient ('" + run.patient.name +
        "'): expected the patient the run uses (the design's gains are for its modes), or gains "
        "designed for the run's patient file (seactl design rrdmjls --config DESIGN.yaml "
        "--patient PATIENT.yaml)");
  }
  return run;
}

/// plant: srpar_rig. The design model of SrparRigRegulatorModel with its uncertainty rows from
/// the parameter ranges, and the steady-state Kalman filter's model and noises.
void load_rig_design(const Node& root, RrDmjlsDesign& d, const SrparPlatform& plat,
                     const Patient& patient) {
  InputsHash hash;
  hash.add(std::string("srpar_rig"));
  hash_physics(hash, plat, patient);
  const Node dl = root.at("delay");
  dl.expect_keys({"transport", "drive"});
  d.rig.transport_delay = static_cast<int>(dl.integer("transport", 0, 4));
  d.rig.drive_delay = static_cast<int>(dl.integer("drive", 0, RrDmjlsRigRows::kMaxDelay));
  // The drive the design file's delay stands for, as `seactl identify` measures a drive: the
  // target of a drive compensation (used only with an identification).
  std::optional<DriveLagModel> compensation_target;
  if (root.has("drive_compensation")) {
    const Node dc = root.at("drive_compensation");
    dc.expect_keys({"target"});
    const Node tg = dc.at("target");
    tg.expect_keys({"natural_frequency", "damping"});
    compensation_target =
        DriveLagModel{1.0, tg.number("natural_frequency", Range{1.0, 1e4, true, true, "Hz"}),
                      tg.number("damping", Range{0.05, 10.0, true, true, ""})};
  }
  if (d.identified) {
    d.identified->file_transport_delay = d.rig.transport_delay;
    d.identified->file_drive_delay = d.rig.drive_delay;
    // The drive as measured: its fitted lag (w_n, zeta) after a pure delay D, D the fitted
    // tau held as the design holds a command (drive_delay_split: D + 1/2 samples), at least
    // the transport. The lag then carries the rest of the drive's delay.
    const SrparIdentificationFile& f = d.identified->file;
    d.rig.drive = SrparDriveLag{f.drive.natural_frequency, f.drive.damping};
    d.rig.transport_delay = f.transport_samples;
    d.rig.drive_delay = drive_delay_split(f.drive.delay / f.sample_time, f.transport_samples);
    hash.add(std::string("identified"));
    hash.add(f.content_hash);
    hash.add(f.drive.natural_frequency);
    hash.add(f.drive.damping);
    if (compensation_target) {
      // A drive slower than the one the design file stands for is made to answer as that one
      // (DriveLagCompensator), and the design is made for it: a design for the slow lag itself
      // must back its feedback off (issue 21: the velocity loop x 0.3 tracked 2.09 N so, 1.04 N
      // with the shipped gains through the compensator).
      const DriveLagModel& target = *compensation_target;
      hash.add(std::string("drive_compensation"));
      hash.add(target.natural_frequency);
      hash.add(target.damping);
      const DriveCompensation c{{f.drive.gain, f.drive.natural_frequency, f.drive.damping}, target};
      const double excess = (c.measured.lag_delay() - target.lag_delay()) / f.sample_time;
      if (excess > kCompensatedLagExcess) {
        try {
          (void)DriveLagCompensator(c.measured, c.target, f.sample_time);
        } catch (const std::invalid_argument& e) {
          root.at("drive_compensation")
              .at("target")
              .fail(std::string("cannot be reached from the drive the identification ") +
                    f.file.string() + " measured: " + e.what());
        }
        d.rig.compensation = c;
        d.rig.drive = SrparDriveLag{target.natural_frequency, target.damping};
      }
    }
  }
  if (d.rig.delay() < 1) dl.fail_expected("a total delay of at least one sample");
  if (d.rig.delay() > RrDmjlsRigRows::kMaxDelay) {
    (d.identified ? dl : dl.at("drive"))
        .fail_expected("a total delay of at most " + std::to_string(RrDmjlsRigRows::kMaxDelay) +
                       " samples (the gain table's longest command history)" +
                       (d.identified ? "; the identification " + d.identified->file.file.string() +
                                           " measured " + std::to_string(d.rig.delay())
                                     : std::string()));
  }
  hash.add(static_cast<double>(d.rig.transport_delay));
  hash.add(static_cast<double>(d.rig.drive_delay));
  const Node rg = root.at("parameter_ranges");
  rg.expect_keys({"spring_stiffness", "load_inertia", "load_damping", "drive_gain"});
  const Range half{0.0, 0.9, true, true, "relative half-range"};
  d.rig.ranges.spring_stiffness = rg.number("spring_stiffness", half);
  d.rig.ranges.load_inertia = rg.number("load_inertia", half);
  d.rig.ranges.load_damping = rg.number("load_damping", half);
  d.rig.ranges.drive_gain = rg.number("drive_gain", half);
  if (d.identified) {
    // From the identification's intervals, not by hand: K_s's relative 95 % half-width; the
    // drive's gain range covers its measured lines against the design's model of the drive.
    RrDmjlsDesign::Identified& idf = *d.identified;
    idf.file_spring_range = d.rig.ranges.spring_stiffness;
    idf.file_drive_gain_range = d.rig.ranges.drive_gain;
    d.rig.ranges.spring_stiffness =
        idf.file.spring_stiffness.ci95 / idf.file.spring_stiffness.value;
    const double drive =
        identified_drive_gain_range(idf.file, d.rig.delay(), d.rig.drive, d.rig.compensation);
    idf.drive_model_error = drive - idf.file.drive_gain.ci95;
    if (!(drive <= half.max)) {
      rg.at("drive_gain")
          .fail("is taken from the identification " + idf.file.file.string() +
                ", whose drive departs from the design's model of it (its lag after " +
                std::to_string(d.rig.delay()) + " samples of delay) by " + short_text(drive) +
                " (relative) up to " + short_text(kIdentifiedDriveBandHz) +
                " Hz: expected at most " + short_text(half.max) +
                " (the design's model cannot hold this drive; retune its velocity loop)");
    }
    d.rig.ranges.drive_gain = drive;
  }
  for (double v : {d.rig.ranges.spring_stiffness, d.rig.ranges.load_inertia,
                   d.rig.ranges.load_damping, d.rig.ranges.drive_gain}) {
    hash.add(v);
  }
  const Node wts = root.at("weights");
  wts.expect_keys({"load_rate", "force_error", "integral", "command"});
  const Range weight{0.0, 1e12, true, true, ""};
  const double q_s = wts.number("load_rate", weight);
  const double q_f = wts.number("force_error", weight);
  const double q_i = wts.number("integral", Range{0.0, 1e12, false, true, ""});
  const double r = wts.number("command", Range{1e-12, 1e12, true, true, ""});
  for (double v : {q_s, q_f, q_i, r}) hash.add(v);
  const Node est = root.at("estimator");
  est.expect_keys({"model", "force_noise", "encoder_noise", "disturbance_step", "velocity_noise"});
  // The filter's model: one mode's load for every gain row (a detector's late decision then
  // costs the force law nothing), or each row its own mode's (per_mode).
  const std::string model = est.choice("model", {"per_mode", "fixed", "resistive", "passive"});
  hash.add(model);
  double sf = est.number("force_noise", Range{1e-6, 1e3, true, true, "N rms"});
  if (d.identified) {
    // The filter must not trust the potentiometer more than it was measured to deserve.
    d.identified->file_force_noise = sf;
    sf = std::max(sf, d.identified->file.force_noise);
    d.identified->force_noise = sf;
  }
  const double se = est.number("encoder_noise", Range{1e-9, 1.0, true, true, "rad rms"});
  const double sd = est.number("disturbance_step", Range{1e-9, 1e3, true, true, "N m rms"});
  const double sv = est.number("velocity_noise", Range{1e-9, 1e3, true, true, "rad/s rms"});
  for (double v : {sf, se, sd, sv}) hash.add(v);
  const double p_n = root.number("terminal_p", kWeight);
  hash.add(p_n);
  const SrparRigModelSpec spec{d.rig.delay(), d.rig.drive};
  const auto n = static_cast<Eigen::Index>(3 + spec.delay_samples + spec.drive_states());
  d.rig.velocity_source_gain = plat.spring_stiffness / plat.motor_to_nut();
  d.rig.measurement_noise = Eigen::Vector2d(sf * sf, se * se).asDiagonal();
  for (OperationMode mode : kAllOperationModes) {
    const AnkleImpedance& ankle = patient.mode(mode);
    const SrparRigRegulatorModel reg = srpar_rig_regulator_model(plat, ankle, spec);
    const SrparRigUncertainty unc = srpar_rig_uncertainty(plat, ankle, spec, d.rig.ranges);
    RrDmjlsMode m;
    m.f = reg.f_closed;
    m.b = reg.b;
    m.h = unc.h;
    m.e_f = unc.e_f;
    m.e_b = unc.e_b;
    Eigen::VectorXd q = Eigen::VectorXd::Constant(n, 1e-9);  // keeps Q > 0 (Eq. 43 inverts it)
    q(0) += q_s;
    q(1) += q_f;
    q(2) += q_i;
    m.q = q.asDiagonal();
    m.r = Eigen::MatrixXd::Constant(1, 1, r);
    m.p_terminal = p_n * Eigen::MatrixXd::Identity(n, n);
    d.problem.modes.push_back(std::move(m));
    d.mode_names.emplace_back(mode_name(mode));
    d.rig.u_s.push_back(reg.u_s);
    const AnkleImpedance& filter_ankle =
        model == "per_mode" ? ankle : patient.mode(*mode_from_name(model));
    d.rig.estimator.push_back(srpar_rig_estimator_model(plat, filter_ankle, d.rig.drive));
  }
  // W: the disturbance d walks by sd per sample; the drive's velocity error sv enters as the
  // input does.
  d.rig.process_noise.setZero();
  d.rig.process_noise(3, 3) = sd * sd;
  d.problem.transition = patient.transition_matrix;
  d.inputs_hash = hash.value();
  d.rig.process_noise_velocity = sv * sv;
}

}  // namespace

RrDmjlsDesign load_rrdmjls_design(const std::filesystem::path& file, const SrparPlatform* platform,
                                  const Patient* patient,
                                  const SrparIdentificationFile* identification,
                                  const std::filesystem::path* patient_file) {
  const Node root = Node::load_file(file);
  RrDmjlsDesign d;
  d.file = file;
  d.input_files = {file};
  d.plant =
      root.choice<RrDmjlsDesign::Plant>("plant", {{"srpar", RrDmjlsDesign::Plant::kSrpar},
                                                  {"srpar_rig", RrDmjlsDesign::Plant::kSrparRig},
                                                  {"explicit", RrDmjlsDesign::Plant::kExplicit}});
  RrDmjlsProblem& pr = d.problem;
  if (d.plant == RrDmjlsDesign::Plant::kSrparRig) {
    root.expect_keys({"plant", "platform", "patient", "delay", "parameter_ranges", "weights",
                      "estimator", "mu", "lambda", "terminal_p", "tolerance", "max_iterations",
                      "drive_compensation"});
    const DesignPlant plant =
        design_plant(root, d, platform, patient, identification, patient_file);
    d.input_files.insert(d.input_files.end(),
                         {d.platform_file, d.patient_file, plant.platform.urdf_file});
    if (d.patient_given) d.input_files.push_back(d.design_file_patient);
    if (identification) {
      d.identified = RrDmjlsDesign::Identified{};
      d.identified->file = *identification;
      d.input_files.push_back(identification->file);
    }
    load_rig_design(root, d, plant.platform, plant.patient);
  } else if (d.plant == RrDmjlsDesign::Plant::kSrpar) {
    root.expect_keys({"plant", "platform", "patient", "design_model", "mu", "lambda", "terminal_p",
                      "tolerance", "max_iterations", "weights", "uncertainty"});
    if (identification) {
      root.at("plant").fail_expected(
          "srpar_rig for a design from an identification (the rig design's model has the "
          "delay and the ranges an identification measures)");
    }
    if (patient_file) {
      root.at("plant").fail_expected(
          "srpar_rig for a design for another patient than the design file's (the gain table "
          "of the rig design names the patient it is for)");
    }
    const DesignPlant plant = design_plant(root, d, platform, patient, nullptr, nullptr);
    d.input_files.insert(d.input_files.end(),
                         {d.platform_file, d.patient_file, plant.platform.urdf_file});
    const SrparPlatform& own_platform = plant.platform;
    const Patient& own_patient = plant.patient;
    const Node dm = root.at("design_model");
    dm.expect_keys({"reading", "discretization"});
    d.reading = dm.choice<SrparDesignReading>(
        "reading", {{"velocity_source", SrparDesignReading::kVelocitySource},
                    {"paper_eq27", SrparDesignReading::kPaperEq27}});
    d.discretization = dm.choice<SrparDiscretization>(
        "discretization", {{"exact_zoh_joint", SrparDiscretization::kExactZohJoint},
                           {"omega_series_printed", SrparDiscretization::kOmegaSeriesPrinted}});
    InputsHash hash;
    hash.add(std::string("srpar"));
    hash_physics(hash, own_platform, own_patient);
    hash.add(dm.string("reading"));
    hash.add(dm.string("discretization"));
    const double p_n = root.number("terminal_p", kWeight);
    hash.add(p_n);
    const Node wts = root.at("weights");
    wts.expect_keys({"q", "r"});
    const std::vector<double> q = wts.numbers("q", 5, kWeight);
    const double r = wts.number("r", kWeight);
    const Node unc = root.at("uncertainty");
    unc.expect_keys({"fixed", "resistive", "passive"});
    for (OperationMode mode : kAllOperationModes) {
      const Node u = unc.at(mode_name(mode));
      u.expect_keys({"h", "e_f", "e_b"});
      const SrparDiscreteModel dmod =
          srpar_discrete_model(srpar_design_model(own_platform, own_patient.mode(mode), d.reading),
                               own_platform.sample_time, d.discretization);
      RrDmjlsMode m;
      m.f = dmod.f;
      m.b = dmod.b;
      // H of Eq. 33 has four entries for five states: the integral state's is 0 (README, 'Models,
      // and what was decided where the papers are garbled').
      const std::vector<double> h = u.numbers("h", 5, kEntry);
      m.h = Eigen::Map<const Eigen::VectorXd>(h.data(), 5);
      m.e_f = matrix_free(u, "e_f");
      if (m.e_f.cols() != 5) u.at("e_f").fail_expected("rows of 5 numbers (one per state)");
      m.e_b = matrix_any(u, "e_b", m.e_f.rows(), 1);
      m.q = Eigen::Map<const Eigen::VectorXd>(q.data(), 5).asDiagonal();
      m.r = Eigen::MatrixXd::Constant(1, 1, r);
      m.p_terminal = p_n * Eigen::MatrixXd::Identity(5, 5);
      for (const Eigen::MatrixXd* x : {&m.h, &m.e_f, &m.e_b, &m.q, &m.r}) hash.add(*x);
      pr.modes.push_back(std::move(m));
      d.mode_names.emplace_back(mode_name(mode));
    }
    pr.transition = own_patient.transition_matrix;
    d.inputs_hash = hash.value();
  } else {
    if (identification) {
      root.at("plant").fail_expected(
          "srpar_rig for a design from an identification (an explicit MJLS has no rig to "
          "identify)");
    }
    root.expect_keys(
        {"plant", "transition_matrix", "modes", "mu", "lambda", "tolerance", "max_iterations"});
    const Node modes = root.at("modes");
    modes.expect_sequence();
    for (std::size_t i = 0; i < modes.size(); ++i) {
      pr.modes.push_back(explicit_mode(modes[i]));
      d.mode_names.push_back(modes[i].string("name"));
    }
    const auto s = static_cast<Eigen::Index>(pr.modes.size());
    pr.transition = root.matrix("transition_matrix", s, s, Range::closed(0, 1, "probability"));
    validate_transition_matrix(root.at("transition_matrix"), pr.transition);
    InputsHash hash;
    hash.add(std::string("explicit"));
    for (const RrDmjlsMode& m : pr.modes) {
      for (const Eigen::MatrixXd* x :
           {&m.f, &m.b, &m.h, &m.e_f, &m.e_b, &m.q, &m.r, &m.p_terminal}) {
        hash.add(*x);
      }
    }
    hash.add(pr.transition);
    d.inputs_hash = hash.value();
  }
  pr.mu = root.number("mu", kPenalty);
  pr.lambda = root.number("lambda", kPenalty);
  pr.tolerance = root.number("tolerance", Range{0.0, 1.0, false, false, "relative"});
  pr.max_iterations = static_cast<int>(root.integer("max_iterations", 1, 100000000));
  const std::string problem = validate_rrdmjls(pr);
  if (!problem.empty()) root.fail("the design is not well posed: " + problem);
  InputsHash tail;
  tail.add(std::to_string(d.inputs_hash));
  tail.add(pr.mu);
  tail.add(pr.lambda);
  d.inputs_hash = tail.value();
  return d;
}

double identified_drive_gain_range(const SrparIdentificationFile& id, int delay_samples,
                                   const std::optional<SrparDriveLag>& lag,
                                   const std::optional<DriveCompensation>& compensation,
                                   double band_hz) {
  std::optional<DriveLagCompensator> c;
  if (compensation) c.emplace(compensation->measured, compensation->target, id.sample_time);
  // The design's model as the identification measures a drive (jw Theta / U of a held
  // command): D samples of delay and the hold's half sample, then the lag if there is one.
  double worst = 0.0;
  const double delay = (delay_samples + 0.5) * id.sample_time;
  for (const SrparIdentificationFile::Line& l : id.velocity_lines) {
    if (l.frequency > band_hz) break;
    const double w = 2.0 * std::numbers::pi * l.frequency;
    std::complex<double> model = std::polar(1.0, -w * delay);
    if (lag) {
      const double wn = 2.0 * std::numbers::pi * lag->natural_frequency;
      model *= wn * wn / std::complex<double>(wn * wn - w * w, 2.0 * lag->damping * wn * w);
    }
    const std::complex<double> g = c ? l.response * c->frequency_response(l.frequency) : l.response;
    worst = std::max(worst, std::abs(g / model - 1.0));
  }
  return worst + id.drive_gain.ci95;
}

void InputsHash::bytes(const char* p, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    h_ ^= static_cast<unsigned char>(p[i]);
    h_ *= 1099511628211ULL;
  }
}

void InputsHash::add(double v) {
  char buf[40];
  const int len = std::snprintf(buf, sizeof buf, "%.17g;", v);
  bytes(buf, static_cast<std::size_t>(len));
}

void InputsHash::add(const std::string& word) {
  bytes(word.data(), word.size());
  bytes(";", 1);
}

void InputsHash::add(const Eigen::MatrixXd& m) {
  add(static_cast<double>(m.rows()));
  add(static_cast<double>(m.cols()));
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) add(m(i, j));
  }
}

std::string hash_string(std::uint64_t h) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return buf;
}

SrparPlatform design_platform(const RrDmjlsDesign& d) {
  const SrparPlatform p = load_srpar_platform(d.platform_file);
  return d.identified ? identified_platform(p, d.identified->file) : p;
}

}  // namespace seactl::config
