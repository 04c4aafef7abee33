#pragma once
/// @file mmpf_wavefront.h
/// Wave-front (unit-cost breadth-first) distance over known-free cells, the
/// distance MMPF (Yu et al., ICRA 2021) weights its targets by.

#include "dexplore/navigation/frontiers.h"
#include <cstdint>
#include <vector>

#include "dexplore/map/occupancy_grid.h"

namespace dexplore {

/// Reusable BFS state for one grid size (no allocation per query after the
/// first). Only known-free cells are entered; a source cell is always
/// settled at 0 steps whatever its state.
class WaveFront {
 public:
  static constexpr int32_t kUnreached = -1;

  /// Steps from the nearest source to every cell (4- or 8-neighbour, every
  /// step costs 1; diagonal steps need no free orthogonal neighbour), or
  /// kUnreached. `steps` is resized to one entry per cell.
  /// @throws std::invalid_argument if a source index is outside the grid.
  void Compute(const OccupancyGrid& belief, const std::vector<int>& sources, bool eight_connected,
               std::vector<int32_t>* steps);

 private:
  std::vector<int32_t> queue_;
};

// OpenFrontierCells (dropping corner-only frontier cells) lives in dexplore/navigation/frontiers.h.

}  // namespace dexplore
