#pragma once
// What the supervisor tests on the supervisor alone build on: device limits round enough to read
// (symmetric +-1 rad, 100 command units, 200 rad/s, 1000 N; the watchdogs off, they are
// watchdog_test's; a compliant stop available), and the observation of a cycle in which every
// sensor brought a new sample.
#include <cstdint>

#include "seactl/loop/supervisor.h"

namespace seactl::test {

inline loop::SupervisorLimits unit_limits() {
  loop::SupervisorLimits l;
  l.command = 100.0;
  l.angle_lower = -1.0;
  l.angle_upper = 1.0;
  l.motor_speed = 200.0;
  l.spring_force = 1000.0;
  l.standstill_velocity = 1.0;
  l.watchdogs.sample_time = 0.001;
  l.watchdogs.stop = false;
  l.compliant.available = true;
  return l;
}

/// Cycle k: the encoder and the drive each with a new sample (their counters at k + 1).
inline loop::SupervisorObservation fresh_observation(std::uint64_t k) {
  loop::SupervisorObservation o;
  o.encoder_sample = o.drive.sample = k + 1;
  return o;
}

}  // namespace seactl::test
