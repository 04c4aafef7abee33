#pragma once
/// @file lazy_distance_field.h
/// A distance field computed only as far as its queries need.

#include <Eigen/Core>
#include <cstdint>
#include <thread>
#include <vector>

#include "dexplore/map/occupancy_grid.h"
#include "dexplore/navigation/path_planner.h"

namespace dexplore {

/// PathPlanner::DistanceField() from one start, searched only as far as it has been asked:
/// a query for a cell the search has not settled yet resumes it until that cell is settled.
/// Every distance is bit for bit the full field's (the same search, stopped later or never),
/// so a planner that asks for a few cells near its start, or for the nearest few of a set of
/// targets, pays for that neighbourhood instead of the whole known map.
///
/// Reachability is known without a search: Reset() floods the start's component through the
/// enterable cells, 4-connected (the corner rule lets a diagonal step pass only between two
/// enterable cells, so it reaches nothing two orthogonal steps do not).
///
/// The field answers for the grid and inflation band as they were at Reset(), whatever
/// happens to them later. The fields of one thread share one set of working arrays (the
/// padded grid's step classes and costs, the queues: about 20 bytes per cell), as the
/// planners of a large team would otherwise keep a grid's worth each. So a field answers
/// only on the thread that Reset() it, and only until the next Reset() of any field on that
/// thread; after that its queries throw std::logic_error (never a stale answer).
class LazyDistanceField {
 public:
  /// Starts the field that PathPlanner::DistanceField(belief, inflated, start, options)
  /// computes; options.max_cost_m must be infinite (keep_paths plays no part). Throws
  /// std::invalid_argument as DistanceField() does, or for a finite max_cost_m.
  void Reset(const OccupancyGrid& belief, const std::vector<uint8_t>& inflated, const Eigen::Vector2d& start,
             const PathOptions& options);

  /// Whether the field can answer: Reset() on this thread, and no other field Reset() since.
  bool ready() const;
  /// The grid of the last Reset().
  const GridGeometry& geometry() const { return geometry_; }

  /// Whether `cell` (a grid index) has a finite distance: the start cell, and every cell of
  /// its component. Needs no search.
  bool Reachable(int32_t cell) const;
  /// Whether Distance(cell) needs no further search.
  bool Settled(int32_t cell) const;
  /// DistanceField()'s entry for `cell`: metres, kUnreachable if not reachable. Resumes the
  /// search until the cell is settled.
  float Distance(int32_t cell);
  /// Resumes the search, calling settle(cell, cost_m) for each further cell as it is settled,
  /// in nondecreasing cost_m, as PathPlanner::SettleInOrder() does, until settle returns true
  /// (returns true; the next call goes on from the next cell) or every reachable cell is
  /// settled (returns false). Throws std::invalid_argument if `settle` is empty.
  bool SettleMore(const PathPlanner::SettleFn& settle);
  /// Resumes the search until the k nearest of `cells` (grid indices; repeats count as often
  /// as they appear) are Settled(): the first k by Distance() as a float, and every cell that
  /// ties with the k-th, or all of them if there are no more than k. Unreachable cells count
  /// as infinitely far. A caller sorting the settled ones by Distance() (ties in its own
  /// order) then has the k nearest without the rest of the field.
  void SettleNearest(const std::vector<int32_t>& cells, size_t k);

  struct Scratch;  // a thread's working arrays (lazy_distance_field.cc)

 private:
  Scratch& Owned() const;                   // the arrays, if this field still owns them; else throws
  int32_t PaddedIndex(int32_t cell) const;  // throws std::out_of_range outside the grid

  Scratch* scratch_ = nullptr;  // the thread's arrays, as of the last Reset()
  std::thread::id owner_;       // the thread of the last Reset() (cheaper to ask than its thread_local)
  uint64_t generation_ = 0;     // which Reset() of that thread this field is
  GridGeometry geometry_;
  double inflation_penalty_ = 0.0;
};

}  // namespace dexplore
