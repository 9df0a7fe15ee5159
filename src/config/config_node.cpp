#include "seactl/config/config_node.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "seactl/config/config_trace.h"
#include "seactl/config/input_file.h"

namespace seactl::config {
namespace {

std::string format_number(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

std::string format_list(const std::vector<double>& v) {
  if (v.size() > 8) return "[" + std::to_string(v.size()) + " numbers]";
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + format_number(v[i]);
  return out + "]";
}

}  // namespace

std::string Range::unit_symbol() const {
  const std::size_t cut = std::min(unit.find(" ("), unit.find(", "));
  return cut == std::string::npos ? unit : unit.substr(0, cut);
}

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (min_inclusive ? v < min : v <= min) return false;
  if (max_inclusive ? v > max : v >= max) return false;
  return true;
}

std::string Range::describe() const {
  std::string out = "a finite number";
  const bool has_min = std::isfinite(min);
  const bool has_max = std::isfinite(max);
  if (has_min && has_max) {
    out += std::string(" in ") + (min_inclusive ? "[" : "(") + format_number(min) + ", " +
           format_number(max) + (max_inclusive ? "]" : ")");
  } else if (has_min) {
    if (min == 0.0 && !min_inclusive) {
      out = "a positive finite number";
    } else if (min == 0.0) {
      out = "a non-negative finite number";
    } else {
      out += std::string(min_inclusive ? " >= " : " > ") + format_number(min);
    }
  } else if (has_max) {
    out += std::string(max_inclusive ? " <= " : " < ") + format_number(max);
  }
  if (!unit.empty()) out += " [" + unit + "]";
  return out;
}

Node Node::load_file(const std::filesystem::path& path) {
  return parse(read_input_file(path, "file"), path.lexically_normal().string());
}

Node Node::parse(const std::string& text, const std::string& file_label) {
  YAML::Node root;
  try {
    // One document per file: a second one (after '---') would be silently ignored.
    const std::vector<YAML::Node> docs = YAML::LoadAll(text);
    if (docs.size() > 1) {
      throw ConfigError(file_label, "",
                        "expected one YAML document, got " + std::to_string(docs.size()) +
                            " (a '---' separator in the file?)");
    }
    root = docs.empty() ? YAML::Node() : docs.front();
  } catch (const YAML::Exception& e) {
    throw ConfigError(file_label, "",
                      "not valid YAML (line " + std::to_string(e.mark.line + 1) + ", column " +
                          std::to_string(e.mark.column + 1) + "): " + e.msg);
  }
  if (!root.IsMap()) throw ConfigError(file_label, "", "expected a YAML mapping at the top level");
  return Node(root, file_label, "");
}

std::string Node::child_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

std::string Node::location() const {
  const YAML::Mark mark = yaml_.Mark();
  if (mark.line < 0) return "";
  return " (line " + std::to_string(mark.line + 1) + ")";
}

std::string Node::describe_value() const {
  switch (yaml_.Type()) {
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Scalar:
      return "'" + yaml_.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list of " + std::to_string(yaml_.size()) + " items";
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Undefined:
      return "nothing";
  }
  return "something else";
}

void Node::fail(const std::string& problem) const {
  throw ConfigError(file_, path_, problem + location());
}

void Node::fail_expected(const std::string& expected) const {
  fail("expected " + expected + ", got " + describe_value());
}

void Node::expect_map() const {
  if (!yaml_.IsMap()) fail_expected("a mapping");
}

void Node::expect_sequence() const {
  if (!yaml_.IsSequence()) fail_expected("a list");
}

bool Node::has(std::string_view key) const {
  return yaml_.IsMap() && yaml_[std::string(key)].IsDefined();
}

std::optional<Node> Node::find(std::string_view key) const {
  expect_map();
  const YAML::Node child = yaml_[std::string(key)];
  if (!child.IsDefined()) return std::nullopt;
  return Node(child, file_, child_path(key));
}

Node Node::at(std::string_view key) const {
  expect_map();
  const YAML::Node child = yaml_[std::string(key)];
  if (!child.IsDefined()) {
    throw ConfigError(file_, child_path(key), "missing (required)");
  }
  return Node(child, file_, child_path(key));
}

Node Node::operator[](std::size_t i) const {
  expect_sequence();
  if (i >= yaml_.size()) fail("index " + std::to_string(i) + " is out of range");
  return Node(yaml_[i], file_, path_ + "[" + std::to_string(i) + "]");
}

std::size_t Node::size() const {
  expect_sequence();
  return yaml_.size();
}

void Node::expect_keys(std::initializer_list<std::string_view> allowed) const {
  expect_map();
  std::vector<std::string> seen;
  for (const auto& kv : yaml_) {
    if (!kv.first.IsScalar()) {
      throw ConfigError(file_, path_,
                        "expected every key of this mapping to be a plain word, got a " +
                            std::string(kv.first.IsSequence() ? "list" : "mapping") + " as a key" +
                            Node(kv.first, file_, "").location());
    }
    const std::string key = kv.first.as<std::string>();
    for (const std::string& k : seen) {
      if (k == key) {
        throw ConfigError(file_, child_path(key),
                          "given twice in one mapping (which one was meant?)" +
                              Node(kv.first, file_, "").location());
      }
    }
    seen.push_back(key);
    bool ok = false;
    for (auto a : allowed) ok = ok || (a == key);
    if (!ok) {
      std::string list;
      for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      throw ConfigError(
          file_, child_path(key),
          "unknown key (expected one of: " + list + ")" + Node(kv.first, file_, "").location());
    }
  }
}

double Node::as_number(const Range& range, const Plausible* plausible) const {
  if (!yaml_.IsScalar()) fail_expected(range.describe());
  double v = 0.0;
  const std::string& s = yaml_.Scalar();
  try {
    std::size_t used = 0;
    v = std::stod(s, &used);
    if (used != s.size()) fail_expected(range.describe());
  } catch (const std::logic_error&) {
    fail_expected(range.describe());
  }
  if (!range.contains(v)) fail_expected(range.describe());
  check_plausible(v, range, plausible);
  ConfigTrace::record({file_, path_, format_number(v), range.unit_symbol(), false});
  return v;
}

void Node::check_plausible(double v, const Range& range, const Plausible* plausible) const {
  const std::string unit = range.unit_symbol();
  std::string why;
  if (plausible) {
    const Plausible& p = *plausible;
    const bool ok = (p.zero_ok && v == 0.0) || (v >= p.lo && v <= p.hi);
    if (!ok) why = p.why;
  } else if (unit == "rad" && std::abs(v) > 2.0 * std::numbers::pi) {
    // No angle a run file gives is more than a turn: degrees where radians are expected.
    why = "more than a turn (2 pi rad); given in degrees?";
  }
  if (why.empty()) return;
  warn({file_, path_,
        file_ + ": key '" + path_ + "': " + format_number(v) + (unit.empty() ? "" : " " + unit) +
            " is implausible (expected " + unit + "): " + why + location()});
}

double Node::number_or(std::string_view key, double fallback, const Range& range) const {
  const auto child = find(key);
  if (child) return child->as_number(range);
  ConfigTrace::record({file_, child_path(key), format_number(fallback), range.unit_symbol(), true});
  return fallback;
}

long long Node::as_integer(long long min, long long max) const {
  const std::string expected =
      "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (!yaml_.IsScalar()) fail_expected(expected);
  const std::string& s = yaml_.Scalar();
  long long v = 0;
  try {
    std::size_t used = 0;
    v = std::stoll(s, &used);
    if (used != s.size()) fail_expected(expected);
  } catch (const std::logic_error&) {
    fail_expected(expected);
  }
  if (v < min || v > max) fail_expected(expected);
  ConfigTrace::record({file_, path_, std::to_string(v), "", false});
  return v;
}

bool Node::as_bool() const {
  if (yaml_.IsScalar()) {
    const std::string& s = yaml_.Scalar();
    if (s == "true" || s == "false") {
      ConfigTrace::record({file_, path_, s, "", false});
      return s == "true";
    }
  }
  fail_expected("true or false");
}

std::string Node::dump() const {
  YAML::Emitter out;
  out << yaml_;
  return out.c_str();
}

std::string Node::as_string() const {
  if (!yaml_.IsScalar() || yaml_.Scalar().empty()) fail_expected("a non-empty string");
  ConfigTrace::record({file_, path_, yaml_.Scalar(), "", false});
  return yaml_.Scalar();
}

std::string Node::as_enum(std::initializer_list<std::string_view> choices) const {
  return std::string(*(choices.begin() + static_cast<std::ptrdiff_t>(as_choice_index(
                                             std::span(choices.begin(), choices.size())))));
}

std::size_t Node::as_choice_index(std::span<const std::string_view> names) const {
  std::string list;
  for (auto c : names) list += (list.empty() ? "" : ", ") + std::string(c);
  if (yaml_.IsScalar()) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] != yaml_.Scalar()) continue;
      ConfigTrace::record({file_, path_, yaml_.Scalar(), "", false});
      return i;
    }
  }
  fail_expected("one of: " + list);
}

