#include "seactl/model/trapezoid_trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace seactl {

TrapezoidTrajectory::TrapezoidTrajectory(const TrapezoidTrajectoryParams& p) : p_(p) {
  if (p.num_waypoints < 1 || p.num_waypoints > TrapezoidTrajectoryParams::kMaxWaypoints) {
    throw std::invalid_argument("TrapezoidTrajectory: 1 to 16 waypoints");
  }
  if (!(p.max_velocity > 0.0) || !(p.max_acceleration > 0.0) || !(p.start >= 0.0) ||
      !(p.dwell >= 0.0) || !std::isfinite(p.max_velocity) || !std::isfinite(p.max_acceleration)) {
    throw std::invalid_argument("TrapezoidTrajectory: positive finite limits, start, dwell >= 0");
  }
  double t = p.start;
  for (std::size_t i = 0; i + 1 < p.num_waypoints; ++i) {
    Move& m = moves_[num_moves_++];
    const double d = p.waypoints[i + 1] - p.waypoints[i];
    const double dist = std::abs(d);
    m.t0 = t;
    m.q0 = p.waypoints[i];
    m.dir = d >= 0.0 ? 1.0 : -1.0;
    const double a = p.max_acceleration;
    // A trapezoid if the move is long enough to reach max_velocity, else a triangle.
    if (dist >= p.max_velocity * p.max_velocity / a) {
      m.v_peak = p.max_velocity;
      m.t_acc = p.max_velocity / a;
      m.t_cruise = (dist - p.max_velocity * m.t_acc) / p.max_velocity;
    } else {
      m.v_peak = std::sqrt(dist * a);
      m.t_acc = m.v_peak / a;
      m.t_cruise = 0.0;
    }
    peak_velocity_ = std::max(peak_velocity_, m.v_peak);
    t += 2.0 * m.t_acc + m.t_cruise + p.dwell;
  }
  end_time_ = num_moves_ > 0 ? t - p.dwell : p.start;
}

TrajectorySample TrapezoidTrajectory::sample(double t) const noexcept {
  TrajectorySample s;
  s.position = p_.waypoints[0];
  const double a = p_.max_acceleration;
  for (std::size_t i = 0; i < num_moves_; ++i) {
    const Move& m = moves_[i];
    if (t < m.t0) break;  // at rest where the previous move ended
    const double tau = t - m.t0;
    const double t1 = m.t_acc, t2 = m.t_acc + m.t_cruise, t3 = 2.0 * m.t_acc + m.t_cruise;
    const double d1 = 0.5 * a * t1 * t1, d2 = d1 + m.v_peak * m.t_cruise;
    double d = 0.0, v = 0.0, acc = 0.0;
    if (tau < t1) {
      d = 0.5 * a * tau * tau;
      v = a * tau;
      acc = a;
    } else if (tau < t2) {
      d = d1 + m.v_peak * (tau - t1);
      v = m.v_peak;
    } else if (tau < t3) {
      const double r = tau - t2;
      d = d2 + m.v_peak * r - 0.5 * a * r * r;
      v = m.v_peak - a * r;
      acc = -a;
    } else {  // arrived: the waypoint exactly, whatever the rounding of the phases
      s.position = p_.waypoints[i + 1];
      s.velocity = 0.0;
      s.acceleration = 0.0;
      continue;
    }
    s.position = m.q0 + m.dir * d;
    s.velocity = m.dir * v;
    s.acceleration = m.dir * acc;
  }
  return s;
}

}  // namespace seactl
