#pragma once

#include <cstdint>
#include <string>

#include "seactl/experiments/srpar_trace.h"
#include "seactl/run/run_session.h"

namespace seactl::experiments {

/// Whether a recorded run stayed linear: a frequency response, an identification or a
/// verification measured while a limit bound describes the limit, not the loop (issue 21). Every
/// limit on the path from the law to the spring is checked over the recorded samples:
///   - the force law's output limit M_u, the outer law's torque limit, the drive's own command
///     limit (all measured, on every backend);
///   - the drive's current: its measured peak below `current_fraction` of the current limit,
///     and (simulator) no sample at the limit, none with the winding voltage at the supply,
///     none with the set-point held back by the profile acceleration;
///   - the winding's heating: the supervisor's I2t model (on every backend) and (simulator) the
///     drive's own I2t state below `i2t_fraction` of the fold-back level.
struct SmallSignalLimits {
  double current_limit = 0.0;     ///< the drive's peak current [A]
  double current_fraction = 1.0;  ///< the measured peak must stay below this share of it
  double i2t_fraction = 0.3;      ///< of the fold-back level
};

struct SmallSignalCheck {
  bool ok = false;
  std::string why;  ///< empty if ok; else every limit that bound, in words, with its figure
  double peak_current = 0.0;  ///< measured [A]
  double peak_i2t = 0.0;      ///< max of the supervisor's model and (simulator) the drive's
  std::uint64_t law_limited = 0, reference_limited = 0, drive_limited = 0;
  std::uint64_t current_limited = 0, voltage_limited = 0, setpoint_rate_limited = 0;  ///< truth
};

SmallSignalCheck small_signal_check(const SrparTrace& trace, const run::RunSummary& run,
                                    const SmallSignalLimits& limits);

}  // namespace seactl::experiments
