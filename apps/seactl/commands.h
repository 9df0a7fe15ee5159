#pragma once

#include <cstdint>
#include <exception>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace seactl::config {
struct RunConfig;
struct ConfigRead;
class ConfigTrace;
}  // namespace seactl::config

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
  bool frozen = false;  ///< experiment trapezoid: gains frozen at the no-payload value
  bool sweep = false;   ///< design rrdmjls: the weight trade-off instead of one design
  bool log = false;     ///< experiment: write the LCM log even if the run file does not
  bool print = false;   ///< check-config: the effective configuration
  std::vector<std::pair<std::string, std::string>> options;  ///< --controller rrdmjls, ...

  const std::string* option(const std::string& key) const {
    for (const auto& kv : options) {
      if (kv.first == key) return &kv.second;
    }
    return nullptr;
  }
};

/// Prints "seactl: MESSAGE" and returns 2 (bad input).
int bad_input(const std::string& message);

/// Every --key of `args` must be one of `allowed` (given once). Prints the error and returns
/// false otherwise.
bool expect_options(const Args& args, std::initializer_list<std::string_view> allowed);

/// --name as a finite number in [lo, hi] (the whole text, no trailing characters), or
/// `fallback` when absent. A bad value prints "seactl: --name: expected ..., got 'TEXT'" and
/// returns nullopt: the caller exits 2.
std::optional<double> number_option(const Args& args, const std::string& name, double fallback,
                                    double lo, double hi, const char* unit);
/// --name as an integer in [lo, hi], the same way.
std::optional<std::uint64_t> integer_option(const Args& args, const std::string& name,
                                            std::uint64_t fallback, std::uint64_t lo,
                                            std::uint64_t hi);

/// The shipped configuration the commands' defaults name: <prefix>/share/seactl/config beside an
/// installed binary (<prefix>/bin/seactl), else the source tree's config/ it was built from.
std::string shipped_config_dir();
/// An experiment's first line (text output only): the run file it used, and its controller.
void say_run_file(const Args& args, const std::string& file, const std::string& controller);

int run_or_check(const Args& args);
int design_rrdmjls(const Args& args);
int design_hinf(const Args& args);
int design_tune(const Args& args);
int experiment(const Args& args);
int experiment_trapezoid(const Args& args);
/// force-chirp / impedance-chirp on the loaded SRPAR base run (its controller named).
int experiment_chirp(const Args& args, const std::string& which, config::RunConfig& base,
                     const std::string& controller);
int experiment_nyquist(const Args& args);
int experiment_detection(const Args& args);
int identify(const Args& args);
int verify(const Args& args);
int canhub(const Args& args);
int virtual_epos(const Args& args);

/// Prints each plausibility warning of the run file's load on stderr ("seactl: warning: ...").
void print_config_warnings(const config::RunConfig& rc);
/// check-config --print: every value read, by file, with its unit; defaults marked.
void print_effective_configuration(const config::ConfigTrace& trace);
/// check-config --print: the supervisor's limits as the run derives them.
void print_supervisor_limits(const config::RunConfig& rc);

/// Prints "seactl: configuration error: ..." (and a JSON error object with --json); returns 2.
int report_config_error(const std::exception& e, const std::string& file, const std::string& key,
                        bool json);

}  // namespace seactl::apps
