#pragma once
/// @file path_planner.h
/// Shortest paths on an inflated belief map (A* and Dijkstra, 8-connected).

#include <Eigen/Core>
#include <cstdint>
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
};

/// Reusable search state for one grid geometry (no allocation per query after
/// the first). Steps: 8-connected, no corner cutting past an occupied cell;
/// occupied cells are never entered; the start cell is always allowed.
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

  static constexpr float kUnreachable = std::numeric_limits<float>::infinity();

 private:
  std::vector<float> g_;
  std::vector<int32_t> parent_;
  std::vector<uint32_t> stamp_;
  uint32_t epoch_ = 0;
  std::vector<std::pair<float, int32_t>> heap_;
};

}  // namespace dexplore
