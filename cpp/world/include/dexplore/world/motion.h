#pragma once
/// @file motion.h
/// The simulated robots' kinematics: a body drives along the path its agent
/// handed out, at constant speed, and stops in front of a cell that is
/// occupied in the ground truth (an obstacle its agent has not seen yet; the
/// agent replans once its lidar sees it).

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "dexplore/map/occupancy_grid.h"

namespace dexplore {

/// Moves `*position` along path[*next..] by at most `budget_m` metres,
/// advancing `*next` past every point reached and setting `*heading_rad` to
/// the direction of the last motion. Stops before a point whose truth cell
/// is occupied or outside the map. Returns the distance moved, metres.
double FollowPath(const OccupancyGrid& truth, const std::vector<Eigen::Vector2d>& path, size_t* next,
                  Eigen::Vector2d* position, double* heading_rad, double budget_m);

}  // namespace dexplore
