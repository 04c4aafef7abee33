#pragma once
/// @file frontiers.h
/// Frontier detection and clustering on a belief map.

#include <Eigen/Core>
#include <vector>

#include "dexplore/map/occupancy_grid.h"

namespace dexplore {

/// A connected component (8-connected) of frontier cells.
struct FrontierCluster {
  std::vector<int> cells;     ///< linear indices
  Eigen::Vector2d centroid;   ///< mean of the cell centres, metres (may lie off the frontier)
  int nearest_cell_to_centroid = -1;  ///< the member cell closest to the centroid
};

/// Frontier cells: known-free cells with at least one unknown 8-neighbour.
/// Returned in increasing index order (deterministic).
std::vector<int> FindFrontierCells(const OccupancyGrid& belief);

/// Clusters frontier cells into 8-connected components, ordered by their
/// smallest cell index; clusters smaller than `min_size` cells are dropped.
/// Each cluster lists its cells in increasing index order; duplicate input
/// indices are ignored and the input order does not matter. Ties for
/// nearest_cell_to_centroid go to the smallest index.
/// @throws std::invalid_argument if a frontier cell index is outside the grid.
std::vector<FrontierCluster> ClusterFrontiers(const OccupancyGrid& belief, const std::vector<int>& frontier_cells,
                                              int min_size = 1);

/// Keeps the frontier cells whose unknown space a sensor can reach: a cell
/// with an unknown 4-neighbour, or an unknown diagonal neighbour whose two
/// shared orthogonal neighbours are not both occupied. The dropped cells only
/// touch unknown space through an obstacle's corner (e.g. the unobservable
/// inside of a thicket): no visit resolves them, so a method that goes to
/// frontier cells would circle the obstacle forever. Order is preserved.
std::vector<int> OpenFrontierCells(const OccupancyGrid& belief, const std::vector<int>& frontier_cells);

}  // namespace dexplore
