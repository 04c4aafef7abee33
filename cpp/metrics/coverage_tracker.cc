#include "dexplore/metrics/coverage_tracker.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace dexplore {

std::vector<uint8_t> ExplorableSet(const OccupancyGrid& truth, const std::vector<int>& starts) {
  const GridGeometry& g = truth.geometry();
  std::vector<uint8_t> reach(static_cast<size_t>(g.size()), 0);
  std::vector<int> stack;
  for (int s : starts) {
    if (s < 0 || s >= g.size()) throw std::invalid_argument("ExplorableSet: start cell out of the map");
    if (truth.at(s) == Cell::kFree && !reach[s]) {
      reach[s] = 1;
      stack.push_back(s);
    }
  }
  const auto free_at = [&](int x, int y) { return g.InBounds(x, y) && truth.at(x, y) == Cell::kFree; };
  while (!stack.empty()) {
    const int c = stack.back();
    stack.pop_back();
    const int cx = c % g.width, cy = c / g.width;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const int x = cx + dx, y = cy + dy;
        if (!free_at(x, y)) continue;
        if (dx != 0 && dy != 0 && !(free_at(cx + dx, cy) && free_at(cx, cy + dy))) continue;  // no corner cutting
        const int n = g.Index(x, y);
        if (!reach[n]) {
          reach[n] = 1;
          stack.push_back(n);
        }
      }
    }
  }
  return reach;
}

CoverageTracker::CoverageTracker(std::vector<uint8_t> explorable, int num_robots)
    : explorable_(std::move(explorable)), words_(std::max(1, (num_robots + 63) / 64)),
      masks_(explorable_.size() * static_cast<size_t>(words_), 0),
      first_(static_cast<size_t>(std::max(num_robots, 0)), 0), late_(static_cast<size_t>(std::max(num_robots, 0)), 0) {
  if (num_robots < 1 || num_robots > kMaxRobots)
    throw std::invalid_argument("team size must be in [1, " + std::to_string(kMaxRobots) + "], got " +
                                std::to_string(num_robots));
  for (uint8_t e : explorable_) explorable_count_ += e != 0;
  if (explorable_count_ == 0)
    throw std::invalid_argument("the explorable set is empty: the start area touches no free cell");
}

double Knowledge(const OccupancyGrid& belief, const std::vector<uint8_t>& explorable, int64_t explorable_count) {
  return explorable_count > 0 ? double(belief.CountKnownIn(explorable)) / double(explorable_count) : 0.0;
}

double FirstCrossing(const std::vector<double>& times, const std::vector<double>& values, double threshold) {
  for (size_t i = 0; i < values.size(); ++i) {
    if (values[i] >= threshold) {
      if (i == 0 || values[i] == values[i - 1]) return times[i];
      const double f = (threshold - values[i - 1]) / (values[i] - values[i - 1]);
      return times[i - 1] + f * (times[i] - times[i - 1]);
    }
  }
  return -1.0;
}

}  // namespace dexplore
