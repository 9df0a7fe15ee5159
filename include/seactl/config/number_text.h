#pragma once

#include <cstdio>
#include <string>

namespace seactl::config {

/// A double as text that reads back to the same double (%.17g): for generated YAML files.
inline std::string exact_text(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

/// A measured double as a generated file writes it (%.6g: an identification's figures).
inline std::string measured_text(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

/// A double as text for a message (%.4g): 1.006, 0.9, 10.
inline std::string short_text(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

}  // namespace seactl::config
