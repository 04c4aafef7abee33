#pragma once
/// @file lidar.h
/// 360-degree planar lidar cast on a ground-truth grid into a belief map.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "dexplore/map/occupancy_grid.h"

namespace dexplore {

struct LidarParams {
  int beams = 360;        ///< beams per revolution, evenly spaced, beam 0 along +x
  double range_m = 8.0;   ///< maximum range, metres
};

/// A lidar for one grid geometry. Rays are precomputed once as lists of cell
/// offsets from the sensor's cell (the sensor sits at its cell's centre), so a
/// scan is a walk over flat arrays with no allocation. A beam marks every cell
/// it crosses free and stops at the first occupied cell, which it marks
/// occupied; nothing beyond it is observed.
class Lidar {
 public:
  /// @throws std::invalid_argument if beams < 1 or range_m <= 0.
  Lidar(const LidarParams& params, const GridGeometry& geometry);

  const LidarParams& params() const { return params_; }

  /// Casts one scan from `position` (metres) on `truth` into `belief` (same
  /// geometry; Observe() semantics). If `observed` is given, the index of every
  /// cell the scan observed is appended (cells seen by several beams may
  /// repeat). Returns the number of cells newly known in `belief`.
  /// A sensor outside the grid observes nothing.
  int64_t Scan(const OccupancyGrid& truth, const Eigen::Vector2d& position, OccupancyGrid* belief,
               std::vector<int32_t>* observed = nullptr) const;

 private:
  // ... implementation-defined ray tables ...
  LidarParams params_;
  GridGeometry geometry_;
  struct RayCell {
    int32_t offset;  // linear index offset from the sensor cell
    int16_t dx, dy;  // cell offset, for bounds checks near the border
  };
  std::vector<RayCell> ray_cells_;      // all rays, concatenated
  std::vector<int32_t> ray_begin_;      // beams + 1 entries into ray_cells_
  int reach_cells_ = 0;                 // max |dx|, |dy| over all rays
};

}  // namespace dexplore
