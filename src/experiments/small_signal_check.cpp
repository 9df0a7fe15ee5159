#include "seactl/experiments/small_signal_check.h"

#include <algorithm>
#include <cstdio>

namespace seactl::experiments {
namespace {

void add(std::string& why, const std::string& what) {
  if (!why.empty()) why += "; ";
  why += what;
}

std::string samples(std::uint64_t n, const char* what) {
  char b[160];
  std::snprintf(b, sizeof b, "%llu samples %s", static_cast<unsigned long long>(n), what);
  return b;
}

}  // namespace

SmallSignalCheck small_signal_check(const SrparTrace& tr, const run::RunSummary& run,
                                    const SmallSignalLimits& l) {
  SmallSignalCheck c;
  c.peak_current = tr.max_abs_current;
  c.peak_i2t = std::max(run.watchdog_peaks.i2t_load, tr.max_i2t_load);
  c.law_limited = tr.command_limited;
  c.reference_limited = tr.reference_limited;
  c.drive_limited = tr.drive_limited;
  c.current_limited = tr.current_limited;
  c.voltage_limited = tr.voltage_limited;
  c.setpoint_rate_limited = tr.setpoint_rate_limited;
  std::string& why = c.why;
  if (run.outcome != run::RunOutcome::kCompleted) {
    add(why, "the run stopped: " +
                 (run.stop_reason.empty() ? std::string("(no reason given)") : run.stop_reason));
  }
  if (tr.size() == 0) add(why, "no sample recorded");
  if (c.law_limited > 0) add(why, samples(c.law_limited, "with the command at M_u"));
  if (c.reference_limited > 0) {
    add(why, samples(c.reference_limited, "with the outer law at its torque limit"));
  }
  if (c.drive_limited > 0) add(why, samples(c.drive_limited, "beyond the drive's command limit"));
  if (l.current_limit > 0.0 && !(c.peak_current < l.current_fraction * l.current_limit)) {
    char b[160];
    std::snprintf(b, sizeof b, "peak current %.2f A, not below %.0f %% of the %.2f A limit",
                  c.peak_current, 100.0 * l.current_fraction, l.current_limit);
    add(why, b);
  }
  if (c.current_limited > 0) add(why, samples(c.current_limited, "at the current limit"));
  if (c.voltage_limited > 0) {
    add(why, samples(c.voltage_limited, "with the winding voltage at the supply"));
  }
  if (c.setpoint_rate_limited > 0) {
    add(why, samples(c.setpoint_rate_limited,
                     "with the set-point held by the profile "
                     "acceleration"));
  }
  if (!(c.peak_i2t < l.i2t_fraction)) {
    char b[160];
    std::snprintf(b, sizeof b, "I2t peak %.3f of fold-back, not below %.2f", c.peak_i2t,
                  l.i2t_fraction);
    add(why, b);
  }
  c.ok = why.empty();
  return c;
}

}  // namespace seactl::experiments
