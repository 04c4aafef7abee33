#pragma once
/// @file scan_insertion.h
/// Inserting a real range scan (e.g. a ROS LaserScan, or the scan_t a daemon
/// receives) into a belief map, as opposed to Lidar, which casts on a known
/// ground truth.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dexplore/map/occupancy_grid.h"

namespace dexplore {

/// One planar scan: beam i points along yaw + angle_min + i * angle_increment
/// from `origin`. Non-owning view of the ranges.
struct RangeScan {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< sensor origin, metres, map frame
  double yaw = 0.0;              ///< sensor heading, radians, CCW from the map x axis
  double angle_min = 0.0;        ///< angle of beam 0 relative to yaw, radians
  double angle_increment = 0.0;  ///< angle between beams, radians
  double range_min = 0.0;        ///< shorter readings carry no information, metres
  double range_max = 8.0;        ///< maximum range, metres; readings >= it are "no return"
  const float* ranges = nullptr; ///< per-beam range, metres from origin (NaN = no reading)
  size_t num_ranges = 0;
};

/// What InsertScan did.
struct ScanInsertStats {
  int64_t newly_known = 0;  ///< cells that were unknown before
  int64_t changed = 0;      ///< cells whose state changed (newly known, or free -> occupied)
  int beams_used = 0;       ///< beams that contributed
  int beams_skipped = 0;    ///< NaN, below range_min, or negative readings
};

/// Inserts `scan` into `belief` with Observe() semantics (a known cell never
/// returns to unknown, occupied is never cleared). Each beam walks the cells
/// it crosses by GridTraversal (map/grid_traversal.h; through an exact grid
/// corner it touches both side cells, which a lidar stops at): cells before
/// its reading become free, the side cells of a corner passed included; a
/// reading r < range_max marks the cell the beam hits occupied: the cell it
/// enters at r (the Lidar::Ranges convention), else the cell containing the
/// end point. A cell a beam crosses over less than 1e-4 cells (a sliver by a
/// corner) is not marked, neither free nor as the hit, and a reading that
/// ends on an exact corner marks nothing occupied: which side of the corner
/// the beam passed is ambiguous under the sender's angle rounding.
/// Readings >= range_max or +inf free the cells up to range_max. The walk
/// stops where the beam leaves the grid; a sensor outside the grid observes
/// nothing. If `changed` is given, the index of every changed cell is
/// appended. Non-finite origin, yaw, angles or range_max make every beam
/// skipped. Never allocates except through `changed`.
/// @throws std::invalid_argument if belief is null, or ranges is null while num_ranges > 0.
ScanInsertStats InsertScan(const RangeScan& scan, OccupancyGrid* belief, std::vector<int32_t>* changed = nullptr);

}  // namespace dexplore
