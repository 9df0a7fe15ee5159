#include "seactl/config/rrdmjls_gain_table_file.h"

#include <Eigen/Eigenvalues>
#include <cstdio>
#include <sstream>
#include <utility>
#include <vector>

#include "seactl/config/config_node.h"
#include "seactl/config/number_text.h"

namespace seactl::config {
namespace {

std::vector<double> compensation_row(const DriveCompensation& c) {
  return {c.measured.gain, c.measured.natural_frequency, c.measured.damping,
          c.target.gain,   c.target.natural_frequency,   c.target.damping};
}

/// The digest of what the runtime takes from a gain table: every number and word it reads, in
/// file order, bound to its key. Any edit, a swapped row or a changed reading changes it.
std::string content_hash(const std::string& inputs_hash, const std::string& reading,
                         const std::vector<std::pair<std::string, std::vector<double>>>& rows,
                         bool converged, double reduced_radius) {
  InputsHash h;
  h.add(std::string("rrdmjls_gain_table"));
  h.add(inputs_hash);
  h.add(reading);
  for (const auto& [name, row] : rows) {
    h.add(name);
    for (double v : row) h.add(v);
  }
  h.add(std::string(converged ? "converged" : "not converged"));
  h.add(reduced_radius);
  return hash_string(h.value());
}

const char* reading_word(SrparDesignReading r) {
  return r == SrparDesignReading::kVelocitySource ? "velocity_source" : "paper_eq27";
}

/// The convergence and mean-square stability blocks both table kinds end with.
void write_convergence(std::ostream& os, const RrDmjlsDesign& d, const RrDmjlsSolution& sol,
                       const MjlsStabilityReport& st) {
  os << "convergence:\n"
     << "  converged: " << (sol.converged ? "true" : "false") << "\n"
     << "  iterations: " << sol.iterations << "\n"
     << "  final_relative_change: " << exact_text(sol.final_change) << "\n"
     << "  tolerance: " << exact_text(d.problem.tolerance) << "\n";
  os << "mean_square_stability:\n"
     << "  reduced_radius: " << exact_text(st.reduced_radius) << "\n"
     << "  full_radius: " << exact_text(st.full_radius) << "\n"
     << "  removed_states: " << st.removed_states << "\n";
}

/// The radii of a table's mean_square_stability block.
struct Radii {
  double reduced = 0.0;
  double delayed = 0.0;  ///< the rig table's only
};

/// Refuses a table that did not converge or is not mean-square stable (a --force table), and
/// checks every bookkeeping field of its convergence and mean_square_stability blocks strictly
/// (its keys, each once; each number in the range the design can write). `states` is the
/// length of a gain row.
///
/// Only `converged`, `reduced_radius` and (rig) `delayed_radius` are under the content digest:
/// the digest of the committed tables (config/srpar/gains_rrdmjls*.yaml) was defined over what
/// the runtime uses, and content_hash is one FNV-1a stream, so adding iterations,
/// final_relative_change, tolerance, full_radius or removed_states to it would change the
/// digest of every table already written (each would have to be designed again). They are
/// checked here instead, and the runtime takes nothing from them.
Radii checked_bookkeeping(const Node& root, std::size_t states, bool rig) {
  const Node conv = root.at("convergence");
  conv.expect_keys({"converged", "iterations", "final_relative_change", "tolerance"});
  if (!conv.boolean("converged")) conv.at("converged").fail_expected("a converged design");
  // The design's own ranges: max_iterations in [1, 1e8], tolerance in (0, 1); converged means
  // the last relative change of P was below the tolerance.
  conv.integer("iterations", 1, 100000000);
  const double tolerance = conv.number("tolerance", Range{0.0, 1.0, false, false, "relative"});
  conv.number("final_relative_change",
              Range{0.0, tolerance, true, false, "relative, below the tolerance (converged)"});
  const Node mss = root.at("mean_square_stability");
  if (rig) {
    mss.expect_keys({"reduced_radius", "full_radius", "removed_states", "delayed_radius"});
  } else {
    mss.expect_keys({"reduced_radius", "full_radius", "removed_states"});
  }
  Radii r;
  r.reduced = mss.number("reduced_radius", Range::closed(0.0, 1e3, "-"));
  if (!(r.reduced < 1.0)) {
    mss.at("reduced_radius")
        .fail_expected("a mean-square stable design (reduced radius < 1); it was forced");
  }
  // The states removed are common uncontrollable invariants; at least one state remains.
  const long long removed = mss.integer("removed_states", 0, static_cast<long long>(states) - 1);
  // The full closed loop contains the reduced one, so its radius is at least the reduced
  // radius; it is the reduced radius when nothing was removed, and the removed invariants
  // (the integrators of the plant) put it at 1 at most.
  constexpr double kRounding = 1e-9;
  const double full_hi = removed == 0 ? r.reduced + kRounding : 1.0 + kRounding;
  mss.number("full_radius",
             Range::closed(r.reduced - kRounding, full_hi,
                           removed == 0 ? "-, the reduced radius (no state removed)"
                                        : "-, from the reduced radius to 1 (removed invariants)"));
  if (rig) {
    r.delayed = mss.number("delayed_radius", Range::closed(0.0, 1e3, "-"));
    if (!(r.delayed < 1.0)) {
      mss.at("delayed_radius")
          .fail_expected("a design mean-square stable with one more sample of delay (< 1)");
    }
  }
  return r;
}

/// Last of every load: the file is what the design wrote, untouched.
void check_digest(const Node& root, const std::string& digest) {
  if (root.string("content_hash") != digest) {
    root.at("content_hash")
        .fail(
            "the table was edited after `seactl design rrdmjls` wrote it (its content digest "
            "is " +
            digest + "): run the design again rather than editing gains");
  }
}

}  // namespace

std::string rrdmjls_gain_table_yaml(const RrDmjlsDesign& d, const RrDmjlsSolution& sol,
                                    const MjlsStabilityReport& st) {
  std::ostringstream os;
  os << "# RR-DMJLS gain table, written by `seactl design rrdmjls` from "
     << d.file.filename().string() << ".\n"
     << "# Do not edit: the runtime recomputes the hash of its own design inputs and the digest\n"
     << "# of this file's content, and refuses a table that matches neither.\n"
     << "# Rows: u = K x, x = [x_1, F_s, phi_m, phi_l, x_int].\n";
  std::vector<std::pair<std::string, std::vector<double>>> rows;
  for (std::size_t i = 0; i < d.mode_names.size(); ++i) {
    std::vector<double> row;
    for (Eigen::Index j = 0; j < sol.k[i].cols(); ++j) row.push_back(sol.k[i](0, j));
    rows.emplace_back(d.mode_names[i], row);
  }
  os << "kind: rrdmjls_gain_table\n";
  os << "content_hash: \""
     << content_hash(hash_string(d.inputs_hash), reading_word(d.reading), rows, sol.converged,
                     st.reduced_radius)
     << "\"\n";
  os << "inputs_hash: \"" << hash_string(d.inputs_hash) << "\"\n";
  os << "reading: " << reading_word(d.reading)
     << "   # x_1 = " << (d.reading == SrparDesignReading::kVelocitySource ? "-K_s J w_l" : "dF_s")
     << "\n";
  os << "gains:\n";
  for (std::size_t i = 0; i < d.mode_names.size(); ++i) {
    os << "  " << d.mode_names[i] << ": [";
    for (Eigen::Index j = 0; j < sol.k[i].cols(); ++j) {
      os << (j ? ", " : "") << exact_text(sol.k[i](0, j));
    }
    os << "]\n";
  }
  write_convergence(os, d, sol, st);
  return os.str();
}

std::string rrdmjls_rig_gain_table_yaml(const RrDmjlsDesign& d, const RrDmjlsSolution& sol,
                                        const MjlsStabilityReport& st,
                                        const std::vector<Eigen::MatrixXd>& kalman_gains,
                                        double delayed_radius) {
  std::ostringstream os;
  os << "# RR-DMJLS gain table of the rig design, written by `seactl design rrdmjls` from "
     << d.file.filename().string() << ".\n"
     << "# Do not edit: the runtime recomputes the hash of its own design inputs and the digest\n"
     << "# of this file's content, and refuses a table that matches neither.\n"
     << "# Rows: u - u_r = K x, x = [s_l, F_s - F_d, x_int, z_1 .. z_D] (the velocity-source row\n"
     << "# -s_l/a included); per mode the Kalman filter x_e = [s_l, F_s, phi_l, d]:\n"
     << "# x+ = x- + L (y - C x-), x-' = A x+ + B u_{k-D}, y = [F_s, phi_m].\n";
  std::vector<std::pair<std::string, std::vector<double>>> rows;
  for (std::size_t i = 0; i < d.mode_names.size(); ++i) {
    const Eigen::RowVectorXd k = sol.k[i].row(0) + d.rig.u_s[i];
    const SrparRigEstimatorModel& e = d.rig.estimator[i];
    std::vector<double> row(k.data(), k.data() + k.size());
    rows.emplace_back(d.mode_names[i] + ".k", row);
    rows.emplace_back(d.mode_names[i] + ".a",
                      std::vector<double>(e.a.data(), e.a.data() + e.a.size()));
    rows.emplace_back(d.mode_names[i] + ".b",
                      std::vector<double>(e.b.data(), e.b.data() + e.b.size()));
    rows.emplace_back(d.mode_names[i] + ".c",
                      std::vector<double>(e.c.data(), e.c.data() + e.c.size()));
    const Eigen::MatrixXd& l = kalman_gains[i];
    rows.emplace_back(d.mode_names[i] + ".l", std::vector<double>(l.data(), l.data() + l.size()));
    if (d.rig.drive) {
      rows.emplace_back(d.mode_names[i] + ".a_v",
                        std::vector<double>(e.a_v.data(), e.a_v.data() + e.a_v.size()));
    }
  }
  if (d.rig.drive) {
    // Under the digest only where there is a lag: a table without one keeps its digest.
    const SrparRigEstimatorModel& e = d.rig.estimator.front();
    rows.emplace_back("drive_a", std::vector<double>(e.drive_a.data(), e.drive_a.data() + 4));
    rows.emplace_back("drive_b", std::vector<double>(e.drive_b.data(), e.drive_b.data() + 2));
  }
  if (d.rig.compensation) {
    // Under the digest only where there is one, as the lag.
    rows.emplace_back("drive_compensation", compensation_row(*d.rig.compensation));
  }
  rows.emplace_back("delay", std::vector<double>{static_cast<double>(d.rig.delay())});
  rows.emplace_back("velocity_source_gain", std::vector<double>{d.rig.velocity_source_gain});
  rows.emplace_back("delayed_radius", std::vector<double>{delayed_radius});
  os << "kind: rrdmjls_gain_table\n";
  os << "structure: rig\n";
  os << "content_hash: \""
     << content_hash(hash_string(d.inputs_hash), "rig", rows, sol.converged, st.reduced_radius)
     << "\"\n";
  os << "inputs_hash: \"" << hash_string(d.inputs_hash) << "\"\n";
  if (d.identified) {
    // Not under the content digest: the inputs hash binds the identification's content hash
    // already; this line is what the runtime's message names.
    os << "identification: {file: \"" << d.identified->file.file.filename().string()
       << "\", content_hash: \"" << d.identified->file.content_hash << "\"}\n";
  }
  if (d.patient_given) {
    // Not under the content digest either: the inputs hash binds the patient's physics; this
    // line tells the runtime to take the run's own patient in place of the design file's.
    os << "patient: {file: \"" << d.patient_file.filename().string() << "\", name: \""
       << d.patient_name << "\"}   # designed for this patient, not the design file's\n";
  }
  os << "delay: " << d.rig.delay() << "   # samples from command to plant\n";
  os << "velocity_source_gain: " << exact_text(d.rig.velocity_source_gain)
     << "   # a = K_s / (rho N_p) [N/rad]\n";
  for (const auto& [name, row] : rows) {
    if (name != "drive_a" && name != "drive_b") continue;
    if (name == "drive_a") {
      os << "drive:   # the drive's lag after the delay: v' = A v + B u_{k-D}, w_m = v_1 (f_n "
         << d.rig.drive->natural_frequency << " Hz, zeta " << d.rig.drive->damping << ")\n";
    }
    os << "  " << name.substr(6) << ": [";
    for (std::size_t j = 0; j < row.size(); ++j) os << (j ? ", " : "") << exact_text(row[j]);
    os << "]" << (name == "drive_a" ? "   # column-major 2x2" : "") << "\n";
  }
  if (d.rig.compensation) {
    const auto model = [&](const char* which, const DriveLagModel& m) {
      os << "  " << which << ": {gain: " << exact_text(m.gain)
         << ", natural_frequency: " << exact_text(m.natural_frequency)
         << ", damping: " << exact_text(m.damping) << "}\n";
    };
    os << "drive_compensation:   # the command through C(z) = G_target(z) / G_measured(z) "
          "(DriveLagCompensator), the drive's lag above being the target's\n";
    model("measured", d.rig.compensation->measured);
    model("target", d.rig.compensation->target);
  }
  os << "modes:\n";
  for (const auto& [name, row] : rows) {
    const auto dot = name.find('.');
    if (dot == std::string::npos) continue;
    const std::string mode = name.substr(0, dot);
    const std::string field = name.substr(dot + 1);
    if (field == "k") os << "  " << mode << ":\n";
    os << "    " << field << ": [";
    for (std::size_t j = 0; j < row.size(); ++j) os << (j ? ", " : "") << exact_text(row[j]);
    os << "]" << (field == "a" ? "   # column-major 4x4" : "")
       << (field == "c" || field == "l" || field == "a_v" ? "   # column-major" : "") << "\n";
  }
  write_convergence(os, d, sol, st);
  os << "  delayed_radius: " << exact_text(delayed_radius)
     << "   # with one more sample of delay than designed for\n";
  return os.str();
}

namespace {

RrDmjlsGainTable load_rig_table(const Node& root, const std::string& inputs_hash) {
  root.expect_keys({"kind", "structure", "content_hash", "inputs_hash", "identification", "patient",
                    "delay", "velocity_source_gain", "drive", "drive_compensation", "modes",
                    "convergence", "mean_square_stability"});
  RrDmjlsGainTable t;
  t.structure = RrDmjlsGainTable::Structure::kRig;
  t.inputs_hash = inputs_hash;
  RrDmjlsRigRows& rig = t.rig;
  rig.delay = static_cast<int>(root.integer("delay", 1, RrDmjlsRigRows::kMaxDelay));
  rig.velocity_source_gain =
      root.number("velocity_source_gain", Range{1e-3, 1e6, true, true, "N/rad"});
  const Range finite = Range::any("");
  std::vector<double> drive_a, drive_b;
  if (root.has("drive")) {
    const Node dr = root.at("drive");
    dr.expect_keys({"a", "b"});
    rig.drive_states = 2;
    drive_a = dr.numbers("a", 4, finite);
    drive_b = dr.numbers("b", 2, finite);
    rig.drive_a = Eigen::Map<const Eigen::Matrix2d>(drive_a.data());
    rig.drive_b = Eigen::Map<const Eigen::Vector2d>(drive_b.data());
    // The lag is the drive's closed velocity loop: stable, or the runtime's simulation of it
    // diverges.
    if (!(rig.drive_a.eigenvalues().cwiseAbs().maxCoeff() < 1.0)) {
      dr.at("a").fail_expected("a stable drive lag (eigenvalues inside the unit circle)");
    }
  }
  if (root.has("drive_compensation")) {
    const Node dc = root.at("drive_compensation");
    dc.expect_keys({"measured", "target"});
    if (rig.drive_states == 0) {
      dc.fail_expected("no drive compensation in a table without the drive's lag (drive:)");
    }
    const auto model = [&](const char* which) {
      const Node m = dc.at(which);
      m.expect_keys({"gain", "natural_frequency", "damping"});
      return DriveLagModel{m.number("gain", Range{1e-3, 1e3, true, true, ""}),
                           m.number("natural_frequency", Range{1e-3, 1e5, true, true, "Hz"}),
                           m.number("damping", Range{1e-3, 1e2, true, true, ""})};
    };
    // Whether the measured drive can be inverted at the run's sample time is the run's check
    // (run_config: the platform's sample time).
    rig.compensation = DriveCompensation{model("measured"), model("target")};
  }
  const auto n = static_cast<std::size_t>(3 + rig.delay + rig.drive_states);
  std::vector<std::pair<std::string, std::vector<double>>> rows;
  const Node modes = root.at("modes");
  modes.expect_keys({"fixed", "resistive", "passive"});
  for (OperationMode m : kAllOperationModes) {
    const Node md = modes.at(mode_name(m));
    if (rig.drive_states > 0) {
      md.expect_keys({"k", "a", "b", "c", "l", "a_v"});
    } else {
      md.expect_keys({"k", "a", "b", "c", "l"});
    }
    RrDmjlsRigRows::Mode& out = rig.modes[mode_index(m)];
    const std::string name(mode_name(m));
    const auto k = md.numbers("k", n, finite);
    if (k[2] == 0.0) md.at("k")[2].fail_expected("a non-zero integral gain (x_int, Eq. 46)");
    std::copy(k.begin(), k.end(), out.k.begin());
    const auto a = md.numbers("a", 16, finite);
    const auto b = md.numbers("b", 4, finite);
    const auto c = md.numbers("c", 8, finite);
    const auto l = md.numbers("l", 8, finite);
    out.a = Eigen::Map<const Eigen::Matrix4d>(a.data());
    out.b = Eigen::Map<const Eigen::Vector4d>(b.data());
    out.c = Eigen::Map<const Eigen::Matrix<double, 2, 4>>(c.data());
    out.l = Eigen::Map<const Eigen::Matrix<double, 4, 2>>(l.data());
    // The filter's error dynamics (I - L C) A must be stable, or the estimate diverges.
    const Eigen::Matrix4d err = (Eigen::Matrix4d::Identity() - out.l * out.c) * out.a;
    if (!(err.eigenvalues().cwiseAbs().maxCoeff() < 1.0)) {
      md.at("l").fail_expected("a stable Kalman filter ((I - L C) A inside the unit circle)");
    }
    rows.emplace_back(name + ".k", k);
    rows.emplace_back(name + ".a", a);
    rows.emplace_back(name + ".b", b);
    rows.emplace_back(name + ".c", c);
    rows.emplace_back(name + ".l", l);
    if (rig.drive_states > 0) {
      const auto a_v = md.numbers("a_v", 8, finite);
      out.a_v = Eigen::Map<const Eigen::Matrix<double, 4, 2>>(a_v.data());
      rows.emplace_back(name + ".a_v", a_v);
    }
  }
  if (rig.drive_states > 0) {
    rows.emplace_back("drive_a", drive_a);
    rows.emplace_back("drive_b", drive_b);
  }
  if (rig.compensation)
    rows.emplace_back("drive_compensation", compensation_row(*rig.compensation));
  const Radii radii = checked_bookkeeping(root, n, true);
  t.reduced_radius = radii.reduced;
  rig.delayed_radius = radii.delayed;
  rows.emplace_back("delay", std::vector<double>{static_cast<double>(rig.delay)});
  rows.emplace_back("velocity_source_gain", std::vector<double>{rig.velocity_source_gain});
  rows.emplace_back("delayed_radius", std::vector<double>{rig.delayed_radius});
  check_digest(root, content_hash(t.inputs_hash, "rig", rows, true, t.reduced_radius));
  return t;
}

}  // namespace

RrDmjlsGainTable load_rrdmjls_gain_table(const std::filesystem::path& file,
                                         const std::string& expected_hash,
                                         const SrparIdentificationFile* identification) {
  const Node root = Node::load_file(file);
  root.choice("kind", {"rrdmjls_gain_table"});
  // Which identification the table is for, before the hash: the message then says what to do.
  std::string table_id;
  if (root.has("identification")) {
    const Node idn = root.at("identification");
    idn.expect_keys({"file", "content_hash"});
    table_id = idn.string("content_hash");
    const std::string name = idn.string("file");
    if (!identification) {
      idn.fail("the table was designed from the identification " + name + " (" + table_id +
               "), and the run names none: expected the run file's identification: to name "
               "it (its K_s is the rig's), or a table designed without one");
    }
    if (table_id != identification->content_hash) {
      idn.fail("the table was designed from the identification " + name + " (" + table_id +
               "), the run's is " + identification->file.string() + " (" +
               identification->content_hash + "): expected a table designed from the run's (" +
               "seactl design rrdmjls --identified " + identification->file.string() + ")");
    }
  } else if (identification) {
    root.at("kind").fail("the table was designed without an identification, and the run names " +
                         identification->file.string() +
                         ": expected a table designed from it (seactl design "
                         "rrdmjls --config DESIGN.yaml --identified " +
                         identification->file.string() + " --out GAINS.yaml)");
  }
  const std::string inputs_hash = root.string("inputs_hash");
  if (inputs_hash != expected_hash) {
    std::string patient;
    if (root.has("patient")) {
      const Node pn = root.at("patient");
      pn.expect_keys({"file", "name"});
      patient = " (it was designed for the patient file " + pn.string("file") +
                ": is the run's patient that file?)";
    }
    root.at("inputs_hash")
        .fail("the table was made from other design inputs (" + inputs_hash +
              ") than this configuration's (" + expected_hash +
              "): run `seactl design rrdmjls` again for this platform and patient" + patient);
  }
  if (root.has("structure")) {
    root.choice("structure", {"rig"});
    return load_rig_table(root, inputs_hash);
  }
  root.expect_keys({"kind", "content_hash", "inputs_hash", "reading", "gains", "convergence",
                    "mean_square_stability"});
  RrDmjlsGainTable t;
  t.inputs_hash = inputs_hash;
  t.reading = root.choice<SrparDesignReading>(
      "reading", {{"velocity_source", SrparDesignReading::kVelocitySource},
                  {"paper_eq27", SrparDesignReading::kPaperEq27}});
  const Node g = root.at("gains");
  g.expect_keys({"fixed", "resistive", "passive"});
  std::vector<std::pair<std::string, std::vector<double>>> rows;
  for (OperationMode m : kAllOperationModes) {
    const auto row = g.numbers(mode_name(m), RrDmjlsGainTable::kStates, Range::any(""));
    rows.emplace_back(std::string(mode_name(m)), row);
    for (int j = 0; j < RrDmjlsGainTable::kStates; ++j) {
      t.gains[mode_index(m)][static_cast<std::size_t>(j)] = row[static_cast<std::size_t>(j)];
    }
    // Without integral action (K_int = 0, the last entry) the force law cannot run (Eq. 46).
    if (row[RrDmjlsGainTable::kStates - 1] == 0.0) {
      g.at(mode_name(m))[RrDmjlsGainTable::kStates - 1].fail_expected(
          "a non-zero K_int (the integral gain of Eq. 46)");
    }
  }
  t.reduced_radius = checked_bookkeeping(root, RrDmjlsGainTable::kStates, false).reduced;
  check_digest(root,
               content_hash(t.inputs_hash, reading_word(t.reading), rows, true, t.reduced_radius));
  return t;
}

std::optional<std::string> rrdmjls_gain_table_patient(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return std::nullopt;
  const Node root = Node::load_file(file);
  if (!root.has("patient")) return std::nullopt;
  const Node pn = root.at("patient");
  pn.expect_keys({"file", "name"});
  return pn.string("name");
}

}  // namespace seactl::config
