#pragma once
/// @file robot_params.h
/// Physical parameters of a robot, shared by every method and both harnesses.

#include "dexplore/common/lidar_params.h"

namespace dexplore {

/// Physical parameters of a robot, shared by every method.
struct RobotParams {
  double speed_mps = 1.0;          ///< cruise speed, m/s
  double diameter_m = 1.0;         ///< robot diameter, metres
  double inflation_factor = 0.75;  ///< obstacle inflation radius = factor x diameter
  LidarParams lidar;               ///< onboard lidar
  double inflation_radius_m() const { return inflation_factor * diameter_m; }
};

}  // namespace dexplore
