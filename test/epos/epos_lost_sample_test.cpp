// A TPDO lost on the bus, on both rigs over the virtual EPOS: in that cycle the backend repeats
// the last reading (its sample counter does not advance) and the estimators must not
// difference the repeat as a new sample (SampledRate). Done naively, a lost sample reads as
// the motion stopping for one cycle and then jumping two: a velocity spike of the filter's
// weight times the speed, through the velocity loop a command kick (the rotary joint: +-30 N m
// at 1 rad/s, the supervisor's limit-cycle stop, seen on CI with a loaded machine). Here ten
// single lost SYNCs during the motion move the command by about what one sample of
// measurement delay does, and the run completes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "../support/rig_case.h"
#include "../support/virtual_rig.h"
#include "seactl/hal/epos/epos_backend.h"
#include "seactl/hal/epos/virtual_epos.h"
#include "seactl/loop/loop_observer.h"
#include "seactl/run/run_session.h"

namespace seactl {
namespace {

using hal::epos::VirtualEposFault;
using test::VirtualRig;

using test::RigCase;

/// Every cycle's command to the drive (sized up front: on_cycle() allocates nothing).
class CommandProbe final : public loop::LoopObserver {
 public:
  explicit CommandProbe(std::size_t n) : command(n, 0.0), velocity(n, 0.0) {}
  void on_cycle(const loop::CycleRecord& r) noexcept override {
    if (r.timing.cycle >= command.size()) return;
    command[r.timing.cycle] = r.sample.command;
    velocity[r.timing.cycle] = r.sample.ankle_velocity;
  }
  std::vector<double> command, velocity;
};

struct LossRun {
  run::RunSummary summary;
  hal::epos::EposLinkStats stats;
  std::vector<double> command, velocity;
};

constexpr double kDuration = 3.0;

LossRun run_epos(const RigCase& c, std::vector<VirtualEposFault> faults) {
  const config::RunConfig base = test::lockstep_run_config(c.file, kDuration);
  VirtualRig rig(base, std::move(faults));
  config::RunConfig rc = test::epos_config(base, rig.spec());
  // A lost TPDO ends the lock-step wait after this window (the default, 1 s, is for loaded
  // machines in the tests that assert none is missing).
  rc.epos.lockstep_window_ms = 50;
  CommandProbe probe(static_cast<std::size_t>(kDuration / 1e-3) + 2);
  run::RunHooks hooks;
  hooks.observers.push_back(&probe);
  LossRun r;
  if (c.srpar) {
    hal::epos::EposBackend b(*rc.srpar, rc.epos, true);
    r.summary = run::run_session(rc, b, hooks);
    r.stats = b.stats();
  } else {
    hal::epos::EposBackend b(*rc.rotary, rc.epos, true);
    r.summary = run::run_session(rc, b, hooks);
    r.stats = b.stats();
  }
  rig.stop_drive();
  r.command = std::move(probe.command);
  r.velocity = std::move(probe.velocity);
  return r;
}

class EposLostSample : public ::testing::TestWithParam<RigCase> {};

TEST_P(EposLostSample, ARepeatedReadingIsNotDifferencedAsANewSample) {
  const RigCase& c = GetParam();
  const LossRun clean = run_epos(c, {});
  ASSERT_EQ(clean.summary.outcome, run::RunOutcome::kCompleted) << clean.summary.stop_reason;
  ASSERT_EQ(clean.stats.missing_cycles, 0u);
  // Ten single SYNCs without their TPDOs, 150 ms apart, while the rig moves.
  std::vector<VirtualEposFault> drops;
  for (int j = 0; j < 10; ++j) {
    drops.push_back(
        {VirtualEposFault::Kind::kDropTpdo, static_cast<std::uint64_t>(1000 + 150 * j), 1});
  }
  const LossRun lossy = run_epos(c, drops);
  ASSERT_EQ(lossy.summary.outcome, run::RunOutcome::kCompleted) << lossy.summary.stop_reason;
  EXPECT_GE(lossy.stats.missing_cycles, 10u);
  // The largest change from one cycle to the next, of the command and of the estimated ankle
  // (link) velocity.
  const auto max_step = [](const std::vector<double>& x) {
    double m = 0.0;
    for (std::size_t k = 1; k < x.size(); ++k) m = std::max(m, std::abs(x[k] - x[k - 1]));
    return m;
  };
  const double du = max_step(lossy.command), du_clean = max_step(clean.command);
  const double dv = max_step(lossy.velocity), dv_clean = max_step(clean.velocity);
  const double hf = lossy.summary.figures.command_power_above_50hz;
  const double hf_clean = clean.summary.figures.command_power_above_50hz;
  std::printf(
      "[ measured ] %s: %llu cycles without a fresh sample; max |command step| %.4g (clean "
      "%.4g), max |velocity step| %.4g (clean %.4g), command above 50 Hz %.4g %% (clean "
      "%.4g %%)\n",
      c.name, static_cast<unsigned long long>(lossy.stats.missing_cycles), du, du_clean, dv,
      dv_clean, 100.0 * hf, 100.0 * hf_clean);
  // A lost sample is one more sample of measurement delay for one cycle, and the next new one
  // brings two periods' change at once: the command's step in that cycle is at most about its
  // change over two cycles, twice its largest one-cycle step. Measured: rotary 1.273 vs 0.892
  // N m (its quick stop at the run's end, a 2.1 N m step to zero torque, had hidden this before
  // the braking stop ended the run at rest), SRPAR 3.641 vs 3.632 rad/s; velocity steps 0.017 vs
  // 0.018, 0.075 vs 0.070 rad/s; above 50 Hz 0.218 vs 0.208 %, 3.97 vs 3.98 %. Differenced
  // naively (the repeat taken for a new sample) the rotary joint gives 20.4 N m, 0.29 rad/s and
  // 4.3 %: caught by each bound with a margin of 5 or more. (The SRPAR's ankle moves too slowly
  // in this run for the naive kick to stand out of the encoder's quantization: its estimator's
  // rates are checked in SampledRate*/SrparEstimator*.)
  EXPECT_LE(du, 2.0 * du_clean);
  EXPECT_LE(dv, 1.25 * dv_clean);
  EXPECT_LE(hf, 1.25 * hf_clean + 5e-4);
}
INSTANTIATE_TEST_SUITE_P(BothRigs, EposLostSample,
                         ::testing::Values(RigCase{"srpar/run_default.yaml", "SRPAR", true},
                                           RigCase{"fourbythree/run_default.yaml", "rotary",
                                                   false}),
                         [](const auto& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace seactl
