#pragma once
/// @file path_planner.h
/// Shortest paths on an inflated belief map (A* and Dijkstra, 8-connected).

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "dexplore/map/occupancy_grid.h"

namespace dexplore {

struct PathOptions {
  /// Unknown cells are traversable (optimistic planning, DMCE execution) or not
  /// (frontier-style planning through known free space only).
  bool unknown_passable = true;
  /// Extra cost factor for cells inside the inflation band: a step into an
  /// inflated cell costs (1 + inflation_penalty) x its length. Inflated cells
  /// stay traversable so a robot never gets trapped by inflation alone.
  double inflation_penalty = 4.0;
  /// DistanceField only: stop once every cell within this path length is
  /// final; cells farther away are reported unreachable. Infinity: no limit.
  double max_cost_m = std::numeric_limits<double>::infinity();
  /// DistanceField only: keep the field (each cell's exact cost and step class)
  /// so that PathInField can trace paths. false: the same distances, in the
  /// thread's scratch only, and PathInField answers false.
  bool keep_paths = true;
};

/// Reusable search state for one grid geometry (no allocation per query after
/// the first). Steps: 8-connected, no corner cutting past an occupied cell;
/// occupied cells are never entered; the start cell is always allowed.
///
/// Details: a step costs its length (resolution or sqrt(2) x resolution,
/// metres), times (1 + inflation_penalty) if it enters an inflated cell. A
/// diagonal step needs both orthogonal neighbours enterable (not occupied, and
/// not unknown when unknown_passable is false). The start cell may be
/// occupied, unknown or inflated: the search always leaves it. Ties are broken
/// by heuristic, then cell index, so results are deterministic. An empty `inflated` vector
/// means no inflation band.
/// Both methods throw std::invalid_argument if `start` lies outside the grid,
/// `inflated` is neither empty nor one entry per cell, or inflation_penalty is
/// negative or not finite.
class PathPlanner {
 public:
  /// A* from start to goal (metres). On success fills `path` with cell centres
  /// from the cell after the start's to the goal's cell and returns true.
  /// `inflated` has one entry per cell (nonzero = inside the inflation band).
  bool Plan(const OccupancyGrid& belief, const std::vector<uint8_t>& inflated,
            const Eigen::Vector2d& start, const Eigen::Vector2d& goal, const PathOptions& options,
            std::vector<Eigen::Vector2d>* path);

  /// Dijkstra cost-to-go field from `start` over the whole grid, in metres of
  /// (penalised) path length; unreachable cells get +infinity.
  void DistanceField(const OccupancyGrid& belief, const std::vector<uint8_t>& inflated,
                     const Eigen::Vector2d& start, const PathOptions& options, std::vector<float>* dist);

  /// Called by SettleInOrder() with each cell as its distance becomes final;
  /// returns true to stop the search there.
  using SettleFn = std::function<bool(int32_t cell, double cost_m)>;

  /// The Dijkstra search of DistanceField(), reporting each cell the moment its
  /// distance is final, so a caller can stop as soon as its answer is known.
  /// `settle(cell, cost_m)` is called once for every cell DistanceField() would
  /// give a finite distance (within options.max_cost_m), in nondecreasing order
  /// of cost_m (cells of equal cost in the order the search reaches them). cost_m
  /// is the exact double the field is built from: static_cast<float>(cost_m) is
  /// bit for bit DistanceField()'s entry for the cell, however early the search
  /// stops (a settled cost never changes afterwards, and the search up to the
  /// stop is the same as the full one). Since float rounding is monotone, the
  /// float distances arrive in nondecreasing order too.
  /// Returns true if `settle` stopped the search, false if every reachable
  /// cell was reported. Leaves no field for PathInField(). Throws as
  /// DistanceField() does, std::invalid_argument if `settle` is empty, and
  /// std::logic_error if `settle` starts another field search on this thread.
  bool SettleInOrder(const OccupancyGrid& belief, const std::vector<uint8_t>& inflated, const Eigen::Vector2d& start,
                     const PathOptions& options, const SettleFn& settle);

