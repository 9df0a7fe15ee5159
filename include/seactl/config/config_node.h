#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "seactl/config/config_error.h"

namespace seactl::config {

/// The admissible range of a number, with its unit, for error messages.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_inclusive = true;
  bool max_inclusive = true;
  std::string unit;

  static Range positive(std::string unit) {
    return {0.0, std::numeric_limits<double>::infinity(), false, true, std::move(unit)};
  }
  static Range non_negative(std::string unit) {
    return {0.0, std::numeric_limits<double>::infinity(), true, true, std::move(unit)};
  }
  /// (0, hi]: a physical quantity that must be present and has an upper bound.
  static Range positive_up_to(double hi, std::string unit) {
    return {0.0, hi, false, true, std::move(unit)};
  }
  static Range closed(double lo, double hi, std::string unit) {
    return {lo, hi, true, true, std::move(unit)};
  }
  static Range any(std::string unit) { return Range{.unit = std::move(unit)}; }

  bool contains(double v) const;
  std::string describe() const;
  /// The unit alone, without the range's explanation ("s, from one loop period ..." -> "s").
  std::string unit_symbol() const;
};

/// Where a value is plausible, inside its admissible Range: outside it the value loads with a
/// warning (ConfigWarning) that says what was expected and what the value may have been given
/// in. `zero_ok`: 0 (the term switched off) is plausible too.
struct Plausible {
  double lo = 0.0, hi = 0.0;
  bool zero_ok = false;
  std::string why;  ///< "an ankle's stiffness is 1 to 1000 N m/rad; N m/deg?"
};

/// A YAML node that remembers which file it came from and its key path, so that every
/// mistake can be reported as "file: key 'a.b[2].c': expected ..., got ...".
///
/// All accessors are strict: a missing key, a wrong type, a non-finite or out-of-range number
/// is a ConfigError. Nothing is defaulted unless the caller asks with an explicit default.
class Node {
 public:
  /// Loads a YAML file; a missing or unparsable file is a ConfigError naming it.
  static Node load_file(const std::filesystem::path& path);
  /// Parses YAML text as if it came from `file_label` (tests and embedded defaults).
  static Node parse(const std::string& text, const std::string& file_label);

  const std::string& file() const { return file_; }
  const std::string& key_path() const { return path_; }
  std::filesystem::path directory() const { return std::filesystem::path(file_).parent_path(); }

  bool has(std::string_view key) const;
  /// The child `key`; missing is an error.
  Node at(std::string_view key) const;
  std::optional<Node> find(std::string_view key) const;
  /// Element i of a sequence.
  Node operator[](std::size_t i) const;
  std::size_t size() const;
  bool is_map() const { return yaml_.IsMap(); }
  bool is_sequence() const { return yaml_.IsSequence(); }

  /// Every key of this map must be one of `allowed` (catches typos such as 'stifness').
  void expect_keys(std::initializer_list<std::string_view> allowed) const;
  /// This node must be a map / a sequence.
  void expect_map() const;
  void expect_sequence() const;

  // Scalars of this node.
  /// A number in `range`; outside `plausible` (if given) it loads with a warning. Angles in
  /// rad get one anyway beyond a turn (degrees given?).
  double as_number(const Range& range, const Plausible* plausible = nullptr) const;
  long long as_integer(long long min, long long max) const;
  bool as_bool() const;
  std::string as_string() const;
  /// This node as YAML text (canonical: what the file says, without its comments or layout).
  std::string dump() const;
  std::string as_enum(std::initializer_list<std::string_view> choices) const;
  /// The scalar as one of the named values of an enum: {{"skip", Policy::kSkip}, ...}. This is
  /// where a YAML word becomes a typed value; nothing compares the word after loading.
  template <typename E>
  E as_enum(std::initializer_list<std::pair<std::string_view, E>> choices) const {
    std::vector<std::string_view> names;
    for (const auto& c : choices) names.push_back(c.first);
    return (choices.begin() + static_cast<std::ptrdiff_t>(as_choice_index(names)))->second;
  }
  /// Index of the scalar in `names`; anything else is a ConfigError listing them.
  std::size_t as_choice_index(std::span<const std::string_view> names) const;

  // Convenience: the child's scalar.
  double number(std::string_view key, const Range& range) const { return at(key).as_number(range); }
  double number(std::string_view key, const Range& range, const Plausible& plausible) const {
    return at(key).as_number(range, &plausible);
  }
  double number_or(std::string_view key, double fallback, const Range& range) const;
  long long integer(std::string_view key, long long min, long long max) const {
    return at(key).as_integer(min, max);
  }
  bool boolean(std::string_view key) const { return at(key).as_bool(); }
  std::string string(std::string_view key) const { return at(key).as_string(); }
  std::string choice(std::string_view key, std::initializer_list<std::string_view> c) const {
    return at(key).as_enum(c);
  }
  template <typename E>
  E choice(std::string_view key, std::initializer_list<std::pair<std::string_view, E>> c) const {
    return at(key).as_enum(c);
  }
  /// A sequence of numbers; `expected_size` 0 means any non-empty length.
  std::vector<double> numbers(std::string_view key, std::size_t expected_size,
                              const Range& range) const;
  /// A rows x cols matrix written as a sequence of rows.
  Eigen::MatrixXd matrix(std::string_view key, Eigen::Index rows, Eigen::Index cols,
                         const Range& range) const;
  /// A path relative to this node's file.
  std::filesystem::path path(std::string_view key) const;

  /// Raises a ConfigError at this node: "expected <expected>, got <what this node holds>".
  [[noreturn]] void fail_expected(const std::string& expected) const;
  /// Raises a ConfigError at this node with a free-form problem.
  [[noreturn]] void fail(const std::string& problem) const;

 private:
  Node(YAML::Node yaml, std::string file, std::string path)
      : yaml_(std::move(yaml)), file_(std::move(file)), path_(std::move(path)) {}
  std::string child_path(std::string_view key) const;
  std::string location() const;
  void check_plausible(double v, const Range& range, const Plausible* plausible) const;
  std::string describe_value() const;

  YAML::Node yaml_;
  std::string file_;
  std::string path_;
};

}  // namespace seactl::config
