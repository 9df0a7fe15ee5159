#pragma once

// Which SYNC a synchronous TPDO answers (CiA 301 7.2.2.4: a TPDO of transmission type 1 is
// sampled and sent at every SYNC; a node's frames of one COB-ID leave it in order, and CAN
// delivers them in order; 0x1007, the synchronous window: an answer after it is not used).
//
// The time window alone gives a TPDO to the latest SYNC whenever it came after it. That holds
// only while every answer comes before the next SYNC. It fails both ways a loaded machine
// makes (measured on the rotary joint over the virtual EPOS4, the three processes frozen for
// 1.3-3.8 ms every 23 ms):
//  - the master's late cycles catch up back to back: several SYNCs are out within the drive's
//    answer time, and the answer to the first comes after the last;
//  - the drive is held up for more than a period: the SYNCs queue at it, and its answers come
//    in a burst after the latest.
// Under the latest's label, an answer one or more samples old makes the next new sample
// difference several periods of motion over one: a link-speed estimate of 1.40 rad/s against
// the true 1.09, the supervisor's speed stop.
//
// SyncAnswers counts instead. Each TPDO's answers are given to its SYNCs in order, the oldest
// unanswered first; an answer is this cycle's if it answers the latest SYNC within its window.
// An answer that never comes (a lost frame, a TPDO the drive held back) would shift every later
// one onto the SYNC before its own, so the order is re-aligned when the drive answers one SYNC
// a cycle but stays one behind for two SYNCs running; a lost answer costs two stale cycles, the
// answers of a drive that was only held up are never relabelled. A master that waited a SYNC's
// whole window out (the lock-step clock, start-up) says so with give_up().
//
// Fixed-size, allocation-free, noexcept: for the loop.

#include <array>
#include <cstddef>
#include <cstdint>

namespace seactl::hal::canopen {

class SyncAnswers {
 public:
  static constexpr std::size_t kTpdos = 4;   ///< TPDO1..TPDO4
  static constexpr std::size_t kDepth = 32;  ///< SYNCs remembered (older ones: unanswered)
  /// SYNCs running at which a TPDO answered but stayed behind before its order is re-aligned.
  static constexpr int kBehindToRealign = 2;

  enum class Answer {
    kLatest,   ///< answers the latest SYNC, within its window: this cycle's data
    kEarlier,  ///< answers an earlier SYNC (a later one is already out): old data
    kLate,     ///< answers the latest SYNC after its window, or no SYNC at all: not used
  };

  /// Forget every SYNC (start-up, a restart).
  void reset() noexcept;
  /// A SYNC went out at `time_ns` (the clock of the answers' stamps).
  void on_sync(std::int64_t time_ns) noexcept;
  /// The master waited every outstanding SYNC's window out: their answers are lost.
  void give_up() noexcept;
  /// TPDO `tpdo` (1..kTpdos) stamped `t_ns`; `window_ns`: 0x1007. Consumes the SYNC it answers.
  Answer attribute(int tpdo, std::int64_t t_ns, std::int64_t window_ns) noexcept;
  /// SYNCs that TPDO `tpdo` has not answered yet.
  std::uint64_t unanswered(int tpdo) const noexcept;
  /// Times a TPDO's order was re-aligned (an answer taken as lost).
  std::uint64_t realignments() const noexcept { return realignments_; }

 private:
  std::array<std::int64_t, kDepth> sync_ns_{};  // ring, by sequence number modulo kDepth
  std::uint64_t sent_ = 0;                      // SYNCs recorded
  std::array<std::uint64_t, kTpdos> next_{};    // per TPDO: sequence number it answers next
  std::array<bool, kTpdos> answered_{};         // per TPDO: an answer since the last SYNC
  std::array<int, kTpdos> behind_{};            // per TPDO: SYNCs running it stayed behind
  std::uint64_t realignments_ = 0;
};

}  // namespace seactl::hal::canopen
