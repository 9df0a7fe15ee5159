#pragma once

#include <string>
#include <vector>

namespace seactl::apps {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitFault = 3;

/// Parsed command line: `seactl <words...> [--config F] [--out F] [--json] [--force] [--key v]`.
struct Args {
  std::vector<std::string> words;  ///< command and subcommand, e.g. {"design", "rrdmjls"}
  std::string config;
  std::string out;
  bool json = false;
  bool force = false;
  bool c2d = false;
  std::vector<std::pair<std::string, std::string>> options;  ///< --controller rrdmjls, ...

  const std::string* option(const std::string& key) const {
    for (const auto& kv : options) {
      if (kv.first == key) return &kv.second;
    }
    return nullptr;
  }
};

int design_rrdmjls(const Args& args);
int design_hinf(const Args& args);
int experiment(const Args& args);

/// Prints "seactl: configuration error: ..." (and a JSON error object with --json); returns 2.
int report_config_error(const std::exception& e, const std::string& file, const std::string& key,
                        bool json);

}  // namespace seactl::apps
