#include "dexplore/daemon/sensor_clock.h"

#include <cmath>
#include <stdexcept>

namespace dexplore {

SensorClock::SensorClock(bool wall_clock, double max_jump_s, double resync_span_s)
    : wall_clock_(wall_clock),
      max_jump_us_(static_cast<int64_t>(std::llround(max_jump_s * 1e6))),
      resync_span_us_(static_cast<int64_t>(std::llround(resync_span_s * 1e6))) {
  if (!(max_jump_s > 0.0) || !std::isfinite(max_jump_s))
    throw std::invalid_argument("SensorClock: max_clock_jump_s must be a positive number of seconds");
  if (!(resync_span_s >= 0.0) || !std::isfinite(resync_span_s))
    throw std::invalid_argument("SensorClock: clock_resync_span_s must be >= 0 seconds");
}

Reject SensorClock::Check(int64_t utime, int64_t steady_us, int64_t wall_us, bool* resynced) {
  *resynced = false;
  // Differences in double: any two int64 stamps (hostile ones too) compare without overflow.
  const auto ahead = [](int64_t a, int64_t b) { return static_cast<double>(a) - static_cast<double>(b); };
  const double jump = static_cast<double>(max_jump_us_);
  bool smooth;
  if (started_) {
    smooth = utime >= last_ && ahead(utime, last_) <= jump;
    if (!smooth && utime < last_ && ahead(last_, utime) <= jump) return Reject::kStale;  // reordered: no vote
  } else {
    smooth = !wall_clock_ || std::abs(ahead(utime, wall_us)) <= jump;
  }
  if (smooth) {
    started_ = true;
    last_ = utime;
    votes_ = 0;
    return Reject::kNone;
  }
  const bool agrees = votes_ > 0 && utime >= vote_last_ && ahead(utime, vote_last_) <= jump;
  if (!agrees) {
    votes_ = 0;
    vote_first_ = utime;
    vote_first_steady_ = steady_us;
  }
  ++votes_;
  vote_last_ = utime;
  const double span = ahead(vote_last_, vote_first_);
  const bool spread = span >= static_cast<double>(resync_span_us_) &&
                      (!wall_clock_ || ahead(steady_us, vote_first_steady_) >= 0.5 * span);
  if (votes_ >= kVotes && spread) {
    started_ = true;
    last_ = utime;
    votes_ = 0;
    *resynced = true;
    return Reject::kNone;
  }
  return started_ && utime < last_ ? Reject::kStale : Reject::kFromFuture;
}

}  // namespace dexplore
