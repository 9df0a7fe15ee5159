#include "seactl/hal/canopen/sync_answers.h"

namespace seactl::hal::canopen {

void SyncAnswers::reset() noexcept {
  sent_ = 0;
  next_.fill(0);
  answered_.fill(false);
  behind_.fill(0);
}

void SyncAnswers::on_sync(std::int64_t time_ns) noexcept {
  for (std::size_t p = 0; p < kTpdos; ++p) {
    // Steady state: the last SYNC's answer was read before this SYNC, nothing is open. Open
    // SYNCs while the drive answers a SYNC a cycle: one of its answers never came.
    const bool behind = next_[p] < sent_ && answered_[p];
    behind_[p] = behind ? behind_[p] + 1 : 0;
    if (behind_[p] >= kBehindToRealign) {
      ++next_[p];
      ++realignments_;
      behind_[p] = 0;
    }
    answered_[p] = false;
  }
  sync_ns_[sent_ % kDepth] = time_ns;
  ++sent_;
}

void SyncAnswers::give_up() noexcept {
  next_.fill(sent_);
  behind_.fill(0);
}

SyncAnswers::Answer SyncAnswers::attribute(int tpdo, std::int64_t t_ns,
                                           std::int64_t window_ns) noexcept {
  if (tpdo < 1 || tpdo > static_cast<int>(kTpdos)) return Answer::kLate;
  const auto p = static_cast<std::size_t>(tpdo - 1);
  std::uint64_t& next = next_[p];
  if (sent_ - next > kDepth) next = sent_ - kDepth;  // pushed out of the ring: unanswered
  // No SYNC waits for it, or it came before the oldest that does: not an answer.
  if (next == sent_ || t_ns < sync_ns_[next % kDepth]) return Answer::kLate;
  const std::uint64_t seq = next++;
  answered_[p] = true;
  if (seq + 1 != sent_) return Answer::kEarlier;
  return t_ns - sync_ns_[seq % kDepth] <= window_ns ? Answer::kLatest : Answer::kLate;
}

std::uint64_t SyncAnswers::unanswered(int tpdo) const noexcept {
  if (tpdo < 1 || tpdo > static_cast<int>(kTpdos)) return 0;
  return sent_ - next_[static_cast<std::size_t>(tpdo - 1)];
}

}  // namespace seactl::hal::canopen
