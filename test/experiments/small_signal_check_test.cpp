// The small-signal check (small_signal_check.h) on hand-made traces: each limit, alone, makes the
// run not small-signal and is named with its figure; none: ok with an empty reason.
#include "seactl/experiments/small_signal_check.h"

#include <gtest/gtest.h>

namespace seactl::experiments {
namespace {

struct Case {
  const char* named;
  void (*spoil)(SrparTrace&, run::RunSummary&);
};

TEST(SmallSignalCheck, EachLimitThatBoundIsNamed) {
  SmallSignalLimits l;
  l.current_limit = 25.0;
  l.current_fraction = 0.5;
  l.i2t_fraction = 0.3;
  const auto clean = [] {
    SrparTrace tr;
    tr.t = {0.0, 0.001};
    tr.max_abs_current = 5.0;
    tr.has_ground_truth = true;
    tr.max_i2t_load = 0.1;
    return tr;
  };
  run::RunSummary ok_run;
  ok_run.outcome = run::RunOutcome::kCompleted;
  const SmallSignalCheck ok = small_signal_check(clean(), ok_run, l);
  EXPECT_TRUE(ok.ok) << ok.why;
  EXPECT_TRUE(ok.why.empty());
  const Case cases[] = {
      {"the run stopped",
       [](SrparTrace&, run::RunSummary& r) { r.outcome = run::RunOutcome::kFault; }},
      {"at M_u", [](SrparTrace& t, run::RunSummary&) { t.command_limited = 3; }},
      {"outer law at its torque limit",
       [](SrparTrace& t, run::RunSummary&) { t.reference_limited = 1; }},
      {"beyond the drive's command limit",
       [](SrparTrace& t, run::RunSummary&) { t.drive_limited = 2; }},
      {"peak current 12.50 A, not below 50 %",
       [](SrparTrace& t, run::RunSummary&) { t.max_abs_current = 12.5; }},
      {"at the current limit", [](SrparTrace& t, run::RunSummary&) { t.current_limited = 1; }},
      {"voltage at the supply", [](SrparTrace& t, run::RunSummary&) { t.voltage_limited = 1; }},
      {"profile acceleration",
       [](SrparTrace& t, run::RunSummary&) { t.setpoint_rate_limited = 1; }},
      {"I2t peak 0.300", [](SrparTrace& t, run::RunSummary&) { t.max_i2t_load = 0.3; }},
      {"I2t peak 0.450", [](SrparTrace&, run::RunSummary& r) { r.watchdog_peaks.i2t_load = 0.45; }},
  };
  for (const Case& c : cases) {
    SrparTrace tr = clean();
    run::RunSummary r = ok_run;
    c.spoil(tr, r);
    const SmallSignalCheck s = small_signal_check(tr, r, l);
    EXPECT_FALSE(s.ok) << c.named;
    EXPECT_NE(s.why.find(c.named), std::string::npos)
        << "'" << s.why << "' lacks '" << c.named << "'";
  }
}

}  // namespace
}  // namespace seactl::experiments
