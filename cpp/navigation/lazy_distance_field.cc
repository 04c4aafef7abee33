#include "dexplore/navigation/lazy_distance_field.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "field_search.h"

namespace dexplore {

void LazyDistanceField::Reset(const OccupancyGrid& belief, const std::vector<uint8_t>& inflated,
                              const Eigen::Vector2d& start, const PathOptions& options) {
  const int32_t s = field_search::CheckedStart(belief, inflated, start, options);
  if (std::isfinite(options.max_cost_m))
    throw std::invalid_argument("LazyDistanceField: max_cost_m must be infinite (a bounded field is "
                                "PathPlanner::DistanceField's)");
  ready_ = false;  // until the flood is done
  PathPlanner::PaddedField& field = field_;
  const int32_t ps = field_search::BeginSearch(belief, inflated, s, options, field, queues_);
  // The start's component, 4-connected through enterable cells (step class nonzero; the border
  // is blocked, so the flood needs no bounds checks).
  const int pw = belief.geometry().width + 2;
  reachable_.assign(field.step_class.size(), 0);
  const uint8_t* cls = field.step_class.data();
  uint8_t* seen = reachable_.data();
  flood_.clear();
  seen[ps] = 1;
  flood_.push_back(ps);
  const int32_t off[4] = {1, -1, pw, -pw};
  while (!flood_.empty()) {
    const int32_t u = flood_.back();
    flood_.pop_back();
    for (int32_t d : off) {
      const int32_t v = u + d;
      if (cls[v] != 0 && seen[v] == 0) {
        seen[v] = 1;
        flood_.push_back(v);
      }
    }
  }
  ready_ = true;
  geometry_ = belief.geometry();
  inflation_penalty_ = options.inflation_penalty;
}

int32_t LazyDistanceField::PaddedIndex(int32_t cell) const {
  if (!ready()) throw std::logic_error("LazyDistanceField: Reset() it before asking for distances");
  if (cell < 0 || cell >= geometry_.size())
    throw std::out_of_range("LazyDistanceField: cell " + std::to_string(cell) + " lies outside the grid (0.." +
                            std::to_string(geometry_.size() - 1) + ")");
  return field_search::Padded(cell, geometry_.width);
}

bool LazyDistanceField::Reachable(int32_t cell) const { return reachable_[PaddedIndex(cell)] != 0; }

bool LazyDistanceField::Settled(int32_t cell) const {
  const int32_t p = PaddedIndex(cell);
  return reachable_[p] == 0 || field_.cost[p] <= queues_.settled_cost;
}

float LazyDistanceField::Distance(int32_t cell) {
  const int32_t p = PaddedIndex(cell);
  if (reachable_[p] == 0) return PathPlanner::kUnreachable;
  const double* g = field_.cost.data();
  if (!(g[p] <= queues_.settled_cost)) {
    // A cell is final once the search has settled a cell costing at least as much: every later
    // step adds a positive cost to a settled one.
    const field_search::StepCosts steps(geometry_.resolution, inflation_penalty_);
    field_search::ContinueSearch(field_, queues_, steps, field_search::kInf,
                                 [&](int32_t, double cost) { return g[p] <= cost; });
  }
  return static_cast<float>(g[p]);
}

bool LazyDistanceField::SettleMore(const PathPlanner::SettleFn& settle) {
  if (!settle) throw std::invalid_argument("LazyDistanceField::SettleMore: settle must not be empty");
  if (!ready()) throw std::logic_error("LazyDistanceField: Reset() it before settling cells");
  const field_search::StepCosts steps(geometry_.resolution, inflation_penalty_);
  const int w = geometry_.width;
  return field_search::ContinueSearch(field_, queues_, steps, field_search::kInf, [&](int32_t padded, double cost) {
    return settle(field_search::Unpadded(padded, w), cost);
  });
}

}  // namespace dexplore
