#pragma once
/// @file coverage_tracker.h
/// Exact coverage and lifetime overlap (docs/design.md section 4), kept incrementally.

#include <cstdint>
#include <vector>

#include "dexplore/map/occupancy_grid.h"

namespace dexplore {

/// Explorable set: ground-truth free cells reachable (8-connected, no corner
/// cutting) from any of `starts` (cell indices). Occupied cells bounding them
/// are not included. Returns one entry per cell, 1 = explorable.
std::vector<uint8_t> ExplorableSet(const OccupancyGrid& truth, const std::vector<int>& starts);

/// Which robots' own sensors have observed each explorable cell (up to 64 robots).
class CoverageTracker {
 public:
  static constexpr int kMaxRobots = 64;
  /// @throws std::invalid_argument if num_robots is not in [1, 64] or the mask is empty.
  CoverageTracker(std::vector<uint8_t> explorable, int num_robots);

  /// Records that `robot`'s sensor observed cell `index`.
  void Mark(int index, int robot) {
    const uint64_t old = masks_[index];
    const uint64_t now = old | (uint64_t{1} << robot);
    if (now == old) return;
    masks_[index] = now;
    if (!explorable_[index]) return;
    if (old == 0) {
      ++covered_;
      ++first_[static_cast<size_t>(robot)];
    } else {
      if ((old & (old - 1)) == 0) ++overlapped_;  // had exactly one observer
      ++late_[static_cast<size_t>(robot)];
    }
  }

  int64_t explorable_count() const { return explorable_count_; }
  int64_t covered_count() const { return covered_; }
  /// Fraction of the explorable set observed by >= 1 robot.
  double coverage() const { return explorable_count_ ? double(covered_) / double(explorable_count_) : 0.0; }
  /// Of the covered cells, the fraction observed by >= 2 different robots.
  double overlap() const { return covered_ ? double(overlapped_) / double(covered_) : 0.0; }
  const std::vector<uint8_t>& explorable() const { return explorable_; }
  const std::vector<uint64_t>& masks() const { return masks_; }
  /// Explorable cells `robot` observed first (before any other robot).
  int64_t first_count(int robot) const { return first_.at(static_cast<size_t>(robot)); }
  /// Explorable cells `robot` observed after another robot had (its overlap).
  int64_t late_count(int robot) const { return late_.at(static_cast<size_t>(robot)); }

 private:
  std::vector<uint8_t> explorable_;
  std::vector<uint64_t> masks_;
  int64_t explorable_count_ = 0;
  int64_t covered_ = 0;
  int64_t overlapped_ = 0;
  std::vector<int64_t> first_, late_;  // per robot
};

/// Knowledge of one belief map: known fraction of the explorable set.
double Knowledge(const OccupancyGrid& belief, const std::vector<uint8_t>& explorable, int64_t explorable_count);

/// First time a sampled series reaches `threshold`, linearly interpolated
/// between samples; negative if never reached.
double FirstCrossing(const std::vector<double>& times, const std::vector<double>& values, double threshold);

}  // namespace dexplore
