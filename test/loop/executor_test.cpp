#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "seactl/loop/fixed_rate_executor.h"

namespace seactl::loop {
namespace {

TEST(LatencyHistogram, PercentilesNeverUnderReport) {
  LatencyHistogram h;
  for (int i = 1; i <= 1000; ++i) h.add(i * 1000);  // 1 us .. 1 ms
  EXPECT_EQ(h.count(), 1000u);
  EXPECT_EQ(h.percentile(0.5), 501'000);  // upper edge of the 500 us bin holding rank 500
  EXPECT_EQ(h.percentile(0.99), 991'000);
  EXPECT_EQ(h.max(), 1'000'000);
  const telemetry::LatencyStats st = h.stats();  // the one-pass version agrees
  EXPECT_EQ(st.p50, h.percentile(0.5));
  EXPECT_EQ(st.p99, h.percentile(0.99));
  EXPECT_EQ(st.p999, h.percentile(0.999));
  EXPECT_EQ(st.max, h.max());
  h.add(80'000'000);  // overflow bin: reported as the exact max
  EXPECT_EQ(h.percentile(1.0), 80'000'000);
}

TEST(FixedRateExecutor, DeadlinesAreStartPlusKPeriods) {
  SimulatedClock clock;
  clock.advance(123'456);
  FixedRateExecutor ex(clock, {1'000'000, OverrunPolicy::kCatchUp, 5});
  std::vector<std::int64_t> deadlines;
  const auto r = ex.run(1000, [&](const CycleTiming& t) {
    deadlines.push_back(t.deadline_ns);
    clock.advance(300'000);  // 0.3 ms of work
    return CycleVerdict::kContinue;
  });
  EXPECT_EQ(r.cycles, 1000u);
  EXPECT_EQ(r.overruns, 0u);
  EXPECT_EQ(r.start_ns, 1'123'456);  // one period after now, not aligned to the tick
  for (std::size_t k = 0; k < deadlines.size(); ++k) {
    ASSERT_EQ(deadlines[k], r.start_ns + static_cast<std::int64_t>(k) * 1'000'000);
  }
  EXPECT_EQ(ex.compute_time().max(), 300'000);
}

TEST(FixedRateExecutor, CatchUpCountsOverrunsAndKeepsTheGrid) {
  SimulatedClock clock;
  FixedRateExecutor ex(clock, {1'000'000, OverrunPolicy::kCatchUp, 5});
  std::vector<std::int64_t> wakes, deadlines;
  const auto r = ex.run(10, [&](const CycleTiming& t) {
    deadlines.push_back(t.deadline_ns);
    wakes.push_back(t.wake_ns);
    clock.advance(t.cycle == 3 ? 2'500'000 : 100'000);  // cycle 3 takes 2.5 periods
    return CycleVerdict::kContinue;
  });
  EXPECT_EQ(r.overruns, 2u);  // cycle 3 ends 1.5 periods late; cycle 4, run at once, ends late too
  for (std::size_t k = 0; k < deadlines.size(); ++k) {
    EXPECT_EQ(deadlines[k], r.start_ns + static_cast<std::int64_t>(k) * 1'000'000);
  }
  EXPECT_GT(wakes[4], deadlines[4]);  // late, run back to back
  EXPECT_EQ(wakes[7], deadlines[7]);  // back on schedule
}

TEST(FixedRateExecutor, SkipDropsTheMissedDeadlines) {
  SimulatedClock clock;
  FixedRateExecutor ex(clock, {1'000'000, OverrunPolicy::kSkip, 5});
  std::vector<std::uint64_t> ks;
  const auto r = ex.run(5, [&](const CycleTiming& t) {
    ks.push_back(t.cycle);
    clock.advance(t.cycle == 1 ? 2'500'000 : 100'000);
    return CycleVerdict::kContinue;
  });
  EXPECT_EQ(r.overruns, 1u);
  EXPECT_EQ(r.skipped, 2u);
  EXPECT_EQ(ks, (std::vector<std::uint64_t>{0, 1, 4, 5, 6}));
}

TEST(FixedRateExecutor, FaultPolicyEndsTheRun) {
  SimulatedClock clock;
  FixedRateExecutor ex(clock, {1'000'000, OverrunPolicy::kFault, 3});
  const auto r = ex.run(100, [&](const CycleTiming&) {
    clock.advance(1'200'000);  // every cycle too long
    return CycleVerdict::kContinue;
  });
  EXPECT_TRUE(r.overrun_fault);
  EXPECT_EQ(r.cycles, 3u);
}

TEST(FixedRateExecutor, FaultPolicyGivesTheBodyItsGraceToStop) {
  // With a grace of 10 cycles the body is told of the fault and may stop on its own (a safe
  // stop); it is not cut off mid-way.
  SimulatedClock clock;
  ExecutorConfig ec{1'000'000, OverrunPolicy::kFault, 3};
  ec.fault_grace = 10;
  FixedRateExecutor ex(clock, ec);
  std::uint64_t told_at = 0;
  const auto r = ex.run(100, [&](const CycleTiming& t) {
    clock.advance(1'200'000);
    if (t.overrun_fault && told_at == 0) told_at = t.cycle;
    return t.overrun_fault && t.cycle >= told_at + 4 ? CycleVerdict::kStop
                                                     : CycleVerdict::kContinue;
  });
  EXPECT_TRUE(r.overrun_fault);
  EXPECT_EQ(told_at, 3u);   // the fourth cycle is the first told
  EXPECT_EQ(r.cycles, 8u);  // the body's own stop, 4 cycles later, within the grace
  // A body that ignores the fault is stopped after the grace.
  FixedRateExecutor ex2(clock, ec);
  const auto r2 = ex2.run(100, [&](const CycleTiming&) {
    clock.advance(1'200'000);
    return CycleVerdict::kContinue;
  });
  EXPECT_EQ(r2.cycles, 13u);  // 3 to the fault, then the grace of 10
}

TEST(FixedRateExecutor, MonotonicClockKeepsTheGrid) {
  // Real time: only the schedule is asserted, never the latency (this machine is noisy).
  MonotonicClock clock;
  FixedRateExecutor ex(clock, {1'000'000, OverrunPolicy::kCatchUp, 5});
  std::int64_t first = 0, last = 0;
  const auto r = ex.run(200, [&](const CycleTiming& t) {
    if (t.cycle == 0) first = t.deadline_ns;
    last = t.deadline_ns;
    EXPECT_GE(t.wake_ns, t.deadline_ns);
    return CycleVerdict::kContinue;
  });
  EXPECT_EQ(last - first, static_cast<std::int64_t>(r.cycles - 1 + r.skipped) * 1'000'000);
  std::printf(
      "[ measured ] 200 real-time cycles: wake latency p50 %lld ns, p99 %lld ns, max %lld "
      "ns\n",
      static_cast<long long>(ex.wake_latency().percentile(0.5)),
      static_cast<long long>(ex.wake_latency().percentile(0.99)),
      static_cast<long long>(ex.wake_latency().max()));
}

}  // namespace
}  // namespace seactl::loop

#include "seactl/hal/backends.h"
#include "seactl/loop/loop_observer.h"

namespace seactl::loop {
namespace {

/// Keeps every cycle's telemetry sample (reserved up front).
struct SampleRecorder final : LoopObserver {
  std::vector<telemetry::CycleSample> samples;
  void on_cycle(const CycleRecord& r) noexcept override {
    if (samples.size() < samples.capacity()) samples.push_back(r.sample);
  }
};

std::vector<telemetry::CycleSample> simulated_run(std::uint64_t seed) {
  config::RunConfig rc =
      config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/srpar/run_default.yaml");
  rc.sim.seed = seed;
  rc.loop.clock = config::ClockKind::kSimulated;
  rc.loop.duration = 3.0;
  rc.telemetry.enabled = false;
  SampleRecorder rec;
  rec.samples.reserve(4000);
  run::RunHooks hooks;
  hooks.observers.push_back(&rec);
  const run::RunSummary s = hal::run_rig(rc, hooks);
  EXPECT_EQ(s.outcome, run::RunOutcome::kCompleted) << s.stop_reason;
  return rec.samples;
}

TEST(SimulatedClock, TheWholeLoopIsBitIdenticalForTheSameSeed) {
  const auto a = simulated_run(3), b = simulated_run(3), c = simulated_run(4);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GE(a.size(), 3000u);
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(std::memcmp(&a[i].spring_force, &b[i].spring_force, sizeof(double)), 0) << i;
    ASSERT_EQ(std::memcmp(&a[i].command, &b[i].command, sizeof(double)), 0) << i;
    differs = differs || a[i].spring_force != c[i].spring_force;
  }
  EXPECT_TRUE(differs);  // and the seed matters (the potentiometer noise)
}

}  // namespace
}  // namespace seactl::loop
