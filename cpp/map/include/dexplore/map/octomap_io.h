#pragma once
/// @file octomap_io.h
/// OctoMap interop: export a belief map as a .bt, import a .bt/.ot as a 2-D grid.

#include <string>

#include "dexplore/map/occupancy_grid.h"

namespace dexplore {

/// Writes `grid` as a binary OctoMap (.bt) at the grid's resolution: above
/// every known cell, the voxels whose centres lie in [z_min, z_max] (metres;
/// at least one layer), occupied or free; unknown cells are left out.
/// @throws std::invalid_argument unless z_min < z_max;
/// std::runtime_error on I/O failure or a map beyond OctoMap's extent.
void ExportOctomap(const OccupancyGrid& grid, const std::string& path, double z_min = 0.0, double z_max = 0.5);

struct OctomapSlice {
  double z_min = 0.1;         ///< lower edge of the height band, metres
  double z_max = 1.0;         ///< upper edge of the height band, metres
  double resolution = 0.0;    ///< output cell size; <= 0: the octree's resolution
};

/// Reads a .bt or .ot OctoMap and slices the height band into a 2-D grid over
/// the map's x-y bounding box (origin on the octree's voxel grid): a cell is
/// occupied if any occupied voxel overlapping the band overlaps it, else free
/// if any free voxel does, else unknown. Pruned (larger) leaves cover every
/// cell they overlap. @throws std::invalid_argument unless z_min < z_max.
/// @throws std::runtime_error naming the file if it is missing, corrupt, not
/// an OcTree, or empty in the band.
OccupancyGrid ImportOctomap(const std::string& path, const OctomapSlice& slice = {});

}  // namespace dexplore
