// Command-line values: every number is checked whole, finite and in range, and named when not.
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>

#include "commands.h"

namespace seactl::apps {

std::string shipped_config_dir() {
  char exe[4096];
  const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof(exe) - 1);
  if (n > 0) {
    exe[n] = '\0';
    std::string dir(exe);
    dir.erase(dir.find_last_of('/'));  // <prefix>/bin
    const std::string installed = dir + "/../share/seactl/config";
    if (::access((installed + "/srpar/run_default.yaml").c_str(), R_OK) == 0) return installed;
  }
  return SEACTL_CONFIG_DIR;
}

void say_run_file(const Args& args, const std::string& file, const std::string& controller) {
  if (args.json) return;
  std::printf("run file %s, controller %s\n", file.c_str(), controller.c_str());
}

int bad_input(const std::string& message) {
  std::fprintf(stderr, "seactl: %s\n", message.c_str());
  return kExitBadInput;
}

bool expect_options(const Args& args, std::initializer_list<std::string_view> allowed) {
  for (std::size_t i = 0; i < args.options.size(); ++i) {
    const std::string& key = args.options[i].first;
    bool known = false;
    for (std::string_view a : allowed) known = known || a == key;
    if (!known) {
      std::string list;
      for (std::string_view a : allowed) list += (list.empty() ? "--" : ", --") + std::string(a);
      bad_input("'" + args.words[0] + "' has no option --" + key +
                (list.empty() ? std::string(" (it takes none)") : " (it takes " + list + ")"));
      return false;
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (args.options[j].first == key) {
        bad_input("--" + key + " given twice");
        return false;
      }
    }
  }
  return true;
}

std::optional<double> number_option(const Args& args, const std::string& name, double fallback,
                                    double lo, double hi, const char* unit) {
  const std::string* text = args.option(name);
  if (!text) return fallback;
  double v = 0.0;
  const char* end = text->data() + text->size();
  const auto [ptr, ec] = std::from_chars(text->data(), end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v) || v < lo || v > hi) {
    char range[128];
    std::snprintf(range, sizeof range, "a number in [%g, %g] %s", lo, hi, unit);
    bad_input("--" + name + ": expected " + range + ", got '" + *text + "'");
    return std::nullopt;
  }
  return v;
}

std::optional<std::uint64_t> integer_option(const Args& args, const std::string& name,
                                            std::uint64_t fallback, std::uint64_t lo,
                                            std::uint64_t hi) {
  const std::string* text = args.option(name);
  if (!text) return fallback;
  std::uint64_t v = 0;
  const char* end = text->data() + text->size();
  const auto [ptr, ec] = std::from_chars(text->data(), end, v);
  if (ec != std::errc() || ptr != end || v < lo || v > hi) {
    bad_input("--" + name + ": expected an integer in [" + std::to_string(lo) + ", " +
              std::to_string(hi) + "], got '" + *text + "'");
    return std::nullopt;
  }
  return v;
}

}  // namespace seactl::apps
