// SyncAnswers: which SYNC a synchronous TPDO answers, in the sequences a loaded machine makes
// (hal/canopen/include/seactl/hal/canopen/sync_answers.h). Times in microseconds from the first
// SYNC; the window is the rig's 0x1007 = 800 us, the period 1 ms, a drive's answer 100 us after
// its SYNC.
#include "seactl/hal/canopen/sync_answers.h"

#include <gtest/gtest.h>

#include <cstdint>

namespace seactl::hal::canopen {
namespace {

using Answer = SyncAnswers::Answer;
constexpr std::int64_t kUs = 1000;
constexpr std::int64_t kWindow = 800 * kUs;

/// One cycle of the steady state: the read (the last SYNC's answer), then the next SYNC.
Answer steady(SyncAnswers& a, std::int64_t sync_us, int tpdo = 1) {
  const Answer r = a.attribute(tpdo, (sync_us - 1000 + 100) * kUs, kWindow);
  a.on_sync(sync_us * kUs);
  return r;
}

TEST(SyncAnswers, InTheSteadyStateEveryAnswerIsItsSyncs) {
  SyncAnswers a;
  a.on_sync(0);
  for (int k = 1; k <= 50; ++k) EXPECT_EQ(steady(a, 1000 * k), Answer::kLatest) << k;
  EXPECT_EQ(a.unanswered(1), 1u);  // the last SYNC's answer is still to come
  EXPECT_EQ(a.realignments(), 0u);
}

TEST(SyncAnswers, AnAnswerAfterTheWindowIsLateAndOneBeforeItsSyncIsNoAnswer) {
  SyncAnswers a;
  a.on_sync(0);
  EXPECT_EQ(a.attribute(1, 900 * kUs, kWindow), Answer::kLate);  // 900 us > 800 us
  a.on_sync(1000 * kUs);
  EXPECT_EQ(a.attribute(1, 999 * kUs, kWindow), Answer::kLate);  // before the SYNC it would answer
  EXPECT_EQ(a.unanswered(1), 1u);                                // not consumed
  EXPECT_EQ(a.attribute(1, 1100 * kUs, kWindow), Answer::kLatest);
}

// The master woke 2.8 ms late and ran three cycles back to back: SYNCs 20 us apart, and the
// drive's answers (100 us after each) all come after the last. The time window would give the
// first (two samples old) to the last SYNC.
TEST(SyncAnswers, BackToBackSyncsEachGetTheirOwnAnswer) {
  SyncAnswers a;
  a.on_sync(0);
  EXPECT_EQ(a.attribute(1, 100 * kUs, kWindow), Answer::kLatest);
  a.on_sync(3800 * kUs);
  a.on_sync(3820 * kUs);
  a.on_sync(3840 * kUs);
  EXPECT_EQ(a.attribute(1, 3900 * kUs, kWindow), Answer::kEarlier);
  EXPECT_EQ(a.attribute(1, 3920 * kUs, kWindow), Answer::kEarlier);
  EXPECT_EQ(a.attribute(1, 3940 * kUs, kWindow), Answer::kLatest);
  EXPECT_EQ(a.unanswered(1), 0u);
}

// The drive was held up 3.5 ms: four SYNCs queued at it, its four answers come in a burst
// 100 us after the latest. Only the last is the latest's; the three before it are older data.
TEST(SyncAnswers, AHeldUpDrivesBurstGivesOnlyItsLastAnswerToTheLatestSync) {
  SyncAnswers a;
  a.on_sync(0);
  EXPECT_EQ(a.attribute(1, 100 * kUs, kWindow), Answer::kLatest);
  for (int k = 1; k <= 4; ++k) a.on_sync(1000 * k * kUs);  // no answers between them
  EXPECT_EQ(a.realignments(), 0u);  // a drive that does not answer is not realigned
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(a.attribute(1, (4100 + 5 * i) * kUs, kWindow), Answer::kEarlier) << i;
  }
  EXPECT_EQ(a.attribute(1, 4115 * kUs, kWindow), Answer::kLatest);
  // And the next cycles are steady again.
  a.on_sync(5000 * kUs);
  EXPECT_EQ(steady(a, 6000), Answer::kLatest);  // SYNC 5000 us's answer, read before 6000 us
  EXPECT_EQ(steady(a, 7000), Answer::kLatest);
  EXPECT_EQ(a.realignments(), 0u);
}

// One answer of a drive held up past the next SYNC: the time window would take it for the
// next SYNC's (one sample old), and then refuse that SYNC's own answer.
TEST(SyncAnswers, AnAnswerPastTheNextSyncIsTheEarlierSyncs) {
  SyncAnswers a;
  a.on_sync(0);
  a.on_sync(1640 * kUs);  // the master's next SYNC, itself 640 us late
  EXPECT_EQ(a.attribute(1, 1700 * kUs, kWindow), Answer::kEarlier);  // SYNC 0's, 1.7 ms on
  EXPECT_EQ(a.attribute(1, 1760 * kUs, kWindow), Answer::kLatest);   // SYNC 1640 us's own
}

// A lost answer would leave every later answer on the SYNC before its own (all of them old,
// the sensor stale for good). The order is realigned after two SYNCs at which the drive had
// answered but stayed one behind: two stale cycles, then its answers are the latest's again.
TEST(SyncAnswers, ALostAnswerCostsTwoStaleCyclesThenTheOrderRealigns) {
  SyncAnswers a;
  a.on_sync(0);
  for (int k = 1; k <= 10; ++k) ASSERT_EQ(steady(a, 1000 * k), Answer::kLatest);
  // SYNC at 10 ms: its answer is lost. The read before SYNC 11 ms finds nothing.
  a.on_sync(11000 * kUs);
  EXPECT_EQ(a.realignments(), 0u);
  EXPECT_EQ(steady(a, 12000), Answer::kEarlier);  // SYNC 11 ms's answer, taken as 10 ms's
  EXPECT_EQ(a.realignments(), 0u);
  EXPECT_EQ(steady(a, 13000), Answer::kEarlier);  // SYNC 12 ms's, as 11 ms's; then realigned
  EXPECT_EQ(a.realignments(), 1u);
  for (int k = 14; k <= 30; ++k) EXPECT_EQ(steady(a, 1000 * k), Answer::kLatest) << k;
  EXPECT_EQ(a.realignments(), 1u);
}

// A slow drive that answers every SYNC but after the master's read (one cycle behind, for
// good) is realigned once, and then its answers are each taken as the next SYNC's: what the
// time window alone did, one sample of delay, never a rate over the wrong number of periods.
TEST(SyncAnswers, ADriveAnsweringAfterTheNextSyncIsRealignedOnceAndStaysSo) {
  SyncAnswers a;
  a.on_sync(0);
  int latest = 0;
  for (int k = 1; k <= 40; ++k) {
    // SYNC k-1's answer comes 1.1 ms after it: after SYNC k (sent at 1000 k us).
    a.on_sync(1000 * k * kUs);
    if (a.attribute(1, (1000 * (k - 1) + 1100) * kUs, kWindow) == Answer::kLatest) ++latest;
  }
  EXPECT_EQ(a.realignments(), 1u);
  EXPECT_GE(latest, 36);
}

TEST(SyncAnswers, TpdosAreCountedApartAndGiveUpForgetsWhatWasWaitedOut) {
  SyncAnswers a;
  a.on_sync(0);
  EXPECT_EQ(a.attribute(1, 100 * kUs, kWindow), Answer::kLatest);  // TPDO2 never answers
  a.give_up();                                                     // the lock-step wait ended
  a.on_sync(1000 * kUs);
  EXPECT_EQ(a.attribute(2, 1100 * kUs, kWindow), Answer::kLatest);
  EXPECT_EQ(a.attribute(1, 1110 * kUs, kWindow), Answer::kLatest);
  EXPECT_EQ(a.attribute(1, 1120 * kUs, kWindow), Answer::kLate);  // a second answer: none waits
  EXPECT_EQ(a.attribute(0, 1100 * kUs, kWindow), Answer::kLate);  // no TPDO0
  EXPECT_EQ(a.attribute(5, 1100 * kUs, kWindow), Answer::kLate);
}

TEST(SyncAnswers, SyncsBeyondTheRingAreUnansweredAndResetForgetsAll) {
  SyncAnswers a;
  for (std::size_t k = 0; k < SyncAnswers::kDepth + 5; ++k) {
    a.on_sync(static_cast<std::int64_t>(k) * 1000 * kUs);
  }
  // The oldest the ring still holds is SYNC 5; an answer stamped after the latest goes to it.
  EXPECT_EQ(
      a.attribute(1, 1000 * kUs * static_cast<std::int64_t>(SyncAnswers::kDepth + 5), kWindow),
      Answer::kEarlier);
  EXPECT_EQ(a.unanswered(1), SyncAnswers::kDepth - 1);
  a.reset();
  EXPECT_EQ(a.unanswered(1), 0u);
  EXPECT_EQ(a.attribute(1, 0, kWindow), Answer::kLate);
}

}  // namespace
}  // namespace seactl::hal::canopen
