#include "dexplore/sensing/radio.h"

namespace dexplore {

bool CanTalk(const OccupancyGrid& truth, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
             const RadioParams& params) {
  const GridGeometry& g = truth.geometry();
  if (!a.allFinite() || !b.allFinite() || !g.Contains(a) || !g.Contains(b)) return false;
  if (!((a - b).norm() <= params.range_m)) return false;
  return SegmentClear(g, a, b, [&truth](int index) { return truth.IsOccupied(index); });
}

}  // namespace dexplore
