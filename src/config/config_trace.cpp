#include "seactl/config/config_trace.h"

#include <utility>

namespace seactl::config {
namespace {
thread_local ConfigTrace* t_trace = nullptr;
thread_local int t_quiet = 0;
thread_local std::vector<ConfigWarning> t_warnings;
}  // namespace

ConfigTrace::ConfigTrace() : previous_(t_trace) { t_trace = this; }
ConfigTrace::~ConfigTrace() { t_trace = previous_; }

std::vector<ConfigRead> ConfigTrace::reads() const {
  std::vector<ConfigRead> out;
  for (const ConfigRead& r : reads_) {
    bool seen = false;
    for (const ConfigRead& o : out) seen = seen || (o.file == r.file && o.key == r.key);
    if (!seen) out.push_back(r);
  }
  return out;
}

void ConfigTrace::record(ConfigRead r) {
  if (t_trace && t_quiet == 0) t_trace->reads_.push_back(std::move(r));
}

void ConfigTrace::supersede(const std::string& file, const std::string& key,
                            const std::string& note) {
  if (!t_trace || !t_trace->superseded(file, key).empty()) return;
  t_trace->superseded_.push_back({file, key, note});
}

std::string ConfigTrace::superseded(const std::string& file, const std::string& key) const {
  for (const Supersession& s : superseded_) {
    if (s.file == file && s.key == key) return s.note;
  }
  return "";
}

ConfigTrace::Quiet::Quiet() { ++t_quiet; }
ConfigTrace::Quiet::~Quiet() { --t_quiet; }

void warn(ConfigWarning w) {
  for (const ConfigWarning& o : t_warnings) {
    if (o.file == w.file && o.key == w.key) return;  // a key read twice warns once
  }
  t_warnings.push_back(std::move(w));
}

std::vector<ConfigWarning> take_warnings() { return std::exchange(t_warnings, {}); }

}  // namespace seactl::config
