#pragma once

#include <cstdio>
#include <fstream>
#include <string>

#include "commands.h"

namespace seactl::apps {

/// Writes a design command's output file if one was asked for; returns an exit code.
inline int write_output_file(const std::string& path, const std::string& text, bool quiet) {
  if (path.empty()) return kExitOk;
  std::ofstream out(path);
  out << text;
  out.close();  // a full disk or /dev/full fails here, at the flush
  if (out.fail()) {
    std::fprintf(stderr, "seactl: cannot write %s\n", path.c_str());
    return kExitBadInput;
  }
  if (!quiet) std::printf("  wrote %s\n", path.c_str());
  return kExitOk;
}

}  // namespace seactl::apps
