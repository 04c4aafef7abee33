#pragma once
/// @file lidar_params.h
/// Parameters of the onboard lidar (the Lidar itself is in sensing/lidar.h).

#include "dexplore/common/param_list.h"

namespace dexplore {

struct LidarParams {
  int beams = 360;        ///< beams per revolution, evenly spaced, beam 0 along +x
  double range_m = 8.0;   ///< maximum range, metres

  /// The member list (common/param_list.h); config group "lidar".
  template <class V>
  static void Fields(V&& v) {
    v("beams", &LidarParams::beams, "count", "beams per revolution, evenly spaced, beam 0 along +x",
      InRange(1, 100000));
    v("range_m", &LidarParams::range_m, "metres", "maximum range", Positive());
  }
};

}  // namespace dexplore
