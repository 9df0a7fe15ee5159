#pragma once

#include <array>
#include <cstddef>

namespace seactl {

/// The planner's reference at one instant: position, velocity (the cascade's feedforward, Fig. 2
/// of Ghidini et al.) and acceleration.
struct TrajectorySample {
  double position = 0.0;      ///< [rad]
  double velocity = 0.0;      ///< [rad/s]
  double acceleration = 0.0;  ///< [rad/s^2]
};

/// Trapezoidal velocity profiles through a list of waypoints (Sec. 4: 0 -> 1.5708 -> 0 rad):
/// rest at waypoint 0 until `start`, then each move accelerates at `max_acceleration` to
/// `max_velocity` (or less: a triangle when the move is short), cruises, and decelerates to rest
/// at the next waypoint, where it dwells `dwell` seconds. Fixed-size storage: sampling it
/// allocates nothing.
struct TrapezoidTrajectoryParams {
  static constexpr std::size_t kMaxWaypoints = 16;
  std::array<double, kMaxWaypoints> waypoints{};  ///< [rad]
  std::size_t num_waypoints = 0;
  double max_velocity = 0.0;      ///< [rad/s], > 0
  double max_acceleration = 0.0;  ///< [rad/s^2], > 0
  double start = 0.0;             ///< [s] at rest before the first move
  double dwell = 0.0;             ///< [s] at rest after each move
};

class TrapezoidTrajectory {
 public:
  TrapezoidTrajectory() = default;
  /// Throws std::invalid_argument for fewer than 1 waypoint or a non-positive limit.
  explicit TrapezoidTrajectory(const TrapezoidTrajectoryParams& p);

  TrajectorySample sample(double t) const noexcept;
  /// When the last move ends (at rest on the last waypoint) [s].
  double end_time() const { return end_time_; }
  /// Highest velocity any move reaches [rad/s] (max_velocity unless every move is a triangle).
  double peak_velocity() const { return peak_velocity_; }
  const TrapezoidTrajectoryParams& params() const { return p_; }

 private:
  struct Move {
    double t0 = 0.0, q0 = 0.0, dir = 0.0;  ///< start time, start position, sign of the move
    double t_acc = 0.0, t_cruise = 0.0;    ///< accelerating (= decelerating) and cruising time
    double v_peak = 0.0;
  };
  TrapezoidTrajectoryParams p_;
  std::array<Move, TrapezoidTrajectoryParams::kMaxWaypoints> moves_{};
  std::size_t num_moves_ = 0;
  double end_time_ = 0.0, peak_velocity_ = 0.0;
};

}  // namespace seactl
