#include "dexplore/map/grid_traversal.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <ostream>
#include <utility>
#include <vector>

#include "dexplore/common/rng.h"
#include "testing/grids.h"

namespace dexplore {

std::ostream& operator<<(std::ostream& os, const TraversedCell& c) {
  static const char* const kNames[] = {"start", "edge", "corner-side", "diagonal"};
  return os << "(" << c.x << "," << c.y << " in " << c.enter << " out " << c.exit << " "
            << kNames[static_cast<int>(c.entry)] << ")";
}

namespace {

using fixtures::Geometry;

std::vector<TraversedCell> Walk(GridTraversal walk) {
  std::vector<TraversedCell> cells;
  for (TraversedCell c; walk.Next(&c);) {
    cells.push_back(c);
    if (cells.size() > 100000) break;  // a broken walk must not hang the test
  }
  return cells;
}

std::vector<TraversedCell> Walk(Eigen::Vector2d origin, Eigen::Vector2d direction, double max_t) {
  return Walk(GridTraversal(origin, direction, max_t));
}

std::vector<std::pair<int, int>> Xy(const std::vector<TraversedCell>& cells) {
  std::vector<std::pair<int, int>> out;
  for (const TraversedCell& c : cells) out.emplace_back(c.x, c.y);
  return out;
}

using Cells = std::vector<std::pair<int, int>>;

TEST(GridTraversal, AxisAlignedRaysInAllFourDirections) {
  const double kTol = 1e-12;
  // +x from the centre of cell (2, 3): enters cell 3 at 0.5, cell 4 at 1.5, ...
  const auto east = Walk({2.5, 3.5}, {1.0, 0.0}, 3.0);
  EXPECT_EQ(Xy(east), (Cells{{2, 3}, {3, 3}, {4, 3}, {5, 3}}));
  for (size_t i = 0; i < east.size(); ++i) {
    const double k = static_cast<double>(i);
    EXPECT_NEAR(east[i].enter, i == 0 ? 0.0 : k - 0.5, kTol) << east[i];
    EXPECT_NEAR(east[i].exit, k + 0.5, kTol) << east[i];
    EXPECT_EQ(east[i].entry, i == 0 ? CellEntry::kStart : CellEntry::kEdge);
    EXPECT_FALSE(east[i].corner());
  }
  EXPECT_EQ(Xy(Walk({2.5, 3.5}, {-1.0, 0.0}, 3.0)), (Cells{{2, 3}, {1, 3}, {0, 3}, {-1, 3}}));
  EXPECT_EQ(Xy(Walk({2.5, 3.5}, {0.0, 1.0}, 2.0)), (Cells{{2, 3}, {2, 4}, {2, 5}}));
  EXPECT_EQ(Xy(Walk({2.5, 3.5}, {0.0, -1.0}, 2.0)), (Cells{{2, 3}, {2, 2}, {2, 1}}));
  // Off-centre start: the first crossing comes after the distance to the boundary.
  const auto west = Walk({2.25, 3.5}, {-1.0, 0.0}, 1.0);
  ASSERT_EQ(Xy(west), (Cells{{2, 3}, {1, 3}}));
  EXPECT_NEAR(west[1].enter, 0.25, kTol);
  // The length of `direction` sets the unit: half a cell per unit of t.
  const auto slow = Walk({0.5, 0.5}, {0.5, 0.0}, 3.0);
  ASSERT_EQ(Xy(slow), (Cells{{0, 0}, {1, 0}, {2, 0}}));
  EXPECT_NEAR(slow[1].enter, 1.0, kTol);
  EXPECT_NEAR(slow[2].enter, 3.0, kTol);  // entered exactly at the end: included
}

TEST(GridTraversal, DiagonalThroughCornersYieldsBothSidesThenTheDiagonal) {
  const double s = std::sqrt(0.5);
  const auto ne = Walk({0.5, 0.5}, {s, s}, 2.2);  // corners at t = 0.707 and 2.121
  EXPECT_EQ(Xy(ne), (Cells{{0, 0}, {1, 0}, {0, 1}, {1, 1}, {2, 1}, {1, 2}, {2, 2}}));
  const std::vector<CellEntry> kinds = {CellEntry::kStart,      CellEntry::kCornerSide, CellEntry::kCornerSide,
                                        CellEntry::kDiagonal,   CellEntry::kCornerSide, CellEntry::kCornerSide,
                                        CellEntry::kDiagonal};
  for (size_t i = 0; i < ne.size(); ++i) {
    EXPECT_EQ(ne[i].entry, kinds[i]) << ne[i];
    EXPECT_EQ(ne[i].corner(), i > 0) << ne[i];
  }
  EXPECT_NEAR(ne[1].enter, std::sqrt(0.5), 1e-12);
  EXPECT_EQ(ne[1].exit, ne[1].enter);  // a side cell is only touched
  EXPECT_EQ(ne[2].enter, ne[1].enter);
  EXPECT_EQ(ne[3].enter, ne[1].enter);
  EXPECT_NEAR(ne[3].exit, 3.0 * std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(ne[0].exit, ne[1].enter, 1e-12);

  // Negative directions: the side across the x boundary still comes first.
  EXPECT_EQ(Xy(Walk({0.5, 0.5}, {-s, -s}, 1.0)), (Cells{{0, 0}, {-1, 0}, {0, -1}, {-1, -1}}));
  EXPECT_EQ(Xy(Walk({0.5, 0.5}, {-s, s}, 1.0)), (Cells{{0, 0}, {-1, 0}, {0, 1}, {-1, 1}}));
  EXPECT_EQ(Xy(Walk({0.5, 0.5}, {s, -s}, 1.0)), (Cells{{0, 0}, {1, 0}, {0, -1}, {1, -1}}));

  // The lidar's beams: cos/sin of 45 degrees differ in the last bit, still a corner every cell.
  const auto beam = Walk({0.5, 0.5}, {std::cos(M_PI / 4), std::sin(M_PI / 4)}, 30000.0);
  int sides = 0;
  for (const TraversedCell& c : beam) sides += c.entry == CellEntry::kCornerSide;
  EXPECT_EQ(sides, 2 * static_cast<int>(std::floor((30000.0 - std::sqrt(0.5)) / std::sqrt(2.0) + 1.0)));
  for (const TraversedCell& c : beam) ASSERT_TRUE(c.entry == CellEntry::kStart || c.corner()) << c;
}

TEST(GridTraversal, LatticeSlopesPassCornersAtTheirPeriod) {
  // From the corner (0, 0) along (2, 1): the ray passes the corners (2, 1), (4, 2), ...
  const Eigen::Vector2d dir = Eigen::Vector2d(2.0, 1.0).normalized();
  const double period = std::sqrt(5.0);
  const auto cells = Walk({0.0, 0.0}, dir, 2.4 * period);
  EXPECT_EQ(Xy(cells), (Cells{{0, 0}, {1, 0}, {2, 0}, {1, 1}, {2, 1}, {3, 1}, {4, 1}, {3, 2}, {4, 2}}));
  for (const TraversedCell& c : cells) {
    if (c.corner()) {
      const double k = std::round(c.enter / period);
      EXPECT_NEAR(c.enter, k * period, 1e-9) << c;  // only at the lattice corners
    }
  }
  EXPECT_EQ(cells[2].entry, CellEntry::kCornerSide);  // (2, 0): across x = 2
  EXPECT_EQ(cells[3].entry, CellEntry::kCornerSide);  // (1, 1): across y = 1
  EXPECT_EQ(cells[4].entry, CellEntry::kDiagonal);
  EXPECT_EQ(cells[1].entry, CellEntry::kEdge);
}

// Corners far from the origin: running sums of the crossing distances drift
// apart by more than the tolerance over thousands of cells; the walk must not.
TEST(GridTraversal, LongLatticeRaysKeepEveryCorner) {
  const int directions[][2] = {{2, 1}, {3, 1}, {3, 2}, {5, 3}, {1, 7}, {-4, 3}, {-1, -1}};
  for (const auto& d : directions) {
    const double period = std::hypot(d[0], d[1]);  // corner to corner
    const double reach = 30000.0;
    int sides = 0, diagonals = 0;
    for (const TraversedCell& c : Walk({0.0, 0.0}, Eigen::Vector2d(d[0], d[1]) / period, reach)) {
      sides += c.entry == CellEntry::kCornerSide;
      diagonals += c.entry == CellEntry::kDiagonal;
    }
    const int corners = static_cast<int>(std::floor(reach / period));  // not counting the origin
    const int origin = d[0] < 0 && d[1] < 0 ? 1 : 0;  // heading down-left from a corner: one at t = 0
    EXPECT_EQ(diagonals, corners + origin) << d[0] << "," << d[1];
    EXPECT_EQ(sides, 2 * (corners + origin)) << d[0] << "," << d[1];
  }
}

TEST(GridTraversal, CornerToleranceIsOneBillionthOfACell) {
  const double s = std::sqrt(0.5);
  // Missing the corner (1, 1) by 1e-7 cells: one side cell only, not a corner.
  const auto miss = Walk({0.5, 0.5 - 1e-7}, {s, s}, 1.0);
  EXPECT_EQ(Xy(miss), (Cells{{0, 0}, {1, 0}, {1, 1}}));
  for (const TraversedCell& c : miss) EXPECT_FALSE(c.corner()) << c;
  EXPECT_LT(miss[1].exit - miss[1].enter, 1e-6);  // the side cell is a sliver
  // Within the tolerance: the corner rule applies.
  const auto hit = Walk({0.5, 0.5 - 1e-11}, {s, s}, 1.0);
  EXPECT_EQ(Xy(hit), (Cells{{0, 0}, {1, 0}, {0, 1}, {1, 1}}));
  EXPECT_TRUE(hit[1].corner());
}

// Reference: every cell whose box the segment from `o` over [0, max_t] meets
// over a positive length, with its entry t, by slab intersection.
std::map<std::pair<int, int>, double> ReferenceCells(const Eigen::Vector2d& o, const Eigen::Vector2d& d, double max_t) {
  std::map<std::pair<int, int>, double> out;
  const Eigen::Vector2d e = o + max_t * d;
  const int x0 = static_cast<int>(std::floor(std::min(o.x(), e.x()))) - 1;
  const int x1 = static_cast<int>(std::floor(std::max(o.x(), e.x()))) + 1;
  const int y0 = static_cast<int>(std::floor(std::min(o.y(), e.y()))) - 1;
  const int y1 = static_cast<int>(std::floor(std::max(o.y(), e.y()))) + 1;
  const double inf = std::numeric_limits<double>::infinity();
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      double lo = 0.0, hi = max_t;
      for (int k = 0; k < 2; ++k) {
        const double c = k == 0 ? x : y;
        if (d[k] == 0.0) {
          if (!(o[k] >= c && o[k] < c + 1.0)) lo = inf;
          continue;
        }
        double a = (c - o[k]) / d[k], b = (c + 1.0 - o[k]) / d[k];
        if (a > b) std::swap(a, b);
        lo = std::max(lo, a);
        hi = std::min(hi, b);
      }
      if (lo < hi || (lo == 0.0 && hi >= 0.0 && o.x() >= x && o.x() < x + 1 && o.y() >= y && o.y() < y + 1))
        out[{x, y}] = lo;
    }
  }
  return out;
}

// Shallow, steep and every-direction random rays: the cells are exactly the
// reference's, in order of entry, each entered where the previous one is left.
TEST(GridTraversal, RandomRaysMatchTheSlabReference) {
  Rng rng(17);
  int shallow = 0, steep = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Vector2d o(rng.Uniform(-20.0, 20.0), rng.Uniform(-20.0, 20.0));
    double angle = rng.Uniform(-M_PI, M_PI);
    if (trial % 4 == 1) angle = rng.Uniform(-0.05, 0.05) + (trial % 8 == 1 ? 0.0 : M_PI);  // shallow
    if (trial % 4 == 2) angle = rng.Uniform(-0.05, 0.05) + (trial % 8 == 2 ? M_PI / 2 : -M_PI / 2);  // steep
    const double scale = rng.Uniform(0.1, 3.0);  // cells per unit of t
    const Eigen::Vector2d d = scale * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    const double max_t = rng.Uniform(0.0, 25.0) / scale;
    shallow += std::abs(d.y()) < 0.05 * std::abs(d.x());
    steep += std::abs(d.x()) < 0.05 * std::abs(d.y());
    const auto cells = Walk(o, d, max_t);
    const auto reference = ReferenceCells(o, d, max_t);
    ASSERT_EQ(cells.size(), reference.size()) << "trial " << trial;
    ASSERT_EQ(cells[0].entry, CellEntry::kStart);
    EXPECT_EQ(cells[0].x, static_cast<int>(std::floor(o.x())));
    EXPECT_EQ(cells[0].y, static_cast<int>(std::floor(o.y())));
    for (size_t i = 0; i < cells.size(); ++i) {
      const auto it = reference.find({cells[i].x, cells[i].y});
      ASSERT_NE(it, reference.end()) << "trial " << trial << " " << cells[i];
      EXPECT_NEAR(cells[i].enter, it->second, 1e-9 / scale) << "trial " << trial << " " << cells[i];
      EXPECT_LE(cells[i].enter, max_t + 1e-9) << cells[i];
      EXPECT_GE(cells[i].exit, cells[i].enter) << cells[i];
      EXPECT_FALSE(cells[i].corner()) << "a random ray meets no exact corner: trial " << trial;
      if (i > 0) {
        EXPECT_EQ(std::abs(cells[i].x - cells[i - 1].x) + std::abs(cells[i].y - cells[i - 1].y), 1);  // 4-connected
        EXPECT_GE(cells[i].enter, cells[i - 1].enter);                                             // monotone
        EXPECT_NEAR(cells[i].enter, cells[i - 1].exit, 1e-12 / scale);
      }
    }
  }
  EXPECT_GT(shallow, 300);
  EXPECT_GT(steep, 300);
}

