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

/// How many robots a cell's observer bits (`words` 64-bit words) name: 0, 1, or 2 for two or more.
inline int ObserversUpToTwo(const uint64_t* bits, int words) {
  int observers = 0;
  for (int k = 0; k < words && observers < 2; ++k)
    if (bits[k] != 0) observers += (bits[k] & (bits[k] - 1)) == 0 ? 1 : 2;
  return observers;
}

/// Which robots' own sensors have observed each explorable cell (up to
/// kMaxRobots robots: one 64-bit word per 64 robots and cell).
class CoverageTracker {
 public:
  static constexpr int kMaxRobots = 128;
  /// @throws std::invalid_argument if num_robots is not in [1, kMaxRobots] or the mask is empty.
  CoverageTracker(std::vector<uint8_t> explorable, int num_robots);

  /// True iff `robot`'s sensor has observed cell `index` (Mark would change nothing).
  bool Marked(int index, int robot) const {
    return (masks_[static_cast<size_t>(index) * static_cast<size_t>(words_) + static_cast<size_t>(robot >> 6)] >>
            (robot & 63)) & 1u;
  }
  /// Records that `robot`'s sensor observed cell `index`.
  void Mark(int index, int robot) {
    uint64_t* m = masks_.data() + static_cast<size_t>(index) * static_cast<size_t>(words_);
    const int w = robot >> 6;
    const uint64_t bit = uint64_t{1} << (robot & 63);
    if (m[w] & bit) return;
    const int observers = ObserversUpToTwo(m, words_);  // before this one
    m[w] |= bit;
    if (!explorable_[static_cast<size_t>(index)]) return;
    if (observers == 0) {
      ++covered_;
      ++first_[static_cast<size_t>(robot)];
    } else {
      if (observers == 1) ++overlapped_;  // had exactly one observer
      ++late_[static_cast<size_t>(robot)];
    }
  }
  int num_robots() const { return static_cast<int>(first_.size()); }
  /// 64-bit words per cell in masks() (1 up to 64 robots, 2 up to 128).
  int words_per_cell() const { return words_; }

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
  int words_ = 1;
  std::vector<uint64_t> masks_;  // words_ per cell: bit r % 64 of word r / 64 = robot r observed it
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
