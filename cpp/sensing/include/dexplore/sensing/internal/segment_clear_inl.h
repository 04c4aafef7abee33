#pragma once
// Supercover traversal of a segment over grid cells (Amanatides-Woo with
// both cells visited when the segment passes exactly through a corner).
#include <cmath>
#include <limits>

namespace dexplore {

template <typename Blocked>
bool SegmentClear(const GridGeometry& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b, Blocked blocked) {
  const double res = g.resolution;
  const double ax = (a.x() - g.origin.x()) / res, ay = (a.y() - g.origin.y()) / res;
  const double bx = (b.x() - g.origin.x()) / res, by = (b.y() - g.origin.y()) / res;
  int ix = static_cast<int>(std::floor(ax)), iy = static_cast<int>(std::floor(ay));
  const int ex = static_cast<int>(std::floor(bx)), ey = static_cast<int>(std::floor(by));
  const double dx = bx - ax, dy = by - ay;
  const int sx = dx > 0 ? 1 : (dx < 0 ? -1 : 0), sy = dy > 0 ? 1 : (dy < 0 ? -1 : 0);
  const double inf = std::numeric_limits<double>::infinity();
  const double tdx = sx != 0 ? std::abs(1.0 / dx) : inf, tdy = sy != 0 ? std::abs(1.0 / dy) : inf;
  double tx = sx > 0 ? (ix + 1 - ax) * tdx : (sx < 0 ? (ax - ix) * tdx : inf);
  double ty = sy > 0 ? (iy + 1 - ay) * tdy : (sy < 0 ? (ay - iy) * tdy : inf);
  auto check = [&](int x, int y) { return g.InBounds(x, y) && !blocked(g.Index(x, y)); };
  if (!check(ix, iy)) return false;
  int steps = std::abs(ex - ix) + std::abs(ey - iy);
  while (steps > 0) {
    if (std::abs(tx - ty) < 1e-12) {  // through a corner: both side cells count
      if (!check(ix + sx, iy) || !check(ix, iy + sy)) return false;
      ix += sx; iy += sy; tx += tdx; ty += tdy; steps -= 2;
    } else if (tx < ty) {
      ix += sx; tx += tdx; --steps;
    } else {
      iy += sy; ty += tdy; --steps;
    }
    if (!check(ix, iy)) return false;
  }
  return true;
}

}  // namespace dexplore