TEST(GridTraversal, SegmentsInMetres) {
  const GridGeometry g = Geometry(10, 8, 0.5, {-1.0, 2.0});
  // Start and end inside the same cell: that cell only.
  const auto same = Walk(GridTraversal::Segment(g, {-0.9, 2.1}, {-0.6, 2.4}));
  ASSERT_EQ(Xy(same), (Cells{{0, 0}}));
  EXPECT_EQ(same[0].entry, CellEntry::kStart);
  EXPECT_EQ(Xy(Walk(GridTraversal::Segment(g, {0.3, 3.3}, {0.3, 3.3}))), (Cells{{2, 2}}));  // a == b
  // Three cells to the right; distances in metres from a.
  const auto right = Walk(GridTraversal::Segment(g, {-0.75, 2.25}, {0.4, 2.25}));
  ASSERT_EQ(Xy(right), (Cells{{0, 0}, {1, 0}, {2, 0}}));
  EXPECT_NEAR(right[1].enter, 0.25, 1e-12);
  EXPECT_NEAR(right[2].enter, 0.75, 1e-12);
  // Ending exactly on a boundary includes the cell beyond, which holds the end point.
  const auto boundary = Walk(GridTraversal::Segment(g, {-0.75, 2.25}, {0.0, 2.25}));
  EXPECT_EQ(Xy(boundary).back(), std::make_pair(2, 0));
  EXPECT_EQ(g.WorldToCell({0.0, 2.25}), Eigen::Vector2i(2, 0));
  // Reversed: the same cells backwards (no corner on the way).
  const auto forth = Walk(GridTraversal::Segment(g, {-0.8, 2.1}, {3.6, 5.3}));
  auto back = Xy(Walk(GridTraversal::Segment(g, {3.6, 5.3}, {-0.8, 2.1})));
  std::reverse(back.begin(), back.end());
  EXPECT_EQ(Xy(forth), back);
  // Rays in metres: from a cell centre along +y, 0.5 m cells.
  const auto up = Walk(GridTraversal::Ray(g, g.CellCenter(3, 1), M_PI / 2, 1.0));
  ASSERT_EQ(Xy(up), (Cells{{3, 1}, {3, 2}, {3, 3}}));
  EXPECT_NEAR(up[1].enter, 0.25, 1e-12);
  EXPECT_NEAR(up[2].enter, 0.75, 1e-12);
}

