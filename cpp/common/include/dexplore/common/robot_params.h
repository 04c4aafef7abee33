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

  /// The member list (common/param_list.h); config group "robot" (lidar is group "lidar").
  template <class V>
  static void Fields(V&& v) {
    v("speed_mps", &RobotParams::speed_mps, "m/s", "cruise speed", Positive());
    v("diameter_m", &RobotParams::diameter_m, "metres", "robot diameter", Positive());
    v("inflation_factor", &RobotParams::inflation_factor, "",
      "obstacle inflation radius as a multiple of the diameter", AtLeast(0));
  }
  /// ValidateFields for "robot" and "lidar". @throws std::invalid_argument.
  void Validate() const {
    ValidateFields(*this, "robot");
    ValidateFields(lidar, "lidar");
  }
};

}  // namespace dexplore
