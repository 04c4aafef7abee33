#include "dexplore/navigation/frontiers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dexplore/common/rng.h"
#include "dexplore/map/occupancy_grid.h"

namespace dexplore {
namespace {

// Map from text rows: rows[iy] is the row at height iy (the first string is
// the bottom row); '.' free, '?' unknown, '#' occupied. 1 m cells at (0, 0).
OccupancyGrid FromRows(const std::vector<std::string>& rows) {
  GridGeometry g;
  g.width = static_cast<int>(rows[0].size());
  g.height = static_cast<int>(rows.size());
  g.resolution = 1.0;
  OccupancyGrid grid(g);
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix) {
      const char c = rows[iy][ix];
      grid.Set(g.Index(ix, iy), c == '.' ? Cell::kFree : (c == '#' ? Cell::kOccupied : Cell::kUnknown));
    }
  return grid;
}

bool Adjacent8(const GridGeometry& g, int a, int b) {
  const int dx = std::abs(a % g.width - b % g.width), dy = std::abs(a / g.width - b / g.width);
  return a != b && dx <= 1 && dy <= 1;
}

TEST(FrontiersTest, FindsFreeCellsNextToUnknownOnAHandMadeMap) {
  const OccupancyGrid grid = FromRows({
      ".......",
      "..#....",
      "...?...",
      ".......",
      "#?.....",
  });
  // Around (3,2): all free 8-neighbours except the occupied (2,1); around
  // (1,4): (2,4), (0,3), (1,3), (2,3) — the occupied (0,4) is not a frontier.
  EXPECT_EQ(FindFrontierCells(grid), (std::vector<int>{10, 11, 16, 18, 21, 22, 23, 24, 25, 30}));
}

TEST(FrontiersTest, GridBorderIsNotUnknownAndDiagonalUnknownCounts) {
  EXPECT_TRUE(FindFrontierCells(FromRows({"....", "....", "...."})).empty());
  EXPECT_TRUE(FindFrontierCells(FromRows({"??", "??"})).empty());
  EXPECT_TRUE(FindFrontierCells(FromRows({"#?", "?#"})).empty());
  // Only a diagonal unknown neighbour.
  EXPECT_EQ(FindFrontierCells(FromRows({".#", "#?"})), (std::vector<int>{0}));
}

// The definition, cell by cell with bounds checks: what the word-skipping scan must equal.
std::vector<int> FrontierCellsByDefinition(const OccupancyGrid& grid) {
  std::vector<int> out;
  const GridGeometry& g = grid.geometry();
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix) {
      if (grid.at(ix, iy) != Cell::kFree) continue;
      bool frontier = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = ix + dx, ny = iy + dy;
          if ((dx != 0 || dy != 0) && nx >= 0 && ny >= 0 && nx < g.width && ny < g.height &&
              grid.at(nx, ny) == Cell::kUnknown)
            frontier = true;
        }
      if (frontier) out.push_back(g.Index(ix, iy));
    }
  return out;
}

// A w x h grid of 1 m cells, each (one draw per cell, in index order) `first` with
// probability p_first, else `second` or `third` with even odds.
OccupancyGrid RandomGrid(Rng& rng, int w, int h, Cell first, double p_first, Cell second, Cell third) {
  GridGeometry g;
  g.width = w;
  g.height = h;
  g.resolution = 1.0;
  OccupancyGrid grid(g);
  for (int i = 0; i < g.width * g.height; ++i) {
    const double u = rng.Uniform();
    grid.Set(i, u < p_first ? first : (u < p_first + (1.0 - p_first) / 2 ? second : third));
  }
  return grid;
}

TEST(FrontiersTest, TheFastScanEqualsTheDefinitionOnRandomGridsOfEverySmallSize) {
  Rng rng(7);
  for (int w = 1; w <= 37; ++w)
    for (int h = 1; h <= 9; ++h)
      for (int trial = 0; trial < 6; ++trial) {
        // Long free runs as well as mixed ones: the scan looks at eight cells at a time.
        const double p_free = trial % 3 == 0 ? 0.95 : (trial % 3 == 1 ? 0.5 : 0.05);
        const OccupancyGrid grid = RandomGrid(rng, w, h, Cell::kFree, p_free, Cell::kUnknown, Cell::kOccupied);
        ASSERT_EQ(FindFrontierCells(grid), FrontierCellsByDefinition(grid)) << w << " x " << h << ", trial " << trial;
      }
}