std::vector<double> Node::numbers(std::string_view key, std::size_t expected_size,
                                  const Range& range) const {
  const Node list = at(key);
  const std::string expected =
      (expected_size ? "a list of " + std::to_string(expected_size) : std::string("a list of")) +
      " numbers, each " + range.describe();
  if (!list.yaml_.IsSequence() || list.yaml_.size() == 0 ||
      (expected_size != 0 && list.yaml_.size() != expected_size)) {
    list.fail_expected(expected);
  }
  std::vector<double> out;
  out.reserve(list.yaml_.size());
  {
    const ConfigTrace::Quiet whole;  // recorded as one list below
    for (std::size_t i = 0; i < list.yaml_.size(); ++i) out.push_back(list[i].as_number(range));
  }
  ConfigTrace::record({file_, list.path_, format_list(out), range.unit_symbol(), false});
  return out;
}

Eigen::MatrixXd Node::matrix(std::string_view key, Eigen::Index rows, Eigen::Index cols,
                             const Range& range) const {
  const Node m = at(key);
  const std::string shape = std::to_string(rows) + "x" + std::to_string(cols);
  if (!m.yaml_.IsSequence() || m.yaml_.size() != static_cast<std::size_t>(rows)) {
    m.fail_expected("a " + shape + " matrix written as a list of " + std::to_string(rows) +
                    " rows");
  }
  Eigen::MatrixXd out(rows, cols);
  {
    const ConfigTrace::Quiet whole;  // recorded as one matrix below
    for (Eigen::Index r = 0; r < rows; ++r) {
      const Node row = m[static_cast<std::size_t>(r)];
      if (!row.yaml_.IsSequence() || row.yaml_.size() != static_cast<std::size_t>(cols)) {
        row.fail_expected("a row of " + std::to_string(cols) + " numbers (matrix " + shape + ")");
      }
      for (Eigen::Index c = 0; c < cols; ++c) {
        out(r, c) = row[static_cast<std::size_t>(c)].as_number(range);
      }
    }
  }
  ConfigTrace::record({file_, m.path_,
                       "[" + std::to_string(rows) + "x" + std::to_string(cols) + " matrix]",
                       range.unit_symbol(), false});
  return out;
}

std::filesystem::path Node::path(std::string_view key) const {
  const std::string rel = string(key);
  std::filesystem::path p(rel);
  if (p.is_relative()) p = directory() / p;
  return p.lexically_normal();
}

}  // namespace seactl::config
