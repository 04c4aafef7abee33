#include "dexplore/sensing/scan_insertion.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace dexplore {

namespace {
constexpr double kCornerEps = 1e-9;  // |tx - ty| below this (cells) is an exact corner
// A beam entering its hit cell this close to a corner (cells) may have entered
// the neighbour instead (angle rounding in the sender): the hit cell is ambiguous.
constexpr double kNearCorner = 1e-4;

struct Marker {
  OccupancyGrid* belief;
  std::vector<int32_t>* changed;
  ScanInsertStats* stats;
  void operator()(int index, Cell value) const {
    const Cell before = belief->at(index);
    if (belief->Observe(index, value)) ++stats->newly_known;
    if (belief->at(index) != before) {
      ++stats->changed;
      if (changed != nullptr) changed->push_back(index);
    }
  }
};

// One beam; distances are in cells along the beam.
void Beam(const GridGeometry& g, double fx, double fy, double c, double s, bool hit, double stop, double slack,
          const Marker& mark) {
  const double inf = std::numeric_limits<double>::infinity();
  int ix = static_cast<int>(std::floor(fx)), iy = static_cast<int>(std::floor(fy));
  const int sx = c > 0 ? 1 : (c < 0 ? -1 : 0), sy = s > 0 ? 1 : (s < 0 ? -1 : 0);
  const double tdx = sx != 0 ? 1.0 / std::abs(c) : inf, tdy = sy != 0 ? 1.0 / std::abs(s) : inf;
  double tx = sx > 0 ? (ix + 1 - fx) * tdx : (sx < 0 ? (fx - ix) * tdx : inf);
  double ty = sy > 0 ? (iy + 1 - fy) * tdy : (sy < 0 ? (fy - iy) * tdy : inf);
  double t_in = 0.0;
  bool near_corner = false;  // entered the current cell close to a corner
  while (true) {
    const double t_out = std::min(tx, ty);
    const int index = g.Index(ix, iy);
    if (hit && (t_in >= stop - slack || t_out > stop + slack)) {
      if (!(near_corner && t_in >= stop - slack)) mark(index, Cell::kOccupied);
      return;
    }
    if (!near_corner) mark(index, Cell::kFree);
    if (!hit && t_out > stop) return;
    near_corner = std::abs(tx - ty) < kNearCorner;
    if (std::abs(tx - ty) < kCornerEps) {
      if (hit && std::abs(t_out - stop) <= slack) return;  // ends on a corner: side unknown
      if (g.InBounds(ix + sx, iy)) mark(g.Index(ix + sx, iy), Cell::kFree);
      if (g.InBounds(ix, iy + sy)) mark(g.Index(ix, iy + sy), Cell::kFree);
      ix += sx;
      iy += sy;
      tx += tdx;
      ty += tdy;
    } else if (tx < ty) {
      ix += sx;
      tx += tdx;
    } else {
      iy += sy;
      ty += tdy;
    }
    if (!g.InBounds(ix, iy)) return;
    t_in = t_out;
  }
}
}  // namespace

ScanInsertStats InsertScan(const RangeScan& scan, OccupancyGrid* belief, std::vector<int32_t>* changed) {
  if (belief == nullptr) throw std::invalid_argument("InsertScan: belief must not be null");
  if (scan.ranges == nullptr && scan.num_ranges > 0)
    throw std::invalid_argument("InsertScan: ranges is null but num_ranges > 0");
  ScanInsertStats stats;
  const GridGeometry& g = belief->geometry();
  const double fx = (scan.origin.x() - g.origin.x()) / g.resolution;
  const double fy = (scan.origin.y() - g.origin.y()) / g.resolution;
  const bool sane = std::isfinite(scan.yaw) && std::isfinite(scan.angle_min) && std::isfinite(scan.angle_increment) &&
                    std::isfinite(scan.range_max) && scan.range_max > 0.0;
  const bool inside = fx >= 0.0 && fy >= 0.0 && fx < g.width && fy < g.height;  // false for NaN
  if (!sane || !inside) {
    stats.beams_skipped = static_cast<int>(scan.num_ranges);
    return stats;
  }
  const Marker mark{belief, changed, &stats};
  const double max_cells = scan.range_max / g.resolution;
  for (size_t i = 0; i < scan.num_ranges; ++i) {
    const double r = scan.ranges[i];
    if (std::isnan(r) || r < scan.range_min || r < 0.0) {
      ++stats.beams_skipped;
      continue;
    }
    ++stats.beams_used;
    const double angle = scan.yaw + scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    const bool hit = r < scan.range_max;
    const double stop = hit ? r / g.resolution : max_cells;
    // Readings are float: allow a few ulps of the reading plus a tiny fraction of a cell.
    const double slack = 1e-4 + 4.0 * std::numeric_limits<float>::epsilon() * stop;
    Beam(g, fx, fy, std::cos(angle), std::sin(angle), hit, stop, slack, mark);
  }
  return stats;
}

}  // namespace dexplore
