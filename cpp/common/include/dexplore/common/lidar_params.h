#pragma once
/// @file lidar_params.h
/// Parameters of the onboard lidar (the Lidar itself is in sensing/lidar.h).

#include "dexplore/common/param_list.h"

namespace dexplore {

struct LidarParams {
  int beams = 360;        ///< beams per revolution, evenly spaced, beam 0 along +x
  double range_m = 8.0;   ///< maximum range, metres
  // A real sensor's imperfections (simulation only; all off by default, which is the ideal
  // lidar: every step, exact ranges). docs/design.md, "The simulated robot".
  double range_min_m = 0.0;       ///< returns closer than this read 0 (no reading), metres
  double noise_sigma_m = 0.0;     ///< Gaussian range noise on every return, metres
  double dropout = 0.0;           ///< probability that a beam returns nothing (reads 0, as an LDS-01 does)
  double rate_hz = 0.0;           ///< scans per second; 0 = one per time step
  bool motion_distortion = false; ///< a scan takes 1 / rate_hz: a turning robot rotates during it
  bool deskew = false;            ///< undo the distortion with odometry (what is left: odometry's error)
  /// True iff any imperfection is on.
  bool imperfect() const {
    return range_min_m > 0.0 || noise_sigma_m > 0.0 || dropout > 0.0 || rate_hz > 0.0 || motion_distortion;
  }

  /// The member list (common/param_list.h); config group "lidar".
  template <class V>
  static void Fields(V&& v) {
    v("beams", &LidarParams::beams, "count", "beams per revolution, evenly spaced, beam 0 along +x",
      InRange(1, 100000));
    v("range_m", &LidarParams::range_m, "metres", "maximum range", Positive());
    v("range_min_m", &LidarParams::range_min_m, "metres", "returns closer than this read 0 (no reading); simulation",
      AtLeast(0));
    v("noise_sigma_m", &LidarParams::noise_sigma_m, "metres", "Gaussian range noise on every return; simulation",
      InRange(0, 1));
    v("dropout", &LidarParams::dropout, "probability",
      "probability that a beam returns nothing (reads 0, as an LDS-01 does); simulation", InRange(0, 1, "[)"));
    v("rate_hz", &LidarParams::rate_hz, "Hz", "scans per second; 0 = one per time step; simulation",
      InRange(0, 1000));
    v("motion_distortion", &LidarParams::motion_distortion, "bool",
      "a scan takes 1 / rate_hz and a turning robot rotates during it (needs rate_hz > 0); simulation", Any());
    v("deskew", &LidarParams::deskew, "bool",
      "undo motion distortion with odometry, leaving odometry's own error; simulation", Any());
  }
};

}  // namespace dexplore