// MctsPlanner::Feasible answers without the walk when the box of a segment's end cells, a cell
// wider on every side, holds no obstacle: every cell a segment's walk visits (corner sides too)
// must lie in that box, also for segments through exact corners and along cell edges.
TEST(GridTraversal, ASegmentsCellsLieWithinACellOfItsEndCellsBox) {
  const GridGeometry g = Geometry(40, 30, 0.5, {-3.0, 2.0});
  Rng rng(31);
  for (int trial = 0; trial < 4000; ++trial) {
    const auto point = [&](bool on_lattice) {
      const double x = rng.Uniform(0.0, 40.0), y = rng.Uniform(0.0, 30.0);  // in cells
      const double cx = on_lattice ? std::round(x) : x, cy = on_lattice && trial % 3 == 0 ? std::round(y) : y;
      return Eigen::Vector2d(g.origin.x() + cx * g.resolution, g.origin.y() + cy * g.resolution);
    };
    const Eigen::Vector2d a = point(trial % 2 == 0), b = point(trial % 4 == 0);
    const Eigen::Vector2i ca = g.WorldToCell(a), cb = g.WorldToCell(b);
    const auto cells = Walk(GridTraversal::Segment(g, a, b));
    ASSERT_FALSE(cells.empty());
    for (const TraversedCell& c : cells) {
      ASSERT_GE(c.x, std::min(ca.x(), cb.x()) - 1) << trial;
      ASSERT_LE(c.x, std::max(ca.x(), cb.x()) + 1) << trial;
      ASSERT_GE(c.y, std::min(ca.y(), cb.y()) - 1) << trial;
      ASSERT_LE(c.y, std::max(ca.y(), cb.y()) + 1) << trial;
    }
  }
}

