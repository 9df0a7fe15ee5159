#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>

#include "seactl/config/run_config.h"
#include "seactl/experiments/srpar_trace.h"
#include "seactl/run/run_session.h"

namespace seactl::experiments {

/// The paper's closed-loop SRPAR experiments. Each is a run configuration (made from a base
/// run file: its platform, patient, controller and sensors) plus a metric on the recorded
/// trace, and runs through the same run session and supervised rig loop as `seactl run`, on the
/// simulated clock. For a given seed a run is deterministic.

/// A run of `rc` on its backend, recorded. `hooks` adds observers or a backend decorator.
struct SrparRun {
  run::RunSummary run;
  SrparTrace trace;
  bool completed() const { return run.outcome == run::RunOutcome::kCompleted; }
};
SrparRun record_srpar_run(const config::RunConfig& rc, const run::RunHooks& hooks = {});

/// What every experiment's run file gets: on the simulated plant the simulated clock (as fast
/// as the CPU allows, bit-identical), on a drive (backend epos) the run file's own (a rig's is
/// real time: a lock-step clock there runs the loop at the bus's pace, not at its rate, while
/// the drive's own loops keep theirs); and the telemetry log, if the base writes one to a file,
/// renamed to build/experiment_<name>.lcmlog.
void prepare_experiment(config::RunConfig& rc, const std::string& name);

/// Eq. 55: e_qc = (1/N) sum |F_d - F_s| / max{F_d} * 100 % over samples [begin, end).
double normalized_mean_error(const SrparTrace& tr, std::size_t begin, std::size_t end);

/// 10-90 % rise time of the measured force after a reference step at sample `at` [s]; NaN if
/// it never gets there before sample `until`. The step is from the reference before `at` to its
/// value at `until - 1` (a blended step's end), starting at its first change at or after `at`.
double rise_time(const SrparTrace& tr, std::size_t at, std::size_t until);
/// How far the force goes beyond that step's final value, in % of its height, over [at, until)
/// (0 if it never does): the true force where the trace has it (a simulated plant), else the
/// measured one.
double overshoot(const SrparTrace& tr, std::size_t at, std::size_t until);

/// The paper's force-step test (Sec. 4.1): 100, 0, -100 N over 8 s in one mode, or (Fig. 6C)
/// with the user resistive for 4 s, then passive, the detector choosing the gain row.
struct ForceStepOptions {
  /// Each step blended over this time (SignalProfile::transition_time) [s]: the product's
  /// reference by default; 0 for the paper's sharp steps.
  double transition_time = config::kReferenceStepTransition;
};
struct ForceStepReport : SrparRun {
  OperationMode mode = OperationMode::kFixed;
  bool switched = false;               ///< resistive -> passive at 4 s (mode: kPassive)
  double transition_time = 0.0;        ///< [s], the steps' blend
  double e_qc = 0.0;                   ///< [%], Eq. 55
  std::array<double, 3> rise_times{};  ///< [s], at the 0->100, 100->0, 0->-100 steps
  /// [%] of each step's height: how far F_s goes beyond the step's own value (100, 0, -100 N;
  /// 0 if never).
  std::array<double, 3> overshoots{};
  double max_abs_force = 0.0;
  /// The prescription's virtual wall at its largest [N m]: where it is not 0, the ankle went
  /// past the wall's edge and the wall took force off the reference (the steps' end values
  /// are then the wall's, not the steps').
  double max_abs_wall_torque = 0.0;
};
config::RunConfig force_steps_config(config::RunConfig base, OperationMode mode,
                                     const ForceStepOptions& options = {});
ForceStepReport experiment_force_steps(const config::RunConfig& base, OperationMode mode,
                                       const ForceStepOptions& options = {},
                                       const run::RunHooks& hooks = {});
config::RunConfig force_steps_switch_config(config::RunConfig base,
                                            const ForceStepOptions& options = {});
ForceStepReport experiment_force_steps_switch(const config::RunConfig& base,
                                              const ForceStepOptions& options = {},
                                              const run::RunHooks& hooks = {});

/// Resistive for 15 s, then passive (Fig. 7), under a 50 N 0.2 Hz sinusoidal force reference,
/// the detector choosing the gain row.
struct MarkovSwitchReport : SrparRun {
  double e_qc_resistive = 0.0, e_qc_passive = 0.0;  ///< over the last 10 s of each phase
  double max_error_after_jump = 0.0;                ///< max |F_d - F_s| in the 2 s after it
  double max_error_before_jump = 0.0;               ///< the same in the 2 s before
  double detection_delay = 0.0;  ///< first passive decision after the jump [s] (NaN if none)
};
config::RunConfig markov_switch_config(config::RunConfig base);
MarkovSwitchReport experiment_markov_switch(const config::RunConfig& base,
                                            const run::RunHooks& hooks = {});

/// The same force reference for 30 s while the simulated user jumps at random by the Markov
/// chain of Eq. 36, one transition every `period` seconds from resistive (seeded: reproducible).
struct RandomSwitchReport : SrparRun {
  double e_qc = 0.0;           ///< [%] over the whole run
  double max_abs_error = 0.0;  ///< [N]
  std::uint64_t jumps = 0;     ///< mode changes of the simulated user
  std::uint64_t detector_jumps = 0;
};
config::RunConfig random_switching_config(config::RunConfig base, double period,
                                          std::uint64_t seed);
RandomSwitchReport experiment_random_switching(const config::RunConfig& base, double period,
                                               std::uint64_t seed, const run::RunHooks& hooks = {});

/// Impedance control (Sec. 4.2): resistive 10 s then passive 10 s, a 0.2 rad 0.25 Hz ankle
/// trajectory; K_r and B_r by Eqs. 56-58 for each phase.
struct ImpedanceReport : SrparRun {
  double kv = 0.0, bv = 0.0;
  /// [resistive, passive]; NaN for a phase the run did not record to its end (a stopped run
  /// measures nothing it did not see whole).
  std::array<double, 2> kr = nan2(), br = nan2(), e_kv = nan2(), e_bv = nan2();
  std::array<double, 2> rms_angle_error = nan2(), rms_velocity_error = nan2();

 private:
  static constexpr std::array<double, 2> nan2() {
    return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  }
};
config::RunConfig impedance_config(config::RunConfig base, double bv);
ImpedanceReport experiment_impedance(const config::RunConfig& base, double bv,
                                     const run::RunHooks& hooks = {});

}  // namespace seactl::experiments
