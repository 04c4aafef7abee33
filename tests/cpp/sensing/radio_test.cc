#include "dexplore/sensing/radio.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "dexplore/common/rng.h"
#include "testing/grids.h"

namespace dexplore {
namespace {

using fixtures::Geometry;

RadioParams Range(double m) {
  RadioParams p;
  p.range_m = m;
  return p;
}

TEST(RadioTest, RangeLimitIsInclusive) {
  const OccupancyGrid truth(Geometry(100, 40, 0.5), Cell::kFree);
  const RadioParams radio;  // 15 m
  EXPECT_TRUE(CanTalk(truth, {1.0, 1.0}, {16.0, 1.0}, radio));   // exactly 15 m
  EXPECT_FALSE(CanTalk(truth, {1.0, 1.0}, {16.01, 1.0}, radio));
  EXPECT_TRUE(CanTalk(truth, {1.0, 1.0}, {10.0, 9.0}, radio));   // ~12 m diagonal
  EXPECT_TRUE(CanTalk(truth, {1.0, 1.0}, {13.0, 9.5}, radio));    // 14.71 m
  EXPECT_FALSE(CanTalk(truth, {1.0, 1.0}, {13.0, 10.5}, radio));  // 15.31 m

}

TEST(RadioTest, CustomRange) {
  const OccupancyGrid truth(Geometry(100, 20, 0.5), Cell::kFree);
  EXPECT_TRUE(CanTalk(truth, {1.0, 1.0}, {6.0, 1.0}, Range(5.0)));
  EXPECT_FALSE(CanTalk(truth, {1.0, 1.0}, {6.5, 1.0}, Range(5.0)));
  EXPECT_FALSE(CanTalk(truth, {1.0, 1.0}, {1.2, 1.0}, Range(-1.0)));
  EXPECT_TRUE(CanTalk(truth, {1.0, 1.0}, {1.0, 1.0}, Range(0.0)));
}

TEST(RadioTest, WallBlocksAndGapLetsThrough) {
  const GridGeometry g = Geometry(40, 40, 0.5);
  OccupancyGrid truth(g, Cell::kFree);
  for (int iy = 0; iy < 40; ++iy)
    if (iy != 30) truth.Set(g.Index(20, iy), Cell::kOccupied);  // wall at x in [10, 10.5), gap at y in [15, 15.5)
  const RadioParams radio;
  EXPECT_FALSE(CanTalk(truth, {5.0, 5.0}, {15.0, 5.0}, radio));
  EXPECT_FALSE(CanTalk(truth, {15.0, 5.0}, {5.0, 5.0}, radio));
  EXPECT_TRUE(CanTalk(truth, {5.0, 15.25}, {15.0, 15.25}, radio));
  EXPECT_TRUE(CanTalk(truth, {5.0, 5.0}, {9.9, 14.0}, radio));  // same side
  // An endpoint inside an occupied cell cannot talk.
  EXPECT_FALSE(CanTalk(truth, {10.2, 5.0}, {5.0, 5.0}, radio));
}

TEST(RadioTest, OutsideGridCannotTalk) {
  const OccupancyGrid truth(Geometry(20, 20, 0.5, {-5.0, -5.0}), Cell::kFree);
  const RadioParams radio;
  EXPECT_TRUE(CanTalk(truth, {-4.0, -4.0}, {4.9, 4.9}, radio));
  EXPECT_FALSE(CanTalk(truth, {-5.1, -4.0}, {0.0, 0.0}, radio));
  EXPECT_FALSE(CanTalk(truth, {0.0, 0.0}, {0.0, 5.0}, radio));
  EXPECT_FALSE(CanTalk(truth, {0.0, 0.0}, {std::nan(""), 0.0}, radio));
  EXPECT_FALSE(CanTalk(truth, {0.0, 0.0}, {1e300, 0.0}, radio));
}

// A segment through a cell corner touches both side cells: either one
// occupied blocks the link, even with the diagonal cells free.
TEST(RadioTest, CornerCase) {
  const GridGeometry g = Geometry(4, 4, 1.0);
  const RadioParams radio;
  const Eigen::Vector2d a(0.5, 0.5), b(1.5, 1.5);  // through the corner (1, 1)
  OccupancyGrid truth(g, Cell::kFree);
  EXPECT_TRUE(CanTalk(truth, a, b, radio));
  truth.Set(g.Index(1, 0), Cell::kOccupied);
  EXPECT_FALSE(CanTalk(truth, a, b, radio));
  EXPECT_FALSE(CanTalk(truth, b, a, radio));
  truth.Set(g.Index(1, 0), Cell::kFree);
  truth.Set(g.Index(0, 1), Cell::kOccupied);
  EXPECT_FALSE(CanTalk(truth, a, b, radio));
  EXPECT_FALSE(CanTalk(truth, b, a, radio));
  // The other diagonal is unaffected; a segment that misses the corner too.
  EXPECT_TRUE(CanTalk(truth, {1.5, 0.5}, {2.5, 1.5}, radio));
  EXPECT_TRUE(CanTalk(truth, {0.5, 0.2}, {1.5, 0.9}, radio));
}

// Reference: some occupied cell's closed box meets the segment (slab test);
// `margin` > 0 shrinks the boxes, < 0 grows them, to flag near-touches.
bool ReferenceBlocked(const OccupancyGrid& truth, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                      double margin) {
  const GridGeometry& g = truth.geometry();
  const Eigen::Vector2d d = b - a;
  for (int i = 0; i < g.size(); ++i) {
    if (!truth.IsOccupied(i)) continue;
    const Eigen::Vector2d c = g.CellCenter(i);
    const double half = 0.5 * g.resolution - margin;
    double t0 = 0.0, t1 = 1.0;
    bool hit = true;
    for (int k = 0; k < 2 && hit; ++k) {
      const double lo = c[k] - half, hi = c[k] + half;
      if (d[k] == 0.0) {
        hit = a[k] >= lo && a[k] <= hi;
      } else {
        double u0 = (lo - a[k]) / d[k], u1 = (hi - a[k]) / d[k];
        if (u0 > u1) std::swap(u0, u1);
        t0 = std::max(t0, u0);
        t1 = std::min(t1, u1);
        hit = t0 <= t1;
      }
    }
    if (hit) return true;
  }
  return false;
}

TEST(RadioTest, RandomGridsSymmetricAndMatchReference) {
  Rng rng(2024);
  const GridGeometry g = Geometry(50, 40, 0.5, {-3.0, 2.0});
  const RadioParams radio;
  int talking = 0, blocked = 0, compared = 0;
  for (double p_occ : {0.03, 0.1, 0.3}) {
    const OccupancyGrid truth = fixtures::RandomGrid(g, p_occ, rng);
    for (int k = 0; k < 600; ++k) {
      const Eigen::Vector2d a(g.origin.x() + rng.Uniform(0.0, 25.0), g.origin.y() + rng.Uniform(0.0, 20.0));
      const Eigen::Vector2d b(g.origin.x() + rng.Uniform(0.0, 25.0), g.origin.y() + rng.Uniform(0.0, 20.0));
      const bool ab = CanTalk(truth, a, b, radio);
      ASSERT_EQ(ab, CanTalk(truth, b, a, radio)) << a.transpose() << " / " << b.transpose();
      if ((a - b).norm() > radio.range_m) {
        EXPECT_FALSE(ab);
        continue;
      }
      const bool surely = ReferenceBlocked(truth, a, b, 1e-9), maybe = ReferenceBlocked(truth, a, b, -1e-9);
      if (surely != maybe) continue;  // grazes a corner within rounding
      ++compared;
      EXPECT_EQ(ab, !surely) << a.transpose() << " / " << b.transpose();
      talking += ab;
      blocked += !ab;
    }
  }
  EXPECT_GT(compared, 1000);
  EXPECT_GT(talking, 100);  // both outcomes exercised
  EXPECT_GT(blocked, 100);
}

}  // namespace
}  // namespace dexplore