TEST(GridTraversal, RaysLeavingTheGridContinueOutside) {
  // The walk knows no bounds: cells beyond the grid come with their (negative
  // or too large) coordinates, and once out, the ray never comes back in
  // (the grid is convex; only a corner's side cells could straddle its edge).
  const GridGeometry g = Geometry(6, 4, 1.0);
  Rng rng(3);
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector2d a(rng.Uniform(0.0, 6.0), rng.Uniform(0.0, 4.0));
    const double angle = rng.Uniform(-M_PI, M_PI);
    bool left = false;
    int outside = 0;
    GridTraversal walk = GridTraversal::Ray(g, a, angle, 12.0);
    for (TraversedCell c; walk.Next(&c);) {
      const bool in = g.InBounds(c.x, c.y);
      if (!in) {
        left = true;
        ++outside;
      }
      ASSERT_FALSE(left && in && c.entry != CellEntry::kCornerSide) << "re-entered at " << c;
    }
    EXPECT_GT(outside, 0);
  }
  const auto out = Xy(Walk(GridTraversal::Ray(g, {0.5, 0.5}, M_PI, 2.0)));
  EXPECT_EQ(out, (Cells{{0, 0}, {-1, 0}, {-2, 0}}));
}

TEST(GridTraversal, BoundaryStartsAndDegenerateInputs) {
  // On the boundary x = 2 the start cell is the right one; heading left, the
  // ray enters the left one at once.
  const auto left = Walk({2.0, 0.5}, {-1.0, 0.0}, 1.5);
  ASSERT_EQ(Xy(left), (Cells{{2, 0}, {1, 0}, {0, 0}}));
  EXPECT_EQ(left[1].enter, 0.0);
  // From a corner, heading down-left: a corner at t = 0.
  const double s = std::sqrt(0.5);
  const auto corner = Walk({1.0, 1.0}, {-s, -s}, 0.5);
  EXPECT_EQ(Xy(corner), (Cells{{1, 1}, {0, 1}, {1, 0}, {0, 0}}));
  EXPECT_EQ(corner[3].entry, CellEntry::kDiagonal);
  EXPECT_EQ(corner[3].enter, 0.0);
  // No direction: the start cell only, however long the walk.
  EXPECT_EQ(Xy(Walk({3.5, 1.5}, {0.0, 0.0}, 100.0)), (Cells{{3, 1}}));
  // A negative length still yields the start cell.
  EXPECT_EQ(Xy(Walk({3.5, 1.5}, {1.0, 0.0}, -1.0)), (Cells{{3, 1}}));
  // No origin to speak of: nothing.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(Walk({nan, 0.0}, {1.0, 0.0}, 5.0).empty());
  EXPECT_TRUE(Walk({0.0, 1e300}, {1.0, 0.0}, 5.0).empty());
  EXPECT_TRUE(Walk({0.5, 0.5}, {1.0, 0.0}, nan).empty());
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(Walk(GridTraversal::Segment(Geometry(4, 4), {0.5, 0.5}, {nan, 0.5})).empty());
  EXPECT_TRUE(Walk(GridTraversal::Segment(Geometry(4, 4), {0.5, 0.5}, {0.5, inf})).empty());
}

}  // namespace
}  // namespace dexplore
