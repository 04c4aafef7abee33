#pragma once
/// @file sensor_clock.h
/// The rule for the stamps of a robot's own inputs (scans, poses): the clock
/// they are on must move forward smoothly. A stamp within max_jump_s after
/// the last one is accepted; an earlier one is stale (a reordered or repeated
/// input). A stamp that jumps (ahead by more than max_jump_s, or back) is
/// rejected, but votes: when at least kVotes such stamps agree with each
/// other (each within max_jump_s after the previous one) and span resync_span_s
/// of their own time (and, on the wall clock, of monotonic time too), the
/// clock is taken to have stepped and the rule follows it (a resync), either
/// way: a sensor clock stepped by NTP or a restarted simulator recovers, and a
/// burst of forged stamps cannot capture it at once.
///
/// The first stamp is checked against the clock the daemon runs on: on a
/// robot ("wall"), the system clock, within max_jump_s (else it votes like a
/// jump); in simulation ("sim"), any first stamp starts the clock.

#include <cstdint>

#include "dexplore/gossip/messages.h"

namespace dexplore {

class SensorClock {
 public:
  static constexpr int kVotes = 3;

  SensorClock(bool wall_clock, double max_jump_s, double resync_span_s);

  /// The verdict on an own input stamped `utime` (microseconds), read at
  /// `steady_us` (monotonic clock) and `wall_us` (system clock). kNone:
  /// accepted (`*resynced` says whether it resynchronised the rule);
  /// kStale (before the last stamp) or kFromFuture (ahead by more than
  /// max_jump_s): rejected.
  Reject Check(int64_t utime, int64_t steady_us, int64_t wall_us, bool* resynced);

  bool started() const { return started_; }
  int64_t last() const { return last_; }

 private:
  bool wall_clock_;
  int64_t max_jump_us_;
  int64_t resync_span_us_;
  bool started_ = false;
  int64_t last_ = 0;
  // The stamps voting for a step: the first and the latest, and their monotonic times.
  int votes_ = 0;
  int64_t vote_first_ = 0, vote_last_ = 0;
  int64_t vote_first_steady_ = 0;
};

}  // namespace dexplore
