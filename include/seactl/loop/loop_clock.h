#pragma once

#include <cstdint>

namespace seactl::loop {

/// Time source of the fixed-rate loop, in nanoseconds.
class LoopClock {
 public:
  virtual ~LoopClock() = default;
  virtual std::int64_t now() = 0;
  /// Sleeps until the absolute time `t` (returns at once if it has passed).
  virtual void sleep_until(std::int64_t t) = 0;
};

/// CLOCK_MONOTONIC with clock_nanosleep(TIMER_ABSTIME): absolute deadlines, no drift.
class MonotonicClock final : public LoopClock {
 public:
  std::int64_t now() override;
  void sleep_until(std::int64_t t) override;
};

/// Simulated time: sleeping jumps to the deadline, so the loop runs as fast as the CPU allows
/// and, with nothing else nondeterministic, gives bit-identical results run after run.
class SimulatedClock final : public LoopClock {
 public:
  std::int64_t now() override { return t_; }
  void sleep_until(std::int64_t t) override {
    if (t > t_) t_ = t;
  }
  /// Tests: model compute time by advancing the clock.
  void advance(std::int64_t dt) { t_ += dt; }

 private:
  std::int64_t t_ = 0;
};

}  // namespace seactl::loop
