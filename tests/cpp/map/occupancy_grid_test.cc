#include "dexplore/map/occupancy_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "dexplore/common/rng.h"
#include "testing/grids.h"

namespace dexplore {
namespace {

using fixtures::Geometry;

int64_t Recount(const OccupancyGrid& grid) {
  int64_t n = 0;
  for (uint8_t v : grid.cells()) n += v != 0;
  return n;
}

Cell RandomCell(Rng& rng) { return static_cast<Cell>(rng.UniformInt(3)); }

OccupancyGrid RandomGrid(const GridGeometry& g, Rng& rng) {
  OccupancyGrid grid(g);
  for (int i = 0; i < g.size(); ++i) grid.Set(i, RandomCell(rng));
  return grid;
}

TEST(GridGeometryTest, CellsAndPoints) {
  const GridGeometry g = Geometry(10, 5, 0.5, {-1.0, 2.0});
  EXPECT_EQ(g.size(), 50);
  EXPECT_EQ(g.Index(3, 2), 23);
  EXPECT_EQ(g.WorldToCell({-1.0, 2.0}), Eigen::Vector2i(0, 0));
  EXPECT_EQ(g.WorldToCell({-1.01, 2.0}), Eigen::Vector2i(-1, 0));
  EXPECT_EQ(g.WorldToCell({3.99, 4.49}), Eigen::Vector2i(9, 4));
  EXPECT_TRUE(g.CellCenter(0, 0).isApprox(Eigen::Vector2d(-0.75, 2.25)));
  EXPECT_TRUE(g.CellCenter(23).isApprox(g.CellCenter(3, 2)));
  EXPECT_TRUE(g.Contains({-1.0, 2.0}));
  EXPECT_TRUE(g.Contains({3.99, 4.49}));
  EXPECT_FALSE(g.Contains({4.0, 3.0}));
  EXPECT_FALSE(g.Contains({0.0, 4.5}));
  EXPECT_FALSE(g.Contains({0.0, 1.99}));
}

TEST(GridGeometryTest, ContainsRejectsFarAndNonFinitePoints) {
  const GridGeometry g = Geometry(10, 10, 0.5);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(g.Contains({1e300, 1.0}));
  EXPECT_FALSE(g.Contains({-1e300, 1.0}));
  EXPECT_FALSE(g.Contains({1.0, inf}));
  EXPECT_FALSE(g.Contains({std::nan(""), 1.0}));
}

TEST(OccupancyGridTest, RejectsBadGeometry) {
  EXPECT_THROW(OccupancyGrid(Geometry(0, 5, 0.5)), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(Geometry(5, -1, 0.5)), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(Geometry(5, 5, 0.0)), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(Geometry(5, 5, std::nan(""))), std::invalid_argument);
}

TEST(OccupancyGridTest, FillSetsKnownCount) {
  EXPECT_EQ(OccupancyGrid(Geometry(4, 3, 0.5)).known_count(), 0);
  const OccupancyGrid free(Geometry(4, 3, 0.5), Cell::kFree);
  EXPECT_EQ(free.known_count(), 12);
  EXPECT_DOUBLE_EQ(free.known_fraction(), 1.0);
  EXPECT_EQ(free.at(2, 1), Cell::kFree);
}

// Every mutation keeps known_count() equal to a full recount.
TEST(OccupancyGridTest, KnownCountIsKeptIncrementally) {
  Rng rng(42);
  const GridGeometry g = Geometry(17, 13, 0.25);
  OccupancyGrid grid(g);
  for (int step = 0; step < 5000; ++step) {
    const int i = static_cast<int>(rng.UniformInt(static_cast<uint64_t>(g.size())));
    switch (rng.UniformInt(10)) {
      case 0: grid.MergeFrom(RandomGrid(g, rng)); break;
      case 1: {
        std::vector<uint8_t> cells(static_cast<size_t>(g.size()));
        for (auto& c : cells) c = static_cast<uint8_t>(rng.UniformInt(3));
        grid.Assign(cells);
        break;
      }
      case 2: case 3: case 4: grid.Set(i, RandomCell(rng)); break;
      default: grid.Observe(i, RandomCell(rng)); break;
    }
    ASSERT_EQ(grid.known_count(), Recount(grid)) << "step " << step;
    ASSERT_DOUBLE_EQ(grid.known_fraction(), double(Recount(grid)) / g.size());
  }
}

TEST(OccupancyGridTest, ObserveNeverLosesKnowledge) {
  Rng rng(9);
  const GridGeometry g = Geometry(20, 20, 0.5);
  OccupancyGrid grid(g);
  std::vector<uint8_t> before = grid.cells();
  for (int step = 0; step < 20000; ++step) {
    const int i = static_cast<int>(rng.UniformInt(static_cast<uint64_t>(g.size())));
    const Cell value = RandomCell(rng);
    const bool was_unknown = !grid.IsKnown(i);
    const bool newly = grid.Observe(i, value);
    EXPECT_EQ(newly, was_unknown && value != Cell::kUnknown);
    EXPECT_EQ(static_cast<uint8_t>(grid.at(i)), std::max(before[i], static_cast<uint8_t>(value)));
    before[i] = static_cast<uint8_t>(grid.at(i));
  }
  // Occupied is never cleared by a later free observation.
  grid.Set(0, Cell::kOccupied);
  EXPECT_FALSE(grid.Observe(0, Cell::kFree));
  EXPECT_FALSE(grid.Observe(0, Cell::kUnknown));
  EXPECT_EQ(grid.at(0), Cell::kOccupied);
}

TEST(OccupancyGridTest, MergeFromTakesMaxAndCountsNewlyKnown) {
  Rng rng(1);
  const GridGeometry g = Geometry(31, 7, 0.5);
  for (int trial = 0; trial < 20; ++trial) {
    OccupancyGrid own = RandomGrid(g, rng);
    const OccupancyGrid peer = RandomGrid(g, rng);
    const std::vector<uint8_t> a = own.cells();
    int64_t expected_gain = 0;
    for (int i = 0; i < g.size(); ++i) expected_gain += a[i] == 0 && peer.IsKnown(i);
    EXPECT_EQ(own.MergeFrom(peer), expected_gain);
    for (int i = 0; i < g.size(); ++i) {
      ASSERT_EQ(static_cast<uint8_t>(own.at(i)), std::max(a[i], peer.cells()[i])) << i;
      if (a[i] == 2) {
        ASSERT_EQ(own.at(i), Cell::kOccupied);  // never cleared by the peer's free
      }
    }
    EXPECT_EQ(own.known_count(), Recount(own));
    EXPECT_EQ(own.MergeFrom(peer), 0);  // idempotent
  }
}

TEST(OccupancyGridTest, MergeFromRejectsOtherGeometry) {
  OccupancyGrid a(Geometry(5, 5, 0.5));
  EXPECT_THROW(a.MergeFrom(OccupancyGrid(Geometry(5, 5, 0.25))), std::invalid_argument);
  EXPECT_THROW(a.MergeFrom(OccupancyGrid(Geometry(5, 4, 0.5))), std::invalid_argument);
  EXPECT_THROW(a.MergeFrom(OccupancyGrid(Geometry(5, 5, 0.5, {1.0, 0.0}))), std::invalid_argument);
}

TEST(OccupancyGridTest, AssignValidatesAndRecounts) {
  OccupancyGrid grid(Geometry(3, 2, 0.5));
  EXPECT_THROW(grid.Assign({0, 1, 2}), std::invalid_argument);
  EXPECT_THROW(grid.Assign({0, 1, 2, 3, 0, 0}), std::invalid_argument);
  grid.Assign({0, 1, 2, 2, 0, 1});
  EXPECT_EQ(grid.known_count(), 4);
  EXPECT_EQ(grid.at(2, 0), Cell::kOccupied);
  EXPECT_EQ(grid.CountKnownIn({1, 1, 0, 0, 1, 1}), 2);
  EXPECT_THROW(grid.CountKnownIn({1, 1}), std::invalid_argument);
}

// Brute force: a cell is inflated iff some occupied cell centre lies within
// radius_m of its centre.
std::vector<uint8_t> BruteInflate(const OccupancyGrid& grid, double radius_m) {
  const GridGeometry& g = grid.geometry();
  std::vector<uint8_t> out(static_cast<size_t>(g.size()), 0);
  for (int i = 0; i < g.size(); ++i)
    for (int j = 0; j < g.size(); ++j)
      if (grid.IsOccupied(j) && (g.CellCenter(i) - g.CellCenter(j)).norm() <= radius_m + 1e-9) out[i] = 1;
  return out;
}

TEST(InflateObstaclesTest, MatchesBruteForce) {
  Rng rng(5);
  const GridGeometry g = Geometry(23, 19, 0.25, {3.0, -1.0});
  for (double p_occ : {0.01, 0.05, 0.2, 0.6}) {
    OccupancyGrid grid(g);
    for (int i = 0; i < g.size(); ++i) {
      const double u = rng.Uniform();
      grid.Set(i, u < p_occ ? Cell::kOccupied : (u < 0.6 ? Cell::kFree : Cell::kUnknown));
    }
    for (double radius : {0.0, 0.1, 0.25, 0.5, 0.75, 0.8, 1.3, 3.1}) {
      EXPECT_EQ(InflateObstacles(grid, radius), BruteInflate(grid, radius)) << "p " << p_occ << " r " << radius;
    }
  }
}

TEST(InflateObstaclesTest, RadiusIsInclusiveAndUnknownIsNoObstacle) {
  const GridGeometry g = Geometry(11, 11, 0.5);
  OccupancyGrid grid(g);  // all unknown
  EXPECT_EQ(InflateObstacles(grid, 2.0), std::vector<uint8_t>(121, 0));
  grid.Set(g.Index(5, 5), Cell::kOccupied);
  const std::vector<uint8_t> m = InflateObstacles(grid, 1.0);  // exactly two cells
  EXPECT_EQ(m[g.Index(7, 5)], 1);
  EXPECT_EQ(m[g.Index(5, 3)], 1);
  EXPECT_EQ(m[g.Index(8, 5)], 0);
  EXPECT_EQ(m[g.Index(6, 6)], 1);
  EXPECT_EQ(m[g.Index(7, 6)], 0);  // sqrt(5) * 0.5 > 1.0
  int count = 0;
  for (uint8_t v : m) count += v;
  EXPECT_EQ(count, 13);
  const std::vector<uint8_t> own = InflateObstacles(grid, 0.0);
  EXPECT_EQ(own[g.Index(5, 5)], 1);
  EXPECT_EQ(own[g.Index(6, 5)], 0);
  EXPECT_THROW(InflateObstacles(grid, -0.5), std::invalid_argument);
  EXPECT_THROW(InflateObstacles(grid, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(InflateObstacles(grid, std::numeric_limits<double>::infinity()), std::invalid_argument);
}

}  // namespace
}  // namespace dexplore
