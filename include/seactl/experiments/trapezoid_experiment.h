#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "seactl/config/run_config.h"
#include "seactl/loop/loop_observer.h"
#include "seactl/run/run_session.h"

namespace seactl::experiments {

/// The figures of Table 12 of Ghidini et al. and what a drive engineer reads beside them, over
/// the cycles the cascade controlled.
struct TrapezoidFigures {
  std::uint64_t cycles = 0;
  double mean_abs_position_error = 0.0;       ///< |e|_p: q_d - q, link encoder [rad]
  double mean_abs_velocity_error = 0.0;       ///< |e|_v: d theta_sp - d theta, estimated [rad/s]
  double control_effort = 0.0;                ///< c_e = (1/T) int |d tau| = mean |tau_k - tau_k-1|
  double true_mean_abs_position_error = 0.0;  ///< q_d - q, true link angle (simulator)
  double max_abs_position_error = 0.0;        ///< [rad], link encoder
  double rms_torque = 0.0, max_abs_torque = 0.0;  ///< [N m]
  double torque_limit_fraction = 0.0;  ///< share of cycles with the PI at its torque limit
};

/// An observer of the loop that accumulates TrapezoidFigures. Arithmetic only (real-time safe).
class TrapezoidMetrics final : public loop::LoopObserver {
 public:
  void on_cycle(const loop::CycleRecord& r) noexcept override;
  TrapezoidFigures figures() const;

 private:
  TrapezoidFigures f_;
  double sum_ep_ = 0.0, sum_ev_ = 0.0, sum_dtau_ = 0.0, sum_true_ep_ = 0.0, sum_tau2_ = 0.0;
  std::uint64_t limited_ = 0, truth_cycles_ = 0;
  double last_tau_ = 0.0;
  bool have_last_ = false;
};

/// What bound in a rotary run that must stay small (identify, verify), in words joined by "; ":
/// |tau| above `torque_share` of the joint's `max_torque`, the I2t watchdog's load above
/// `i2t_limit`, the PI at its torque limit. Empty if none did.
std::string rotary_limits_bound(const TrapezoidFigures& f, double i2t, double max_torque,
                                double torque_share, double i2t_limit);

/// Sec. 4's experiment: the trapezoid 0 -> 1.5708 -> 0 rad on the simulated joint with one disk
/// payload of Table 11, the gains scheduled for it or frozen at the no-payload value.
struct TrapezoidReport {
  run::RunSummary run;
  TrapezoidFigures figures;
  std::string payload;             ///< the payload's name
  double link_inertia = 0.0;       ///< J_l of the run [kg m^2]
  double gain_link_inertia = 0.0;  ///< J_l the gains were computed for [kg m^2]
  bool frozen = false;
  bool completed() const { return run.outcome == run::RunOutcome::kCompleted; }
};

/// The trapezoid run made from a rotary cascade base run: its payload replaced by `payload`
/// (nullopt: the base's), no payload changes, the gains scheduled or frozen, the run as long as
/// the trapezoid plus 0.5 s. Throws config::ConfigError if the payload file is bad or outside
/// the tuning rules' box, std::invalid_argument if `base` is not a rotary cascade run.
config::RunConfig trapezoid_config(config::RunConfig base,
                                   const std::optional<std::filesystem::path>& payload,
                                   bool frozen);
TrapezoidReport experiment_trapezoid(const config::RunConfig& base,
                                     const std::optional<std::filesystem::path>& payload,
                                     bool frozen, const run::RunHooks& hooks = {});

}  // namespace seactl::experiments