  /// After DistanceField(): the shortest path of that field from its start to
  /// the cell of `goal` (cell centres after the start's cell, as Plan() gives).
  /// Returns false if the cell was not reached or no field was computed.
  bool PathInField(const GridGeometry& geometry, const Eigen::Vector2d& goal, std::vector<Eigen::Vector2d>* path) const;

  static constexpr float kUnreachable = std::numeric_limits<float>::infinity();

 private:
  /// Plan()'s start: validates the inputs, resizes A*'s buffers (g_, parent_, stamp_) for
  /// the grid and starts a new epoch; returns the start cell index. The fields need only
  /// the checks (field_search::CheckedStart): their arrays are the padded grid's.
  int32_t Begin(const OccupancyGrid& belief, const std::vector<uint8_t>& inflated, const Eigen::Vector2d& start,
                const PathOptions& options);
  /// Best-first search from the start cell; stops when `goal` (>= 0) is
  /// popped. Uses the octile heuristic towards `goal`, or none if goal < 0.
  bool Search(const OccupancyGrid& belief, const std::vector<uint8_t>& inflated, int32_t start, int32_t goal,
              const PathOptions& options);
  /// DistanceField() without paths, on the thread's scratch. The field is a Dijkstra search
  /// with one FIFO queue per step cost (a step costs one of four values, orthogonal or
  /// diagonal, inside the inflation band or not, and cells leave the queue in nondecreasing
  /// cost, so each queue stays sorted: O(1) per queue operation) on a padded copy of the grid.
  /// Each cell's step class (blocked, plain, inflated) is looked up once per call and the
  /// one-cell border of blocked cells needs no bounds checks, divisions or epoch stamps.
  /// Writes `dist` directly. SettleInOrder() and DistanceField() with paths run the same search.
  void FieldWithoutPaths(const OccupancyGrid& belief, const std::vector<uint8_t>& inflated, int32_t start,
                         const PathOptions& options, std::vector<float>* dist);

  std::vector<double> g_;        ///< best cost found, metres; valid iff stamp_ == epoch_
  std::vector<int32_t> parent_;  ///< predecessor cell; valid iff stamp_ == epoch_
  std::vector<uint32_t> stamp_;  ///< epoch in which g_/parent_ were written
  uint32_t epoch_ = 0;
  int32_t field_start_ = -1;     ///< start cell of the last DistanceField with paths (-1: none since the last Plan)
  double field_max_cost_m_ = 0.0;  ///< its max_cost_m
  double field_inflation_penalty_ = 0.0;  ///< its inflation_penalty
  GridGeometry field_geometry_;           ///< its grid
 public:
  /// A field search's grid, padded by a one-cell border of blocked cells ((width + 2) x
  /// (height + 2)): each cell's step class (0 blocked, 1 plain, 2 inflated) and exact cost
  /// (infinity: not reached). A search rewrites only the box of cells a path within its
  /// max_cost_m can touch; outside it the arrays keep earlier searches' values.
  struct PaddedField {
    std::vector<uint8_t> step_class;
    std::vector<double> cost;
    int width = -1, height = -1;  // the grid the arrays are laid out for (border included)
    int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  // the last search's box, grid cells, inclusive
  };
  /// A field search's queues, one FIFO per step cost (orthogonal, diagonal, each plain or into
  /// the inflation band: cells leave the search in nondecreasing cost, so each stays sorted),
  /// and where the search stands in them.
  struct FieldQueues {
    std::vector<double> cost[4];
    std::vector<int32_t> cell[4];
    size_t head[4] = {0, 0, 0, 0}, tail[4] = {0, 0, 0, 0};
    double settled_cost = -1.0;  ///< cost of the last cell settled (-1: none); no cell costing as little changes
    bool done = false;           ///< every cell within max_cost_m is settled
  };

 private:
  /// The last DistanceField with paths, from which PathInField() recovers each cell's predecessor.
  PaddedField field_;
  /// Binary min-heap of packed entries: bits of the key f = g + h (metres,
  /// >= 0, so its bit pattern orders like the value), then of h (tie-break:
  /// nearer the goal first), then the cell index (deterministic ties).
  std::vector<unsigned __int128> heap_;
};

}  // namespace dexplore
