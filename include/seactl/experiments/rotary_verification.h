#pragma once

#include <complex>
#include <string>
#include <vector>

#include "seactl/config/run_config.h"
#include "seactl/control/sea_loop_analysis.h"
#include "seactl/experiments/verified_line.h"
#include "seactl/identification/multisine.h"
#include "seactl/run/run_session.h"

namespace seactl::experiments {

/// `seactl verify` on the rotary joint (issue 21, item 3): the cascade's tracking q / q_d
/// measured in closed loop against what the joint's files predict. A small periodic multisine
/// on the position reference about the trajectory's first waypoint, its rate the planner's
/// velocity feedforward as in every run; q read by the link encoder at each line (whole periods,
/// the periods' spread its standard error).
///
/// The prediction. The joint has 0.015 rad of backlash (Sec. 4, "around 1 deg"), and with no
/// load torque the spring crosses it at every reversal of the link's acceleration (a weight on
/// the link, `preload`, holds it shut: the report's spring torque says whether it did). A small
/// signal alone cannot avoid it: at the link's antiresonance (5 Hz with the 0.5 kg disk) a line of
/// 10 N m moves the link 6 mrad, less than the gap's half-width. There the tuning rules' linear
/// model (position_tracking()) misses the measured loop by 15 dB (measured, the shipped
/// joint), while on a joint without backlash and friction it is exact to 0.07 dB. So the
/// verdict is against the same run on the joint as its files describe it (the payload file's
/// J_l, the joint file's motor, spring, backlash and Coulomb friction), simulated with the
/// command as late as the backend's (rotary_model_config()); the linear model's distance is
/// reported beside it. A payload that is not the file's moves the antiresonance, a backlash or a
/// friction that is not the file's changes the loop's damping, and the two part.
struct RotaryVerificationOptions {
  /// 24 asked lines (19 distinct bins) over 0.25-20 Hz, each asking the same speed (amplitude
  /// ~ 1 / f), 0.015 rad rms: from below the outer loop's 0.66 Hz crossover to above the inner
  /// loop's 13.8 Hz and the antiresonance; 17.4 N m at most on the shipped joint, under half of
  /// its 40. Eight periods (41 s): the backlash scatters the lines from period to period, and
  /// four left the no-payload link (-12 % J_l) inside three standard errors.
  identification::MultisineDesign excitation{4.096, 0.25, 20.0, 24, 0.015, 8, 5, 1.0};
  double rest_time = 0.5;  ///< [s] at the waypoint before the excitation's fade-in
  /// What may differ at a line up to `compare_to_hz`: the magnitude by this many dB and the
  /// phase by this many degrees, each beyond three of the line's standard errors.
  double gain_tolerance_db = 1.5;
  double phase_tolerance_deg = 15.0;
  double compare_to_hz = 20.0;
  /// The small-signal check, as identify's: |tau| below this share of the joint's max_torque,
  /// the I2t watchdog's load below i2t_limit, the PI never at its torque limit.
  double torque_share = 0.5;
  double i2t_limit = 0.3;
  /// [N m] The constant torque that the rig's preload applies to the link (a weight on a cord
  /// wound on a drum on the link: m g r), positive in the direction of q; 0: none. The spring
  /// then carries it on one side of the backlash's gap, and a small signal whose J_l q'' stays
  /// below it never crosses the gap. The prediction carries it too. Its magnitude below the
  /// torque_share of max_torque (the excitation's torque adds to it).
  double preload = 0.0;
  /// [N m] How far the preload the drive holds (minus its mean torque over the measured
  /// periods) may be from `preload`: 4 times the largest Coulomb-friction bias measured on the
  /// simulated joint (0.12 N m), a tenth of the 5 N m the joint's excitation needs.
  double preload_tolerance = 0.5;
  LineTolerance tolerance() const {
    return {gain_tolerance_db, phase_tolerance_deg, compare_to_hz};
  }
};

struct RotaryVerificationReport {
  run::RunSummary run;
  std::string payload;        ///< the run file's payload (its name)
  double link_inertia = 0.0;  ///< J_l the prediction is for (the file's) [kg m^2]
  CascadeGains gains;         ///< the gains the run used and the prediction has
  LoopSampling sampling;      ///< as the prediction closes the loops
  /// Each line measured beside the prediction: the same run on the joint as its file describes
  /// it (the file's payload, backlash and Coulomb friction), simulated.
  std::vector<VerifiedLine> lines;
  /// The tuning rules' linear model at each line (position_tracking(), sampled): what the
  /// backlash and the friction take the joint away from; and the largest differences of the
  /// measured lines from it, as figures (no verdict).
  std::vector<std::complex<double>> linear;
  double linear_gain_error_db = 0.0, linear_phase_error_deg = 0.0;
  /// The same with the motor's Coulomb friction as the viscous friction it is equivalent to at
  /// the measured speed (f_m + C_m sqrt(2 / pi) / sigma, sigma the motor speed's rms over the
  /// measured periods: Booton's random-input gain of a relay): how much of the linear model's
  /// distance is the friction. [rad/s], [N m s/rad], [dB], [deg].
  double motor_speed_rms = 0.0, equivalent_friction = 0.0;
  double equivalent_gain_error_db = 0.0, equivalent_phase_error_deg = 0.0;
  double backlash = 0.0, coulomb_friction = 0.0;  ///< the joint file's [rad], [N m]
  double peak_torque = 0.0, torque_limit = 0.0, i2t_peak = 0.0;
  /// The torque across the spring over a measured period, from the link's equation (Eq. 1 with
  /// a load: J_l q'' = tau_ext - tau_s): tau_s = the measured preload - J_l q'', q'' the excited
  /// lines of the link encoder's q (excited_waveform()), J_l the prediction's [N m]. Where its
  /// range holds 0, the spring's torque changes sign and the link crosses the backlash's gap.
  /// The measured preload is minus the drive's mean torque over the measured periods.
  double preload = 0.0, measured_preload = 0.0;
  double spring_torque_min = 0.0, spring_torque_max = 0.0;
  bool crosses_gap() const { return spring_torque_min <= 0.0 && spring_torque_max >= 0.0; }
  double torque_limit_fraction = 0.0;  ///< share of cycles with the PI at its torque limit
  /// The link's rms at the bins no line excites: the loop's noise and distortion (the
  /// backlash's and the friction's) [rad].
  double tracking_noise = 0.0;
  /// The largest |q / q_d| measured and predicted [dB], and where the measured one is [Hz].
  double measured_peak_db = 0.0, predicted_peak_db = 0.0, peak_frequency_hz = 0.0;
  double worst_gain_excess_db = 0.0, worst_phase_excess_deg = 0.0;  ///< <= 0: within
  double worst_gain_hz = 0.0, worst_phase_hz = 0.0;
  bool pass = false;
  std::string why;  ///< empty if pass; else what differs, in words
  bool completed() const { return run.outcome == run::RunOutcome::kCompleted; }
};

/// The run: the run file's joint, payload, gains, backend, clock and supervisor; no payload
/// change; the reference the multisine about the trajectory's first waypoint. Throws
/// std::invalid_argument if `base` is not a rotary cascade run.
config::RunConfig rotary_verification_config(const config::RunConfig& base,
                                             const RotaryVerificationOptions& o);

/// The loop's sampling as the backend closes it: the sample time, the estimator's velocity
/// filter, and the command's delay (the simulator's command and measurement delays as its run
/// file sets them; one sample on the EPOS, whose RPDO a SYNC applies at the next one).
LoopSampling rotary_loop_sampling(const config::RunConfig& rc);

/// The run `rc` on the joint its run file describes: the simulator with the file's payload,
/// the joint file's backlash and Coulomb friction (on where the file gives them), the encoders'
/// counts, the preload as its only external torque, the command rotary_loop_sampling()'s samples
/// late, on the simulated clock without telemetry. What verify_rotary() predicts the loop from.
config::RunConfig rotary_model_config(const config::RunConfig& rc, double preload = 0.0);

RotaryVerificationReport verify_rotary(const config::RunConfig& base,
                                       const RotaryVerificationOptions& o = {},
                                       const run::RunHooks& hooks = {});

/// The verification as a file (`kind: seactl_verification`, `rig: fourbythree_joint`): the
/// verdict and every line measured beside its prediction.
std::string rotary_verification_yaml(const RotaryVerificationReport& r,
                                     const config::RunConfig& base,
                                     const RotaryVerificationOptions& o);

}  // namespace seactl::experiments
