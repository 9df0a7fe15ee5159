#pragma once

#include <complex>
#include <functional>
#include <vector>

#include "seactl/control/sea_tuning_rules.h"
#include "seactl/model/rotary_joint_transfer_function.h"

namespace seactl {

/// How the loop is closed: the continuous loop of the paper, or the rig's, sampled at T_s with
/// a zero-order hold, the velocity from backward differences of the motor encoder through the
/// estimator's first-order filter, the cascade's discretization (forward-Euler integrator,
/// backward-Euler derivative filter) and `delay_samples` samples of delay on the command.
struct LoopSampling {
  bool sampled = false;
  double sample_time = 0.0;      ///< T_s [s]
  int delay_samples = 0;         ///< e.g. 1: the command applied at the next cycle
  double velocity_cutoff = 0.0;  ///< [Hz] of the velocity filter (0: none)
};

/// Inner loop (Eq. 11's L_v): the PI of Eq. 9 on Eq. 2's motor velocity per torque, at w [rad/s].
std::complex<double> velocity_loop(const RotaryJointLinearModel& m, const CascadeGains& g, double w,
                                   const LoopSampling& s = {});
/// Outer loop (Eq. 15's L_p): the PD of Eq. 13 on the closed inner loop times link position per
/// motor velocity, (h s + k) / (s (J_l s^2 + h s + k)), at w [rad/s].
std::complex<double> position_loop(const RotaryJointLinearModel& m, const CascadeGains& g, double w,
                                   const LoopSampling& s = {});

/// The whole cascade's tracking (Fig. 2), q / q_d at w [rad/s]: the PD on e_q plus the planner's
/// velocity feedforward d q_d (its analytic rate, jw q_d at a line), the PI on the measured motor
/// velocity, both loops closed. Sampled (`s.sampled`), it is the rig's exactly, for the linear
/// plant: torque held over each sample (ZOH of Eq. 2 and Eq. 3), q and theta read at the samples,
/// the velocity measured as velocity_loop() has it, the command `delay_samples` late:
///   tau = PI z^-d (PD (q_d - G_q tau) + jw q_d - G_v tau)
///   =>  q / q_d = G_q PI z^-d (PD + jw) / (1 + PI z^-d (PD G_q + G_v)).
/// What `seactl verify` on the rotary joint holds the measured loop against.
std::complex<double> position_tracking(const RotaryJointLinearModel& m, const CascadeGains& g,
                                       double w, const LoopSampling& s = {});

/// What a frequency sweep of a loop transfer function L(jw) says about it.
struct LoopMargins {
  std::vector<double> crossovers;  ///< every w where |L| crosses 1 [rad/s], increasing
  double phase_margin_deg = 0.0;   ///< the smallest over the crossovers (Sec. 3.1)
  double max_sensitivity = 0.0;    ///< Ms = max |1 / (1 + L)|
  double ms_frequency = 0.0;       ///< where Ms is reached [rad/s]
  double highest_crossover() const { return crossovers.empty() ? 0.0 : crossovers.back(); }
};

/// Sweeps L over `points` log-spaced frequencies in [w_lo, w_hi]; crossings are interpolated in
/// log |L| against log w. Not for the real-time thread (it allocates).
LoopMargins sweep_loop(const std::function<std::complex<double>(double)>& loop, double w_lo,
                       double w_hi, int points);

/// The robustness of the cascade the rules give for one joint: both loops, continuous (the
/// paper's design) and as the rig closes them (`sampling`).
struct CascadeRobustness {
  TuningStatus status = TuningStatus::kOk;
  CascadeGains gains;
  LoopMargins inner, outer;                  ///< continuous
  LoopMargins inner_sampled, outer_sampled;  ///< sampled, delayed, filtered
};
CascadeRobustness analyse_cascade(const RotaryJointLinearModel& m, int velocity_crossover,
                                  const LoopSampling& sampling);

/// One point of the tuning rules' box, in reduced units (J_m = k = 1), continuous loops.
struct BoxPoint {
  double link_inertia = 0.0, motor_friction = 0.0, spring_damping = 0.0;  ///< hatted
  double inner_ms = 0.0, outer_ms = 0.0;
  double inner_crossover = 0.0, outer_crossover = 0.0;  ///< highest, [w-hat]
};
/// The box on an n x n x n grid (J_l-hat in [0.5, 2], f_m-hat and h-hat in [0, 0.5]).
std::vector<BoxPoint> sweep_tuning_box(int velocity_crossover, int n);

}  // namespace seactl
