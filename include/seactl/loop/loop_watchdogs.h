#pragma once

#include <array>
#include <cstdint>

#include "seactl/control/butterworth_high_pass.h"

namespace seactl::loop {

/// What the watchdogs of a misbehaving loop watch for, with the physical reason of each default
/// (README, "Supervisor"). A quantity set to 0 (or below) switches its watchdog off.
struct WatchdogLimits {
  double sample_time = 0.001;  ///< T_s [s]
  /// A trip is a safe stop; false: it is only recorded (the paper's idealized drive).
  bool stop = true;
  /// The motor's continuous (rated) current [A]: the current RMS and I2t watchdogs' scale.
  double rated_current = 0.0;
  /// Mean square current over an exponential window of this time constant [s]; a loop whose
  /// RMS current stays above `current_rms_limit` for about a window is stopped.
  double current_window = 0.5;
  double current_rms_limit = 0.0;  ///< [A]; by default the rated current
  /// The winding's thermal time constant [s]: the same first-order I2t model the drive runs
  /// (mean square current, fold-back at the rated current squared).
  double thermal_time_constant = 0.0;
  double i2t_limit = 0.8;  ///< of the rated current squared: stop before the drive folds back
  /// A limit cycle: the share of the command's mean square above `oscillation_cutoff` (a
  /// fourth-order Butterworth high-pass), both over an exponential window, above
  /// `oscillation_share` while the RMS above the cut-off is above `oscillation_floor` (the
  /// command's unit: below it the share is quantization and sensor noise, not a buzz) both over
  /// that window and now, for longer than the window: a step's transient passes (its high-pass
  /// energy is gone in a few milliseconds, while the windows fill), a buzz stays. "Now" is a
  /// window of one period of the cut-off: over the share's window alone a transient's energy
  /// held the RMS above the floor for ~0.4 s after it had gone, and a pulse from rest (the
  /// feedback's part of a sharp step, whose rest the feedforward carries) kept its own share
  /// there as long, and tripped.
  double oscillation_cutoff = 50.0;  ///< [Hz], below T_s's Nyquist frequency
  double oscillation_window = 0.2;   ///< [s]
  double oscillation_share = 0.0;    ///< [-] (the run file's default is 0.2)
  double oscillation_floor = 0.0;    ///< [rad/s] or [N m]
  /// The controlled quantity's error (SRPAR: F_d - F_s [N]; rotary joint: q_d - q [rad]) beyond
  /// `tracking_bound` for longer than `tracking_time` [s]: a loop that has lost its reference.
  double tracking_bound = 0.0;
  double tracking_time = 0.5;
};

/// The highest each watchdog's quantity came in a run: how far from a stop it was.
struct WatchdogPeaks {
  double current_rms = 0.0;            ///< [A]
  double i2t_load = 0.0;               ///< of the rated current squared
  double oscillation_share = 0.0;      ///< [-], where the RMS above the cut-off passed the floor
  double oscillation_rms = 0.0;        ///< [command unit] above the cut-off
  double oscillation_over_time = 0.0;  ///< longest time above the share and the floor [s]
  double tracking_error = 0.0;         ///< max |error|
  double tracking_over_time = 0.0;     ///< longest time beyond the bound [s]
  std::uint32_t tripped = 0;           ///< every watchdog that tripped (FaultFlag bits)
  std::uint64_t first_trip_cycle = 0;
};

/// Watchdogs for a loop that runs but misbehaves: a current too high for too long, the winding
/// heating toward the drive's fold-back, the command buzzing in a limit cycle, the force (or
/// position) lost. Each returns its own fault flag (supervisor.h). Plain arithmetic on the
/// cycle's values, a fixed state, no allocation: real-time safe.
class LoopWatchdogs {
 public:
  /// Bits of what tripped, as Supervisor's FaultFlag values.
  struct Flags {
    std::uint32_t current_rms, i2t, oscillation, tracking;
  };

  LoopWatchdogs(const WatchdogLimits& limits, const Flags& flags);

  /// The cycle's drive current [A] and tracking error; returns the flags tripped now.
  std::uint32_t observe(double current, double tracking_error);
  /// The command the law proposes this cycle (while it runs); returns the flags tripped now.
  std::uint32_t observe_command(double command);
  /// The command filter and the tracking timer start afresh (a restart, a reset); the current's
  /// mean square and the I2t state are the motor's and keep their values.
  void restart();

  const WatchdogPeaks& peaks() const { return peaks_; }
  /// Records what tripped at `cycle` (the supervisor's bookkeeping, stop or report).
  void record_trip(std::uint32_t flags, std::uint64_t cycle);
  double current_rms() const;
  double i2t_load() const;

 private:
  WatchdogLimits l_;
  Flags flags_;
  double current_alpha_, i2t_alpha_, oscillation_alpha_, oscillation_now_alpha_;
  double current_ms_ = 0.0, i2t_ = 0.0;
  ButterworthHighPass4 high_pass_;  ///< of the command's feedback, at oscillation_cutoff
  double high_ms_ = 0.0, total_ms_ = 0.0;
  double high_now_ms_ = 0.0;  ///< the high-passed mean square over one period of the cut-off
  std::uint64_t over_cycles_ = 0, oscillating_cycles_ = 0;
  WatchdogPeaks peaks_;
};

}  // namespace seactl::loop
