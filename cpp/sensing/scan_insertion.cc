#include "dexplore/sensing/scan_insertion.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

#include "dexplore/map/grid_traversal.h"

namespace dexplore {

namespace {
// A cell a beam crosses over less than this (cells along the beam) is a sliver
// by a corner: under the sender's angle rounding the beam may have passed the
// corner's other side instead, so the cell is not marked.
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
  // A hit beam ends in the cell containing stop + slack at the latest; a beam
  // without a hit marks every cell it enters up to stop.
  GridTraversal walk({fx, fy}, {c, s}, hit ? stop + slack : stop);
  for (TraversedCell cell; walk.Next(&cell);) {
    const bool inside = g.InBounds(cell.x, cell.y);
    if (cell.entry == CellEntry::kCornerSide) {
      // Through an exact corner both side cells are free (the sender's beam
      // would have stopped at either), unless the reading ends on the corner:
      // which side it hit is unknown.
      if (hit && std::abs(cell.enter - stop) <= slack) return;
      if (inside) mark(g.Index(cell.x, cell.y), Cell::kFree);
      continue;
    }
    if (!inside) return;  // the beam left the grid
    const int index = g.Index(cell.x, cell.y);
    const bool sliver = cell.entry != CellEntry::kStart && cell.exit - cell.enter < kNearCorner;
    if (hit && (cell.enter >= stop - slack || cell.exit > stop + slack)) {
      if (!(sliver && cell.enter >= stop - slack)) mark(index, Cell::kOccupied);
      return;
    }
    if (!sliver) mark(index, Cell::kFree);
  }
}
// Beam directions of the last scan layout seen by this thread: a simulated
// lidar (and a robot's fixed-yaw scans) repeats the same angles every scan, and
// the sines and cosines were a sixth of an episode's time. Recomputed from the
// same expressions whenever the layout changes, so results are unchanged.
struct BeamDirections {
  double yaw = std::numeric_limits<double>::quiet_NaN();
  double angle_min = 0.0, angle_increment = 0.0;
  std::vector<double> c, s;
  void Update(const RangeScan& scan) {
    if (yaw == scan.yaw && angle_min == scan.angle_min && angle_increment == scan.angle_increment &&
        c.size() == scan.num_ranges)
      return;
    yaw = scan.yaw;
    angle_min = scan.angle_min;
    angle_increment = scan.angle_increment;
    c.resize(scan.num_ranges);
    s.resize(scan.num_ranges);
    for (size_t i = 0; i < scan.num_ranges; ++i) {
      const double angle = scan.yaw + scan.angle_min + static_cast<double>(i) * scan.angle_increment;
      c[i] = std::cos(angle);
      s[i] = std::sin(angle);
    }
  }
};
thread_local BeamDirections tl_directions;

// True iff every cell of the grid within `reach` cells (Chebyshev) of cell (cx, cy) is known.
// Eight cells at a time: a word has a zero byte (an unknown cell) iff the classic bit trick fires.
bool FootprintKnown(const OccupancyGrid& belief, int cx, int cy, int reach) {
  const GridGeometry& g = belief.geometry();
  const int x0 = std::max(cx - reach, 0), x1 = std::min(cx + reach, g.width - 1);
  const int y0 = std::max(cy - reach, 0), y1 = std::min(cy + reach, g.height - 1);
  const uint8_t* cells = belief.cells().data();
  constexpr uint64_t kLow = 0x0101010101010101ULL, kHigh = 0x8080808080808080ULL;
  for (int y = y0; y <= y1; ++y) {
    const uint8_t* p = cells + static_cast<size_t>(y) * static_cast<size_t>(g.width) + x0;
    const uint8_t* end = p + (x1 - x0 + 1);
    for (; p + 8 <= end; p += 8) {
      uint64_t w;
      std::memcpy(&w, p, 8);
      if ((w - kLow) & ~w & kHigh) return false;
    }
    for (; p < end; ++p)
      if (*p == 0) return false;
  }
  return true;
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
  // A beam from inside the grid leaves it within its diagonal, so a longer
  // range changes nothing; bounded, the cell counts below fit an int for any finite range_max.
  const double max_cells = std::min(scan.range_max / g.resolution, std::hypot(g.width, g.height) + 2.0);
  BeamDirections& dir = tl_directions;
  dir.Update(scan);
  // Observe() only raises a cell (unknown < free < occupied). Where every cell a beam
  // can enter is known already, marking free changes nothing: only the cells hit
  // beams end on can change, so beams without a hit are counted but not walked.
  const int reach = static_cast<int>(std::ceil(max_cells)) + 2;
  const bool known = FootprintKnown(*belief, static_cast<int>(fx), static_cast<int>(fy), reach);
  for (size_t i = 0; i < scan.num_ranges; ++i) {
    const double r = scan.ranges[i];
    if (std::isnan(r) || r < scan.range_min || r < 0.0) {
      ++stats.beams_skipped;
      continue;
    }
    ++stats.beams_used;
    const bool hit = r < scan.range_max;
    if (known && !hit) continue;
    const double stop = hit ? r / g.resolution : max_cells;
    // Readings are float: allow a few ulps of the reading plus a tiny fraction of a cell.
    const double slack = 1e-4 + 4.0 * std::numeric_limits<float>::epsilon() * stop;
    Beam(g, fx, fy, dir.c[i], dir.s[i], hit, stop, slack, mark);
  }
  return stats;
}

}  // namespace dexplore