// OpenFrontierCells' contract, written out: an unknown 4-neighbour, or an unknown diagonal
// neighbour whose two shared orthogonal neighbours are not both occupied (off the grid counts
// as occupied).
std::vector<int> OpenFrontierCellsByDefinition(const OccupancyGrid& grid, const std::vector<int>& frontier) {
  const GridGeometry& g = grid.geometry();
  const auto at = [&](int x, int y) { return g.InBounds(x, y) ? grid.at(x, y) : Cell::kOccupied; };
  std::vector<int> out;
  for (const int c : frontier) {
    const int x = c % g.width, y = c / g.width;
    bool open = false;
    for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) open = open || at(x + dx, y + dy) == Cell::kUnknown;
    for (const int dx : {-1, 1})
      for (const int dy : {-1, 1})
        open = open || (at(x + dx, y + dy) == Cell::kUnknown &&
                        !(at(x + dx, y) == Cell::kOccupied && at(x, y + dy) == Cell::kOccupied));
    if (open) out.push_back(c);
  }
  return out;
}

TEST(FrontiersTest, OpenFrontierCellsEqualTheDefinitionOnRandomGridsOfEverySmallSize) {
  Rng rng(11);
  for (int w = 1; w <= 13; ++w)
    for (int h = 1; h <= 9; ++h)
      for (int trial = 0; trial < 6; ++trial) {
        const double p_occupied = trial % 3 == 0 ? 0.6 : (trial % 3 == 1 ? 0.3 : 0.05);
        const OccupancyGrid grid = RandomGrid(rng, w, h, Cell::kOccupied, p_occupied, Cell::kFree, Cell::kUnknown);
        const std::vector<int> frontier = FindFrontierCells(grid);
        ASSERT_EQ(OpenFrontierCells(grid, frontier), OpenFrontierCellsByDefinition(grid, frontier))
            << w << " x " << h << ", trial " << trial;
      }
}

TEST(FrontiersTest, ClustersOnAHandMadeMap) {
  const OccupancyGrid grid = FromRows({
      "?......?",
      "........",
      "........",
      "........",
      "........",
      "???.....",
  });
  const std::vector<int> frontier = FindFrontierCells(grid);
  const std::vector<FrontierCluster> clusters = ClusterFrontiers(grid, frontier);
  ASSERT_EQ(clusters.size(), 3u);
  EXPECT_EQ(clusters[0].cells, (std::vector<int>{1, 8, 9}));
  EXPECT_EQ(clusters[1].cells, (std::vector<int>{6, 14, 15}));
  EXPECT_EQ(clusters[2].cells, (std::vector<int>{32, 33, 34, 35, 43}));
  EXPECT_NEAR(clusters[0].centroid.x(), 3.5 / 3.0, 1e-12);
  EXPECT_NEAR(clusters[0].centroid.y(), 3.5 / 3.0, 1e-12);
  EXPECT_EQ(clusters[0].nearest_cell_to_centroid, 9);
  EXPECT_NEAR(clusters[2].centroid.x(), 2.3, 1e-12);
  EXPECT_NEAR(clusters[2].centroid.y(), 4.7, 1e-12);
  EXPECT_EQ(clusters[2].nearest_cell_to_centroid, 34);

  const std::vector<FrontierCluster> big = ClusterFrontiers(grid, frontier, 4);
  ASSERT_EQ(big.size(), 1u);
  EXPECT_EQ(big[0].cells, clusters[2].cells);
  EXPECT_EQ(ClusterFrontiers(grid, frontier, 3).size(), 3u);
  EXPECT_TRUE(ClusterFrontiers(grid, frontier, 6).empty());
  EXPECT_TRUE(ClusterFrontiers(grid, {}).empty());
}

TEST(FrontiersTest, ClustersAreEightConnected) {
  const OccupancyGrid grid = FromRows({"....", "....", "...."});
  EXPECT_EQ(ClusterFrontiers(grid, {0, 5}).size(), 1u);   // (0,0)-(1,1) diagonal
  EXPECT_EQ(ClusterFrontiers(grid, {0, 2}).size(), 2u);   // (0,0), (2,0)
  EXPECT_EQ(ClusterFrontiers(grid, {0, 8}).size(), 2u);   // (0,0), (0,2)
  EXPECT_EQ(ClusterFrontiers(grid, {3, 4}).size(), 2u);   // (3,0), (0,1): no wrap across rows
}

