#pragma once

#include <complex>
#include <string>
#include <vector>

#include "seactl/config/run_config.h"
#include "seactl/control/rrdmjls_rig_loop_analysis.h"
#include "seactl/experiments/small_signal_check.h"
#include "seactl/experiments/verified_line.h"
#include "seactl/identification/line_response.h"
#include "seactl/identification/multisine.h"
#include "seactl/model/operation_mode.h"
#include "seactl/run/run_session.h"

namespace seactl::experiments {

/// `seactl verify` (issue 21, item 3): the rig's force loop measured in closed loop against what
/// its design predicts. A small periodic multisine on the force reference, the user held in one
/// mode and the controller told so (as the force chirp, Fig. 9), on the run's own backend and
/// supervisor; F_s / F_d read at each line (Pintelon and Schoukens: whole periods, no leakage,
/// the periods' spread its standard error), beside predict_rig_loop() at the same frequency:
/// the design's platform, patient, measurement noise and drive lag, the rows the run holds, the
/// plant's delay the design's. Where the rig is the plant the design was made for, the two
/// agree; where it is not (a slower drive, more delay, another spring), they part, most where
/// the loop is least damped.
struct VerificationOptions {
  /// 5 N rms (each line 1.02 N) from 1 to 100 Hz: small beside the 100 N steps and the
  /// patient's torque, well inside every limit (checked), to 10 times the force bandwidth.
  identification::MultisineDesign excitation{2.048, 1.0, 60.0, 20, 2.0, 4, 2};
  double rest_time = 0.5;  ///< [s] before the excitation's fade-in
  /// What may differ at a line up to `compare_to_hz`: the magnitude by this many dB and the
  /// phase by this many degrees, each beyond three of the line's standard errors.
  double gain_tolerance_db = 1.5;
  double phase_tolerance_deg = 15.0;
  double compare_to_hz = 50.0;
  /// The small-signal check: the drive's current below this share of its limit, I2t below.
  double current_share = 0.5;
  double i2t_limit = 0.3;
  std::vector<OperationMode> modes{OperationMode::kFixed, OperationMode::kResistive,
                                   OperationMode::kPassive};
  LineTolerance tolerance() const {
    return {gain_tolerance_db, phase_tolerance_deg, compare_to_hz};
  }
};

struct ModeVerification {
  OperationMode mode = OperationMode::kFixed;
  run::RunSummary run;
  SmallSignalCheck limits;
  std::vector<VerifiedLine> lines;
  /// The design's prediction for the mode (bandwidth, peak, command noise).
  RigLoopPrediction prediction;
  /// From the measured lines: the first frequency where |F_s / F_d| < -3 dB, interpolated in
  /// dB over log f between the lines (0: none up to the last line); the largest |F_s / F_d|.
  double measured_bandwidth_hz = 0.0, predicted_bandwidth_hz = 0.0;
  double measured_peak_db = 0.0, predicted_peak_db = 0.0;
  double peak_frequency_hz = 0.0;  ///< where the measured peak is
  /// The force's rms at the bins no line excites (the loop's noise and distortion) [N].
  double tracking_noise = 0.0;
  /// The worst line: its error beyond what is allowed, in dB or degrees (<= 0: within).
  double worst_gain_excess_db = 0.0, worst_phase_excess_deg = 0.0;
  double worst_gain_hz = 0.0, worst_phase_hz = 0.0;
  bool pass = false;
  std::string why;  ///< empty if pass; else what differs, in words
};

struct VerificationReport {
  std::vector<ModeVerification> modes;
  std::string design_file;  ///< the design predicted from
  int delay = 0;            ///< the design's delay [samples]
  bool pass = false;
};

/// The run of one mode: the run file's rig, backend, clock, supervisor and force law; the
/// reference the multisine; the simulated user held in `mode`, their own torque off.
config::RunConfig verification_config(config::RunConfig base, OperationMode mode,
                                      const VerificationOptions& o);

/// Throws std::invalid_argument for a run whose force law is not a rig design's RR-DMJLS table
/// (the prediction is that design's), and config::ConfigError for its design file.
VerificationReport verify_srpar(const config::RunConfig& base, const VerificationOptions& o,
                                const run::RunHooks& hooks = {});

/// The largest |gain error| [dB] and |phase error| [deg] over a mode's compared lines.
double worst_gain_error_db(const ModeVerification& m);
double worst_phase_error_deg(const ModeVerification& m);

/// The verification as a file (`kind: seactl_verification`): the verdict and, per mode, every
/// line measured beside its prediction (for tools/identify/plot_verification.py).
std::string verification_yaml(const VerificationReport& r, const config::RunConfig& base,
                              const VerificationOptions& o);

}  // namespace seactl::experiments
