#pragma once
// SegmentClear (declared in radio.h): the segment's cells by GridTraversal,
// so a segment through a cell corner is blocked by either side cell.
#include "dexplore/map/grid_traversal.h"

namespace dexplore {

template <typename Blocked>
bool SegmentClear(const GridGeometry& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b, Blocked blocked) {
  GridTraversal walk = GridTraversal::Segment(g, a, b);
  TraversedCell cell;
  if (!walk.Next(&cell)) return false;  // a or b not finite
  do {
    if (!g.InBounds(cell.x, cell.y) || blocked(g.Index(cell.x, cell.y))) return false;
  } while (walk.Next(&cell));
  return true;
}

}  // namespace dexplore
