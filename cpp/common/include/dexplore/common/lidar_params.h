#pragma once
/// @file lidar_params.h
/// Parameters of the onboard lidar (the Lidar itself is in sensing/lidar.h).

namespace dexplore {

struct LidarParams {
  int beams = 360;        ///< beams per revolution, evenly spaced, beam 0 along +x
  double range_m = 8.0;   ///< maximum range, metres
};

}  // namespace dexplore
