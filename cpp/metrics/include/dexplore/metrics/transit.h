#pragma once
/// @file transit.h
/// Transit cells of a world (docs/design.md section 4): where robots pass
/// through rather than explore, defined on the ground truth in metres.

#include <cstdint>
#include <vector>

#include "dexplore/map/occupancy_grid.h"

namespace dexplore {

/// The passage width below which free space is transit, metres (corridors,
/// doors and the gaps between buildings or trees; the tunnel world's galleries
/// are 3.5-5 m wide, so it sets 5 m: python/dexplore/config.py WORLD_DEFAULTS).
constexpr double kTransitPassageWidthM = 3.0;

/// Transit cells of `truth`: free cells in no free disc of diameter
/// `passage_width_m`, i.e. free space minus its morphological opening by a
/// disc of radius passage_width_m / 2. Rooms, halls and open ground (where such
/// a disc fits) are not transit; passages narrower than the width are. Cell
/// centres are what is measured (exact Euclidean distance transforms), so the
/// rule does not depend on the cell size beyond a cell. Outside the map counts
/// as blocked. Returns one entry per cell, 1 = transit.
std::vector<uint8_t> TransitCells(const OccupancyGrid& truth, double passage_width_m = kTransitPassageWidthM);

/// Squared Euclidean distance (in cells) from every cell to the nearest cell
/// with `source[i] != 0` (Felzenszwalb and Huttenlocher's exact transform);
/// cells outside the grid are sources if `outside_is_source`.
std::vector<double> SquaredDistanceToSources(const GridGeometry& geometry, const std::vector<uint8_t>& source,
                                             bool outside_is_source);

}  // namespace dexplore
