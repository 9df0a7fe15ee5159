#pragma once

#include <cstddef>

#include "seactl/experiments/frequency_response.h"
#include "seactl/experiments/small_signal_check.h"
#include "seactl/experiments/srpar_experiments.h"

namespace seactl::experiments {

/// The chirp of a frequency-response experiment: from 0 Hz linearly to `f_end` over
/// `sweep_time`, then at rest for `rest` seconds so the closed loop's response decays inside the
/// record (frequency_response.h). The sweep is lengthened to a whole number of 1 / f_end so it
/// ends at a zero crossing (its phase there is pi f_end T), and its amplitude fades out over the
/// last two periods of f_end: the reference stops with neither its value nor its rate stepping.
struct ChirpOptions {
  double f_end = 8.0;        ///< [Hz] (Sec. 4.1 and 4.2: 0-8 Hz)
  double amplitude = 0.0;    ///< [N] of the force chirp (100 N), [rad] of the angle chirp (0.2)
  double sweep_time = 0.0;   ///< [s]; 0: 4 s per Hz of f_end (0.25 Hz/s)
  double rest = 3.0;         ///< [s] after the sweep
  double f_lo = 0.05;        ///< [Hz], the lowest evaluated frequency
  std::size_t points = 200;  ///< evaluated frequencies, log-spaced over [f_lo, f_end]
  /// The sweep time used: `sweep_time` (or its default) rounded up to a multiple of 1 / f_end.
  double sweep() const;
};

/// A chirp's limits: the drive's peak current, the small-signal margins of SmallSignalCheck.
SmallSignalLimits chirp_limits(const config::RunConfig& rc);

/// Fig. 9: the closed-loop force response F_s / F_d of the force law of the base run file
/// (RR-DMJLS or H-infinity) to a force chirp, the simulated user held in one mode and the
/// controller told that mode (no detector: each mode's own response). A sweep during which a
/// limit bound (`limits`) has no figures (NaN): the response is the limit's, not the loop's
/// (the curve is still measured, for a plot that says so).
struct ForceChirpReport : SrparRun {
  OperationMode mode = OperationMode::kPassive;
  ChirpOptions options;
  FrequencyResponse response;  ///< measured F_s / F_d
  ClosedLoopFigures figures;
  SmallSignalCheck limits;
};
config::RunConfig force_chirp_config(config::RunConfig base, OperationMode mode,
                                     const ChirpOptions& options);
ForceChirpReport experiment_force_chirp(const config::RunConfig& base, OperationMode mode,
                                        const ChirpOptions& options,
                                        const run::RunHooks& hooks = {});

/// Fig. 12: the impedance law (Eq. 22, the base's K_v, B_v given) over the force law, the
/// desired ankle angle a chirp, the user held in one mode. Measured: the rendered impedance
/// Z = J F_s / phi_e (phi_e = phi_l^d - phi_l) and the force error |F_s / F_d - 1|.
struct ImpedanceChirpReport : SrparRun {
  OperationMode mode = OperationMode::kPassive;
  ChirpOptions options;
  double kv = 0.0, bv = 0.0;
  FrequencyResponse impedance;  ///< J F_s / phi_e [N m/rad]
  FrequencyResponse force;      ///< F_s / F_d
  SmallSignalCheck limits;      ///< as for the force chirp: figures NaN where a limit bound
  double stiffness_low = 0.0;   ///< |Z| at the lowest evaluated frequency [N m/rad]
  /// The first frequency at which |Z| leaves K_v +- 10 % [Hz] (NaN: never, up to f_end).
  double flat_until = 0.0;
  double force_error_at_1hz = 0.0;  ///< |F_s / F_d - 1| at 1 Hz [%] (NaN if f_end < 1 Hz)
};
config::RunConfig impedance_chirp_config(config::RunConfig base, OperationMode mode, double bv,
                                         const ChirpOptions& options);
ImpedanceChirpReport experiment_impedance_chirp(const config::RunConfig& base, OperationMode mode,
                                                double bv, const ChirpOptions& options,
                                                const run::RunHooks& hooks = {});

}  // namespace seactl::experiments
