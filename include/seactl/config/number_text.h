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

}  // namespace seactl::config
