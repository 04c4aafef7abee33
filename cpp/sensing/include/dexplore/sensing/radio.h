#pragma once
/// @file radio.h
/// Line-of-sight radio between robots.

#include <Eigen/Core>

#include "dexplore/common/param_list.h"
#include "dexplore/map/occupancy_grid.h"

namespace dexplore {

struct RadioParams {
  double range_m = 15.0;  ///< maximum link distance, metres
  double loss = 0.0;      ///< probability that one copy (one receiver) of a broadcast is lost
  double delay_s = 0.0;   ///< latency, seconds of sim time (0: at the receiver's next tick)

  /// The member list (common/param_list.h); config group "radio".
  template <class V>
  static void Fields(V&& v) {
    v("range_m", &RadioParams::range_m, "metres", "maximum link distance", Positive());
    v("loss", &RadioParams::loss, "probability",
      "probability that one copy of a broadcast (one receiver) is lost, drawn from a seeded stream per receiver",
      InRange(0, 1, "[)"));
    v("delay_s", &RadioParams::delay_s, "seconds", "latency in sim time; 0 = at the receiver's next tick",
      AtLeast(0));
  }
};

/// True iff |a - b| <= range and the straight segment a-b crosses no occupied
/// cell of `truth` (every cell the segment touches is checked, supercover).
/// Points outside the grid cannot talk.
bool CanTalk(const OccupancyGrid& truth, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
             const RadioParams& params);

/// True iff the straight segment a-b crosses no cell for which `blocked` is
/// true and stays on the grid (GridTraversal::Segment, endpoints included;
/// through an exact corner either side cell blocks). Shared by the radio and
/// by planners that test straight-line feasibility.
template <typename Blocked>
bool SegmentClear(const GridGeometry& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b, Blocked blocked);

}  // namespace dexplore

#include "dexplore/sensing/internal/segment_clear_inl.h"