TEST(FrontiersTest, ClusteringIsIndependentOfInputOrderAndDuplicates) {
  Rng rng(3);
  GridGeometry g;
  g.width = 40;
  g.height = 30;
  g.resolution = 0.5;
  OccupancyGrid grid(g);
  for (int i = 0; i < grid.size(); ++i) {
    const double u = rng.Uniform();
    grid.Set(i, u < 0.15 ? Cell::kOccupied : (u < 0.18 ? Cell::kUnknown : Cell::kFree));
  }
  const std::vector<int> frontier = FindFrontierCells(grid);
  std::vector<int> shuffled = frontier;
  shuffled.insert(shuffled.end(), frontier.begin(), frontier.begin() + 10);
  for (size_t i = shuffled.size() - 1; i > 0; --i)
    std::swap(shuffled[i], shuffled[rng.UniformInt(i + 1)]);
  const auto a = ClusterFrontiers(grid, frontier, 2);
  const auto b = ClusterFrontiers(grid, shuffled, 2);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 3u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].cells, b[i].cells);
    EXPECT_EQ(a[i].centroid, b[i].centroid);
    EXPECT_EQ(a[i].nearest_cell_to_centroid, b[i].nearest_cell_to_centroid);
  }
}

TEST(FrontiersTest, RandomMapsSatisfyTheDefinitions) {
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    Rng rng(seed);
    GridGeometry g;
    g.width = 25 + static_cast<int>(seed);
    g.height = 19;
    g.resolution = 0.25;
    g.origin = {1.0, -2.0};
    OccupancyGrid grid(g);
    for (int i = 0; i < grid.size(); ++i) {
      const double u = rng.Uniform();
      grid.Set(i, u < 0.2 ? Cell::kOccupied : (u < 0.35 ? Cell::kUnknown : Cell::kFree));
    }
    const std::vector<int> frontier = FindFrontierCells(grid);
    ASSERT_TRUE(std::is_sorted(frontier.begin(), frontier.end()));
    std::vector<uint8_t> is_frontier(static_cast<size_t>(grid.size()), 0);
    for (int c : frontier) is_frontier[c] = 1;
    for (int i = 0; i < grid.size(); ++i) {
      bool unknown_nb = false;
      for (int j = 0; j < grid.size(); ++j)
        unknown_nb |= Adjacent8(g, i, j) && grid.at(j) == Cell::kUnknown;
      EXPECT_EQ(is_frontier[i] != 0, grid.at(i) == Cell::kFree && unknown_nb) << "cell " << i;
    }

    const std::vector<FrontierCluster> clusters = ClusterFrontiers(grid, frontier);
    std::vector<int> owner(static_cast<size_t>(grid.size()), -1);
    size_t total = 0;
    int prev_first = -1;
    for (size_t k = 0; k < clusters.size(); ++k) {
      const FrontierCluster& c = clusters[k];
      ASSERT_FALSE(c.cells.empty());
      EXPECT_GT(c.cells.front(), prev_first);  // ordered by smallest index
      prev_first = c.cells.front();
      total += c.cells.size();
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      for (int cell : c.cells) {
        EXPECT_EQ(owner[cell], -1);
        owner[cell] = static_cast<int>(k);
        sum += g.CellCenter(cell);
      }
      EXPECT_LT((sum / static_cast<double>(c.cells.size()) - c.centroid).norm(), 1e-9);
      EXPECT_TRUE(std::find(c.cells.begin(), c.cells.end(), c.nearest_cell_to_centroid) != c.cells.end());
      for (int cell : c.cells)
        EXPECT_GE((g.CellCenter(cell) - c.centroid).norm(),
                  (g.CellCenter(c.nearest_cell_to_centroid) - c.centroid).norm() - 1e-12);
    }
    EXPECT_EQ(total, frontier.size());
    // Different clusters never touch; every cluster is connected.
    for (int a : frontier) {
      for (int b : frontier) {
        if (Adjacent8(g, a, b)) {
          EXPECT_EQ(owner[a], owner[b]);
        }
      }
    }
    for (const FrontierCluster& c : clusters) {
      std::vector<int> reached = {c.cells.front()};
      for (size_t i = 0; i < reached.size(); ++i)
        for (int other : c.cells)
          if (Adjacent8(g, reached[i], other) &&
              std::find(reached.begin(), reached.end(), other) == reached.end())
            reached.push_back(other);
      EXPECT_EQ(reached.size(), c.cells.size());
    }
  }
}

TEST(FrontiersTest, InvalidIndexThrows) {
  const OccupancyGrid grid = FromRows({"..", ".."});
  EXPECT_THROW(ClusterFrontiers(grid, {4}), std::invalid_argument);
  EXPECT_THROW(ClusterFrontiers(grid, {-1}), std::invalid_argument);
}

}  // namespace
}  // namespace dexplore
