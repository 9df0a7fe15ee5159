#pragma once

#include <array>
#include <string>
#include <vector>

#include "seactl/config/run_config.h"

namespace seactl::apps {

/// A closed-loop run of the SRPAR against its simulated plant, sample by sample.
struct SrparTrace {
  std::vector<double> t, force_reference, force, true_force, ankle_angle, ankle_velocity,
      desired_angle, desired_velocity, command;
  std::vector<int> plant_mode, controller_mode;
  std::uint64_t command_limited = 0;
  std::uint64_t reference_limited = 0;
  std::uint64_t current_limited = 0;
  bool completed = false;
  std::string stop_reason;
};

/// Runs `rc` (an SRPAR run file with a closed-loop controller) on the simulated clock.
SrparTrace run_srpar_closed_loop(const config::RunConfig& rc);

/// Eq. 55: e_qc = (1/N) sum |F_d - F_s| / max{F_d} * 100 % over samples [begin, end).
double normalized_mean_error(const SrparTrace& tr, std::size_t begin, std::size_t end);

/// 10-90 % rise time of the measured force after a reference step at sample `at` [s]; NaN if
/// it never gets there before sample `until`.
double rise_time(const SrparTrace& tr, std::size_t at, std::size_t until);

/// The paper's force-step test (Sec. 4.1): 100, 0, -100 N over 8 s in one mode.
struct ForceStepReport {
  std::string controller;
  OperationMode mode;
  double e_qc = 0.0;                   ///< [%], Eq. 55
  std::array<double, 3> rise_times{};  ///< [s], at the 0->100, 100->0, 0->-100 steps
  double max_abs_force = 0.0;
  SrparTrace trace;
};
ForceStepReport experiment_force_steps(config::RunConfig base, const std::string& controller,
                                       OperationMode mode);

/// Resistive for 15 s, then passive (Fig. 7), under a 50 N 0.2 Hz sinusoidal force reference,
/// the detector choosing the gain row.
struct MarkovSwitchReport {
  std::string controller;
  double e_qc_resistive = 0.0, e_qc_passive = 0.0;  ///< over the last 10 s of each phase
  double max_error_after_jump = 0.0;                ///< max |F_d - F_s| in the 2 s after it
  double max_error_before_jump = 0.0;               ///< the same in the 2 s before
  double detection_delay = 0.0;  ///< first passive decision after the jump [s] (NaN if none)
  SrparTrace trace;
};
MarkovSwitchReport experiment_markov_switch(config::RunConfig base, const std::string& controller);

/// The same force reference for 30 s while the simulated user jumps at random by the Markov
/// chain of Eq. 36, one transition every `period` seconds from resistive (seeded: reproducible).
struct RandomSwitchReport {
  std::string controller;
  double e_qc = 0.0;           ///< [%] over the whole run
  double max_abs_error = 0.0;  ///< [N]
  std::uint64_t jumps = 0;     ///< mode changes of the simulated user
  std::uint64_t detector_jumps = 0;
  SrparTrace trace;
};
RandomSwitchReport experiment_random_switching(config::RunConfig base,
                                               const std::string& controller, double period,
                                               std::uint64_t seed);

/// Impedance control (Sec. 4.2): resistive 10 s then passive 10 s, a 0.2 rad 0.25 Hz ankle
/// trajectory;
/// K_r and B_r by Eqs. 56-58 for each phase.
struct ImpedanceReport {
  std::string controller;
  double kv = 0.0, bv = 0.0;
  std::array<double, 2> kr{}, br{}, e_kv{}, e_bv{};  ///< [resistive, passive]
  std::array<double, 2> rms_angle_error{}, rms_velocity_error{};
  SrparTrace trace;
};
ImpedanceReport experiment_impedance(config::RunConfig base, const std::string& controller,
                                     double bv);

}  // namespace seactl::apps
