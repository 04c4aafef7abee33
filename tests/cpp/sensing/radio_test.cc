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

// 300 m x 10 m of open field at 1 m; walls one cell thick at the given
// columns (full height) and, if `thick_at` >= 0, a 3-cell-thick one there.
OccupancyGrid Field(const std::vector<int>& walls, int thick_at = -1) {
  const GridGeometry g = Geometry(300, 10, 1.0);
  OccupancyGrid truth(g, Cell::kFree);
  for (int y = 0; y < 10; ++y) {
    for (int x : walls) truth.Set(g.Index(x, y), Cell::kOccupied);
    if (thick_at >= 0)
      for (int x = thick_at; x < thick_at + 3; ++x) truth.Set(g.Index(x, y), Cell::kOccupied);
  }
  return truth;
}

TEST(WifiLinkTest, EachRunOfOccupiedCellsIsOneWall) {
  const OccupancyGrid truth = Field({10, 30}, 20);
  EXPECT_EQ(WallsCrossed(truth, {2.5, 5.5}, {8.5, 5.5}), 0);
  EXPECT_EQ(WallsCrossed(truth, {2.5, 5.5}, {15.5, 5.5}), 1);
  EXPECT_EQ(WallsCrossed(truth, {2.5, 5.5}, {25.5, 5.5}), 2);   // the thick wall counts once
  EXPECT_EQ(WallsCrossed(truth, {35.5, 5.5}, {2.5, 5.5}), 3);   // either direction
  EXPECT_EQ(WallsCrossed(truth, {2.5, 1.5}, {35.5, 8.5}), 3);   // slanted
  EXPECT_EQ(WallsCrossed(truth, {2.5, 5.5}, {35.5, 5.5}, 1), 2);  // stops counting past max_walls
}

TEST(WifiLinkTest, MoreWallsLoseMoreAtTheSameDistance) {
  const RadioParams radio;  // 5 dB a wall
  double previous_loss = -1.0, previous_path_loss = -1.0;
  const auto walls_in_between = [](int k) {
    std::vector<int> walls;
    for (int i = 0; i < k; ++i) walls.push_back(10 + 3 * i);
    return Field(walls);
  };
  for (int k = 0; k <= 5; ++k) {
    const WifiLink link = WifiLinkBudget(walls_in_between(k), {2.5, 5.5}, {32.5, 5.5}, radio);  // 30 m
    EXPECT_EQ(link.walls, k);
    if (k > 0) {
      EXPECT_DOUBLE_EQ(link.path_loss_db - previous_path_loss, radio.wifi_wall_loss_db) << k;
      EXPECT_GT(link.loss, previous_loss) << k;
    }
    // 30 m in the clear: SNR ~25.7 dB, 5 dB less a wall; the 5th wall takes it past the 99 % cutoff.
    EXPECT_EQ(link.routed, k <= 4) << k;
    previous_loss = link.loss;
    previous_path_loss = link.path_loss_db;
  }
  // The walk stops one wall past what the link can take: 6 walls count as 5.
  EXPECT_EQ(WifiLinkBudget(walls_in_between(6), {2.5, 5.5}, {32.5, 5.5}, radio).walls, 5);
  EXPECT_LT(WifiLinkBudget(Field({}), {2.5, 5.5}, {32.5, 5.5}, radio).loss, 1e-8);  // near and clear: lossless
}

TEST(WifiLinkTest, LossGrowsWithDistanceAndRangeMDoesNotCapIt) {
  const OccupancyGrid truth = Field({});
  RadioParams radio;
  radio.range_m = 5.0;  // the disk's: no effect on wifi
  double previous_loss = 0.0, previous_path_loss = 0.0;
  for (double d = 1.0; d <= 295.0; d += 2.0) {
    const WifiLink link = WifiLinkBudget(truth, {2.5, 5.5}, {2.5 + d, 5.5}, radio);
    EXPECT_NEAR(link.distance_m, d, 1e-12);
    EXPECT_NEAR(link.path_loss_db, 40.0 + 30.0 * std::log10(d), 1e-9) << d;
    if (d > 1.0) {
      EXPECT_GT(link.path_loss_db, previous_path_loss) << d;
      EXPECT_GE(link.loss, previous_loss) << d;
    }
    previous_loss = link.loss;
    previous_path_loss = link.path_loss_db;
  }
  EXPECT_TRUE(WifiLinkBudget(truth, {2.5, 5.5}, {62.5, 5.5}, radio).routed);    // 60 m, well past range_m
  // The default budget loses half the copies at ~136 m and 99 % (the cutoff) at ~193 m.
  EXPECT_NEAR(WifiLinkBudget(truth, {2.5, 5.5}, {138.5, 5.5}, radio).loss, 0.5, 0.05);
  EXPECT_TRUE(WifiLinkBudget(truth, {2.5, 5.5}, {187.5, 5.5}, radio).routed);
  EXPECT_FALSE(WifiLinkBudget(truth, {2.5, 5.5}, {197.5, 5.5}, radio).routed);
  // Below d0 a link loses what d0 does; off the grid nothing is routed.
  EXPECT_DOUBLE_EQ(WifiLinkBudget(truth, {2.5, 5.5}, {2.7, 5.5}, radio).path_loss_db, 40.0);
  EXPECT_FALSE(WifiLinkBudget(truth, {2.5, 5.5}, {2.5, 12.0}, radio).routed);
  radio.wifi_max_range_m = 50.0;  // the hard cap
  EXPECT_FALSE(WifiLinkBudget(truth, {2.5, 5.5}, {62.5, 5.5}, radio).routed);
}

TEST(WifiLinkTest, LossCurveIsTheLogisticOfTheParams) {
  RadioParams radio;
  EXPECT_DOUBLE_EQ(WifiLossAtSnr(radio.wifi_snr_threshold_db, radio), 0.5);
  EXPECT_NEAR(WifiLossAtSnr(radio.wifi_snr_threshold_db + 2.0, radio), 1.0 / (1.0 + std::exp(2.0)), 1e-15);
  EXPECT_EQ(WifiLossAtSnr(1e6, radio), 0.0);
  EXPECT_EQ(WifiLossAtSnr(-1e6, radio), 1.0);
}

TEST(WifiLinkTest, ModelAndWifiFieldsAreChecked) {
  RadioParams radio;
  radio.model = "mesh";
  try {
    ValidateFields(radio, "radio");
    FAIL() << "an unknown model passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "radio.model must be one of disk or wifi, got 'mesh'");
  }
  radio.model = kWifiRadio;
  radio.wifi_burst_end = 0.0;  // the bad state would never end
  EXPECT_THROW(ValidateFields(radio, "radio"), std::invalid_argument);
}

}  // namespace
}  // namespace dexplore
