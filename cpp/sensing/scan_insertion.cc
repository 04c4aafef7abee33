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

// Raises cells under OccupancyGrid::Observe()'s rule, counting in its own fields: the beams'
// hot loop then keeps its state in registers (a byte store through the grid could alias any
// field it read from memory, so everything was loaded again after each one).
struct Marker {
  uint8_t* cells;
  std::vector<int32_t>* changed;
  int64_t newly_known = 0;
  int64_t changes = 0;
  void operator()(int index, Cell value) {
    const uint8_t v = static_cast<uint8_t>(value);
    const uint8_t before = cells[index];
    if (v <= before) return;
    cells[index] = v;
    newly_known += before == static_cast<uint8_t>(Cell::kUnknown);
    ++changes;
    if (changed != nullptr) changed->push_back(index);
  }
};

// One beam; distances are in cells along the beam. The grid is `width` x `height` cells.
void Beam(int width, int height, double fx, double fy, double c, double s, bool hit, double stop, double slack,
          Marker& mark) {
  // A hit beam ends in the cell containing stop + slack at the latest; a beam
  // without a hit marks every cell it enters up to stop.
  GridTraversal walk({fx, fy}, {c, s}, hit ? stop + slack : stop);
  const auto inside = [width, height](int x, int y) {
    return static_cast<unsigned>(x) < static_cast<unsigned>(width) &&
           static_cast<unsigned>(y) < static_cast<unsigned>(height);
  };
  const double hit_from = stop - slack, hit_by = stop + slack;
  for (TraversedCell cell; walk.Next(&cell);) {
    if (cell.entry == CellEntry::kCornerSide) {
      // Through an exact corner both side cells are free (the sender's beam
      // would have stopped at either), unless the reading ends on the corner:
      // which side it hit is unknown.
      if (hit && std::abs(cell.enter - stop) <= slack) return;
      if (inside(cell.x, cell.y)) mark(cell.y * width + cell.x, Cell::kFree);
      continue;
    }
    if (!inside(cell.x, cell.y)) return;  // the beam left the grid
    const int index = cell.y * width + cell.x;
    const bool sliver = cell.entry != CellEntry::kStart && cell.exit - cell.enter < kNearCorner;
    if (hit && (cell.enter >= hit_from || cell.exit > hit_by)) {
      if (!(sliver && cell.enter >= hit_from)) mark(index, Cell::kOccupied);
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
// Not inlined: inlined, GCC recomputes a thread_local's address (a call into the dynamic linker,
// from a shared library) for every beam instead of keeping it in a register.
__attribute__((noinline)) BeamDirections& ThreadDirections() {
  static thread_local BeamDirections directions;
  return directions;
}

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
  const int width = g.width, height = g.height;
  // A beam from inside the grid leaves it within its diagonal, so a longer
  // range changes nothing; bounded, the cell counts below fit an int for any finite range_max.
  const double max_cells = std::min(scan.range_max / g.resolution, std::hypot(g.width, g.height) + 2.0);
  BeamDirections& dir = ThreadDirections();
  dir.Update(scan);
  // Observe() only raises a cell (unknown < free < occupied). Where every cell a beam
  // can enter is known already, marking free changes nothing: only the cells hit
  // beams end on can change, so beams without a hit are counted but not walked.
  const int reach = static_cast<int>(std::ceil(max_cells)) + 2;
  const bool known = FootprintKnown(*belief, static_cast<int>(fx), static_cast<int>(fy), reach);
  const double resolution = g.resolution;
  int beams_used = 0, beams_skipped = 0;
  Marker mark{nullptr, changed};
  const float* const ranges = scan.ranges;
  const size_t beams = scan.num_ranges;
  const double range_min = scan.range_min, range_max = scan.range_max;
  const double* const cosines = dir.c.data();
  const double* const sines = dir.s.data();
  belief->ObserveAll([&](uint8_t* cells) {
    mark.cells = cells;
    for (size_t i = 0; i < beams; ++i) {
      const double r = ranges[i];
      if (std::isnan(r) || r < range_min || r < 0.0) {
        ++beams_skipped;
        continue;
      }
      ++beams_used;
      const bool hit = r < range_max;
      if (known && !hit) continue;
      const double stop = hit ? r / resolution : max_cells;
      // Readings are float: allow a few ulps of the reading plus a tiny fraction of a cell.
      const double slack = 1e-4 + 4.0 * std::numeric_limits<float>::epsilon() * stop;
      Beam(width, height, fx, fy, cosines[i], sines[i], hit, stop, slack, mark);
    }
    return mark.newly_known;
  });
  stats.newly_known = mark.newly_known;
  stats.changed = mark.changes;
  stats.beams_used = beams_used;
  stats.beams_skipped = beams_skipped;
  return stats;
}

}  // namespace dexplore
