// The watchdogs of a loop that misbehaves (loop_watchdogs.h), on signals whose answer is known
// in closed form: the time an exponential window takes to cross a level, a buzz against a step.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <utility>

#include "seactl/loop/loop_watchdogs.h"
#include "seactl/loop/supervisor.h"

namespace seactl::loop {
namespace {

constexpr double kTs = 0.001;
constexpr LoopWatchdogs::Flags kFlags{kFaultCurrentRms, kFaultI2t, kFaultOscillation,
                                      kFaultTracking};

WatchdogLimits limits() {
  WatchdogLimits l;
  l.sample_time = kTs;
  l.rated_current = 5.77;
  l.current_window = 0.5;
  l.thermal_time_constant = 41.6;
  l.i2t_limit = 0.8;
  l.oscillation_cutoff = 50.0;
  l.oscillation_window = 0.2;
  l.oscillation_share = 0.2;
  l.oscillation_floor = 5.0;
  l.tracking_bound = 100.0;
  l.tracking_time = 0.5;
  return l;
}

/// Cycles until `flag` trips for a held current `i` (and no tracking error); -1: never in `n`.
long cycles_to_trip(const WatchdogLimits& l, double i, std::uint32_t flag, long n) {
  LoopWatchdogs w(l, kFlags);
  for (long k = 1; k <= n; ++k) {
    if (w.observe(i, 0.0) & flag) return k;
  }
  return -1;
}

TEST(Watchdogs, CurrentRmsTripsWhenTheWindowCrossesTheRatedCurrentEitherSign) {
  // A held current I from rest: m(k) = I^2 (1 - e^(-k T_s / tau)) crosses I_r^2 at
  // t = -tau ln(1 - (I_r / I)^2); for 12.4 A (the buzzing H-infinity run's RMS) 122 ms.
  const WatchdogLimits l = limits();
  for (double i : {12.4, -12.4, 8.0, -20.0}) {
    const double t = -l.current_window * std::log(1.0 - std::pow(l.rated_current / i, 2));
    const long k = cycles_to_trip(l, i, kFaultCurrentRms, 5000);
    EXPECT_NEAR(static_cast<double>(k) * kTs, t, kTs) << i << " A";
  }
  // At the rated current (and just under it, of either sign) never.
  EXPECT_EQ(cycles_to_trip(l, 5.76, kFaultCurrentRms, 20000), -1);
  EXPECT_EQ(cycles_to_trip(l, -5.76, kFaultCurrentRms, 20000), -1);
}

TEST(Watchdogs, I2tTripsBelowTheDrivesFoldBack) {
  // The drive's first-order model: load(t) = (I / I_r)^2 (1 - e^(-t / tau_th)) reaches the
  // limit 0.8 at t = -tau_th ln(1 - 0.8 (I_r / I)^2): 7.9 s for 12.4 A, before the fold-back
  // at 1 (10.3 s).
  WatchdogLimits l = limits();
  l.current_window = 0.0;  // the RMS watchdog off: this one alone
  for (double i : {12.4, -12.4}) {
    const double t = -l.thermal_time_constant * std::log(1.0 - 0.8 * std::pow(5.77 / i, 2));
    const long k = cycles_to_trip(l, i, kFaultI2t, 20000);
    EXPECT_NEAR(static_cast<double>(k) * kTs, t, 2.0 * kTs) << i << " A";
    const double fold_back = -l.thermal_time_constant * std::log(1.0 - std::pow(5.77 / i, 2));
    EXPECT_LT(t, fold_back - 2.0);
  }
  // A current whose square stays below 0.8 I_r^2 never trips, however long.
  EXPECT_EQ(cycles_to_trip(l, 0.89 * 5.77, kFaultI2t, 400000), -1);
}

/// Cycles until the oscillation watchdog trips on u(t), or -1 within n.
template <typename F>
long oscillation_trip(const WatchdogLimits& l, F u, long n) {
  LoopWatchdogs w(l, kFlags);
  for (long k = 0; k < n; ++k) {
    if (w.observe_command(u(static_cast<double>(k) * kTs)) & kFaultOscillation) return k;
  }
  return -1;
}

TEST(Watchdogs, ABuzzTripsAStepOrASlowSineDoesNot) {
  const WatchdogLimits l = limits();
  // A 56 Hz limit cycle of 30 rad/s on a 10 rad/s mean, either sign (the rig design's on a
  // stiffer spring): mean square 100 + 450, of which the high-pass passes |H(56 Hz)|^2 = 0.61
  // of the 450: a share of 50 %, above 20 %. It trips once above the share for the window
  // (0.2 s), after the windows have filled: well within a second.
  for (double sign : {1.0, -1.0}) {
    const long k = oscillation_trip(
        l,
        [&](double t) {
          return sign * (10.0 + 30.0 * std::sin(2.0 * std::numbers::pi * 56.0 * t));
        },
        5000);
    EXPECT_GT(k, 200) << sign;   // never before the window's persistence
    EXPECT_LT(k, 1000) << sign;  // the bound: within 1 s of the onset
  }
  // A step of 200 rad/s from rest: its high-pass transient dies in a few milliseconds.
  EXPECT_EQ(oscillation_trip(
                l, [](double t) { return t > 0.1 ? 200.0 : 0.0; }, 3000),
            -1);
  EXPECT_EQ(oscillation_trip(
                l, [](double t) { return t > 0.1 ? -200.0 : 0.0; }, 3000),
            -1);
  // A pulse from rest, 150 rad/s decaying in 5 ms or 300 rad/s in 10 ms, on 1 rad/s of
  // jitter: a sharp force step's feedback (its rest is the feedforward's). Over the share's
  // window its energy held the RMS above the floor for ~0.4 s after it had gone, with its own
  // share frozen in the two windows' ratio, and it tripped after 0.3 / 0.63 s; the floor now
  // reads the RMS over one period of the cut-off.
  for (const auto& [amplitude, tau] : {std::pair{150.0, 0.005}, std::pair{300.0, 0.01}}) {
    EXPECT_EQ(oscillation_trip(
                  l,
                  [&, a = amplitude, tc = tau](double t) {
                    const double pulse = t > 0.1 ? a * std::exp(-(t - 0.1) / tc) : 0.0;
                    return pulse + std::sin(2.0 * std::numbers::pi * 123.0 * t);
                  },
                  3000),
              -1)
        << amplitude << " rad/s, " << tau << " s";
  }
  // A 5 Hz sine of 300 rad/s: its power is below the cut-off.
  EXPECT_EQ(
      oscillation_trip(
          l, [](double t) { return 300.0 * std::sin(2.0 * std::numbers::pi * 5.0 * t); }, 5000),
      -1);
  // A buzz below the floor (quantization-sized, 3 rad/s) is not one.
  EXPECT_EQ(
      oscillation_trip(
          l, [](double t) { return 3.0 * std::sin(2.0 * std::numbers::pi * 120.0 * t); }, 5000),
      -1);
}

TEST(Watchdogs, TrackingTripsAfterItsTimeBeyondTheBoundEitherSign) {
  const WatchdogLimits l = limits();
  for (double e : {150.0, -150.0}) {
    LoopWatchdogs w(l, kFlags);
    long k = 1;
    for (; k <= 2000; ++k) {
      if (w.observe(0.0, e) & kFaultTracking) break;
    }
    // Beyond the bound for more than 0.5 s: the 501st cycle.
    EXPECT_EQ(k, 501) << e;
  }
  // Beyond it for 0.4 s at a time, with a cycle back inside between: never.
  LoopWatchdogs w(l, kFlags);
  for (long k = 0; k < 5000; ++k) {
    const double e = k % 400 == 399 ? 10.0 : -150.0;
    ASSERT_EQ(w.observe(0.0, e) & kFaultTracking, 0u) << k;
  }
  EXPECT_NEAR(w.peaks().tracking_over_time, 0.399, 1e-9);
}

TEST(Watchdogs, TheSupervisorStopsOnATripAndOnlyReportsInReportMode) {
  SupervisorLimits s;
  s.angle_lower = -1.0;
  s.angle_upper = 1.0;
  s.motor_speed = 1000.0;
  s.spring_force = 1000.0;
  s.command = 1000.0;
  s.watchdogs = limits();
  s.tracking = SupervisorLimits::Tracking::kForce;
  for (bool stop : {true, false}) {
    s.watchdogs.stop = stop;
    Supervisor sup(s);
    SupervisorObservation o;
    o.drive.current = -12.4;
    std::uint64_t k = 0;
    for (; k < 2000 && sup.running(); ++k) {
      o.encoder_sample = o.drive.sample = k;
      sup.observe(k, o);
      sup.act(0.0, 0.0);
    }
    if (stop) {
      EXPECT_FALSE(sup.running());
      EXPECT_EQ(sup.first_faults(), kFaultCurrentRms);
      EXPECT_EQ(fault_name(sup.first_faults()), "motor current RMS above its limit");
      EXPECT_NEAR(static_cast<double>(sup.fault_cycle()) * kTs, 0.122, 2e-3);
    } else {
      EXPECT_TRUE(sup.running());
      EXPECT_EQ(sup.watchdog_peaks().tripped & kFaultCurrentRms, kFaultCurrentRms);
      EXPECT_NEAR(static_cast<double>(sup.watchdog_peaks().first_trip_cycle) * kTs, 0.122, 2e-3);
    }
  }
}

}  // namespace
}  // namespace seactl::loop
