#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "seactl/loop/loop_observer.h"

namespace seactl::experiments {

/// A closed-loop SRPAR run, sample by sample: every cycle whose command was the controller's.
struct SrparTrace {
  std::vector<double> t, force_reference, force, true_force, ankle_angle, ankle_velocity,
      desired_angle, desired_velocity, command, wall_torque;
  std::vector<int> plant_mode, controller_mode;
  std::uint64_t command_limited = 0;        ///< the force law at M_u
  std::uint64_t reference_limited = 0;      ///< the outer law at its torque limit
  std::uint64_t current_limited = 0;        ///< ground truth: the drive at its current limit
  std::uint64_t voltage_limited = 0;        ///< ground truth: the drive's voltage at the supply
  std::uint64_t setpoint_rate_limited = 0;  ///< ground truth: the profile acceleration bound
  double max_i2t_load = 0.0;                ///< ground truth: the drive's I2t state at its highest
  bool has_ground_truth = false;            ///< the counts above mean something (a simulator)
  std::uint64_t drive_limited = 0;          ///< the drive reported the command beyond its own limit
  double max_abs_current = 0.0;             ///< as the drive reported it [A]
  double max_abs_wall_torque = 0.0;         ///< the prescription's virtual wall [N m]
  std::uint64_t dropped = 0;                ///< samples beyond the capacity (none if sized right)

  std::size_t size() const { return t.size(); }
};

/// One of the trace's signals (`field`, one of its vectors) placed at its cycle: sample k of
/// the result is the value recorded at t = k T_s, for k < n; 0 where no controlled cycle was
/// recorded (before the first). The line analysis wants sample k at k T_s; the trace holds the
/// controlled cycles only. Not for the loop's thread (it allocates).
std::vector<double> at_cycles(const SrparTrace& trace, const std::vector<double>& field,
                              std::size_t n, double sample_time);

/// Records an SrparTrace from the loop's cycles. The vectors are reserved for `capacity`
/// samples at construction and never grow, so on_cycle() allocates nothing; samples beyond it
/// are counted in `dropped`. The true force and the patient's mode come from the backend's
/// ground truth (NaN and 0 without one).
class SrparTraceRecorder final : public loop::LoopObserver {
 public:
  SrparTraceRecorder(std::size_t capacity, double sample_time);
  void on_cycle(const loop::CycleRecord& r) noexcept override;
  const SrparTrace& trace() const { return trace_; }
  SrparTrace& trace() { return trace_; }

 private:
  std::size_t capacity_;
  double ts_;
  SrparTrace trace_;
};

}  // namespace seactl::experiments
