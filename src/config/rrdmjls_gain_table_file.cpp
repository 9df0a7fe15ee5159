#include "seactl/config/rrdmjls_gain_table_file.h"

#include <cstdio>
#include <sstream>
#include <utility>
#include <vector>

#include "seactl/config/config_node.h"
#include "seactl/config/number_text.h"

namespace seactl::config {
namespace {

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
  os << "convergence:\n"
     << "  converged: " << (sol.converged ? "true" : "false") << "\n"
     << "  iterations: " << sol.iterations << "\n"
     << "  final_relative_change: " << exact_text(sol.final_change) << "\n"
     << "  tolerance: " << exact_text(d.problem.tolerance) << "\n";
  os << "mean_square_stability:\n"
     << "  reduced_radius: " << exact_text(st.reduced_radius) << "\n"
     << "  full_radius: " << exact_text(st.full_radius) << "\n"
     << "  removed_states: " << st.removed_states << "\n";
  return os.str();
}

RrDmjlsGainTable load_rrdmjls_gain_table(const std::filesystem::path& file,
                                         const std::string& expected_hash) {
  const Node root = Node::load_file(file);
  root.expect_keys({"kind", "content_hash", "inputs_hash", "reading", "gains", "convergence",
                    "mean_square_stability"});
  root.choice("kind", {"rrdmjls_gain_table"});
  RrDmjlsGainTable t;
  t.inputs_hash = root.string("inputs_hash");
  if (t.inputs_hash != expected_hash) {
    root.at("inputs_hash")
        .fail("the table was made from other design inputs (" + t.inputs_hash +
              ") than this configuration's (" + expected_hash +
              "): run `seactl design rrdmjls` again for this platform and patient");
  }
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
  const Node conv = root.at("convergence");
  if (!conv.boolean("converged")) conv.at("converged").fail_expected("a converged design");
  const Node mss = root.at("mean_square_stability");
  t.reduced_radius = mss.number("reduced_radius", Range::non_negative(""));
  if (!(t.reduced_radius < 1.0)) {
    mss.at("reduced_radius")
        .fail_expected("a mean-square stable design (reduced radius < 1); it was forced");
  }
  // Last: the file is what the design wrote, untouched.
  const std::string digest = content_hash(t.inputs_hash, reading_word(t.reading), rows,
                                          conv.boolean("converged"), t.reduced_radius);
  if (root.string("content_hash") != digest) {
    root.at("content_hash")
        .fail(
            "the table was edited after `seactl design rrdmjls` wrote it (its content digest "
            "is " +
            digest + "): run the design again rather than editing gains");
  }
  return t;
}

}  // namespace seactl::config
