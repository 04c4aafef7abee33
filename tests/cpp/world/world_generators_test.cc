#include "dexplore/world/world_generators.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace dexplore {
namespace {

const std::vector<std::string> kGenerated{"forest", "urban", "tunnel"};

double OccupiedFraction(const OccupancyGrid& g) {
  int64_t occ = 0;
  for (uint8_t v : g.cells()) occ += v == static_cast<uint8_t>(Cell::kOccupied);
  return static_cast<double>(occ) / g.size();
}

// Independent of the generator: cells reachable from `start` through cells
// with passable[i] != 0, 8-connected, a diagonal step needing both
// orthogonal neighbours passable.
std::vector<uint8_t> Reachable(const GridGeometry& g, const std::vector<uint8_t>& passable, int start) {
  std::vector<uint8_t> seen(passable.size(), 0);
  if (!passable[start]) return seen;
  std::vector<int> stack{start};
  seen[start] = 1;
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    const int ix = i % g.width, iy = i / g.width;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = ix + dx, y = iy + dy;
        if ((dx == 0 && dy == 0) || !g.InBounds(x, y)) continue;
        const int j = g.Index(x, y);
        if (seen[j] || !passable[j]) continue;
        if (dx != 0 && dy != 0 && (!passable[g.Index(x, iy)] || !passable[g.Index(ix, y)])) continue;
        seen[j] = 1;
        stack.push_back(j);
      }
  }
  return seen;
}

std::vector<uint8_t> FreeMask(const OccupancyGrid& g) {
  std::vector<uint8_t> m(static_cast<size_t>(g.size()));
  for (int i = 0; i < g.size(); ++i) m[i] = g.at(i) == Cell::kFree;
  return m;
}

int StartIndex(const GeneratedWorld& w) {
  const Eigen::Vector2i c = w.truth.geometry().WorldToCell(w.default_start);
  return w.truth.geometry().Index(c.x(), c.y());
}

TEST(WorldGenerators, KindsAndDefaults) {
  EXPECT_EQ(WorldKinds(), (std::vector<std::string>{"open", "forest", "urban", "tunnel"}));
  EXPECT_DOUBLE_EQ(DefaultResolution("urban"), 0.25);
  for (const char* k : {"open", "forest", "tunnel"}) EXPECT_DOUBLE_EQ(DefaultResolution(k), 0.5);
  EXPECT_DOUBLE_EQ(GenerateWorld("open", 1).suggested_speed_mps, 2.0);
  EXPECT_DOUBLE_EQ(GenerateWorld("forest", 1).suggested_speed_mps, 1.0);
  EXPECT_DOUBLE_EQ(GenerateWorld("urban", 1).suggested_diameter_m, 0.5);
  EXPECT_DOUBLE_EQ(GenerateWorld("tunnel", 1).suggested_diameter_m, 1.0);
}

TEST(WorldGenerators, UnknownKindThrowsListingKinds) {
  for (auto call : {+[] { GenerateWorld("swamp", 1); }, +[] { DefaultResolution("swamp"); }}) {
    try {
      call();
      FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("swamp"), std::string::npos) << msg;
      for (const auto& k : WorldKinds()) EXPECT_NE(msg.find(k), std::string::npos) << msg;
    }
  }
}

TEST(WorldGenerators, BadResolutionThrows) {
  EXPECT_THROW(GenerateWorld("forest", 1, 2.0), std::invalid_argument);
  EXPECT_THROW(GenerateWorld("forest", 1, 0.01), std::invalid_argument);
  EXPECT_THROW(GenerateWorld("forest", 1, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_NO_THROW(GenerateWorld("forest", 1, -1.0));  // <= 0 selects the default
}

TEST(WorldGenerators, DeterministicPerSeed) {
  for (const auto& kind : WorldKinds()) {
    const GeneratedWorld a = GenerateWorld(kind, 7), b = GenerateWorld(kind, 7);
    EXPECT_EQ(a.truth.cells(), b.truth.cells()) << kind;
    EXPECT_EQ(a.default_start, b.default_start) << kind;
  }
  // The open world is empty for every seed; the others must vary.
  for (const auto& kind : kGenerated)
    EXPECT_NE(GenerateWorld(kind, 7).truth.cells(), GenerateWorld(kind, 8).truth.cells()) << kind;
}

TEST(WorldGenerators, SizesAndOccupiedFractions) {
  struct Expect {
    const char* kind;
    double w_m, h_m, frac, tol;
  };
  for (const Expect& e : {Expect{"open", 100, 100, 0.02, 0.01}, Expect{"forest", 60, 60, 0.20, 0.025},
                          Expect{"urban", 75, 50, 0.65, 0.03}, Expect{"tunnel", 100, 100, 0.60, 0.03}}) {
    for (uint64_t seed = 1; seed <= 5; ++seed) {
      const GeneratedWorld w = GenerateWorld(e.kind, seed);
      EXPECT_EQ(w.kind, e.kind);
      EXPECT_DOUBLE_EQ(w.truth.resolution(), DefaultResolution(e.kind));
      EXPECT_NEAR(w.truth.width() * w.truth.resolution(), e.w_m, w.truth.resolution()) << e.kind;
      EXPECT_NEAR(w.truth.height() * w.truth.resolution(), e.h_m, w.truth.resolution()) << e.kind;
      EXPECT_EQ(w.truth.geometry().origin, Eigen::Vector2d::Zero());
      EXPECT_NEAR(OccupiedFraction(w.truth), e.frac, e.tol) << e.kind << " seed " << seed;
    }
  }
}

TEST(WorldGenerators, BorderOccupiedNoUnknownStartAreaFree) {
  for (const auto& kind : WorldKinds()) {
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      const GeneratedWorld w = GenerateWorld(kind, seed);
      const OccupancyGrid& t = w.truth;
      EXPECT_EQ(t.known_count(), t.size()) << kind << ": only free/occupied cells";
      for (int ix = 0; ix < t.width(); ++ix) {
        ASSERT_EQ(t.at(ix, 0), Cell::kOccupied) << kind;
        ASSERT_EQ(t.at(ix, t.height() - 1), Cell::kOccupied) << kind;
      }
      for (int iy = 0; iy < t.height(); ++iy) {
        ASSERT_EQ(t.at(0, iy), Cell::kOccupied) << kind;
        ASSERT_EQ(t.at(t.width() - 1, iy), Cell::kOccupied) << kind;
      }
      int in_square = 0;
      for (int i = 0; i < t.size(); ++i) {
        const Eigen::Vector2d d = (t.geometry().CellCenter(i) - w.default_start).cwiseAbs();
        if (d.maxCoeff() < 2.5) {
          ++in_square;
          ASSERT_EQ(t.at(i), Cell::kFree) << kind << " seed " << seed << ": start area cell " << i;
        }
      }
      const double side_cells = 5.0 / t.resolution();
      EXPECT_NEAR(in_square, side_cells * side_cells, 2 * side_cells + 1) << kind;
    }
  }
}

TEST(WorldGenerators, EveryFreeCellConnectedToStart) {
  for (const auto& kind : WorldKinds()) {
    for (uint64_t seed = 1; seed <= 5; ++seed) {
      const GeneratedWorld w = GenerateWorld(kind, seed);
      const std::vector<uint8_t> free = FreeMask(w.truth);
      const std::vector<uint8_t> seen = Reachable(w.truth.geometry(), free, StartIndex(w));
      EXPECT_EQ(seen, free) << kind << " seed " << seed << ": a free cell is not reachable from the start";
    }
  }
}

// Most free space the robot's centre may occupy (outside the inflated
// obstacles, 0.75 x diameter as the planner inflates) is reachable by it.
TEST(WorldGenerators, PassableForTheSuggestedRobot) {
  for (const auto& kind : kGenerated) {
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      for (double res : {0.0, 0.25}) {
        const GeneratedWorld w = GenerateWorld(kind, seed, res);
        const std::vector<uint8_t> inflated = InflateObstacles(w.truth, 0.75 * w.suggested_diameter_m);
        std::vector<uint8_t> ok = FreeMask(w.truth);
        int64_t total = 0;
        for (size_t i = 0; i < ok.size(); ++i) total += ok[i] = ok[i] && !inflated[i];
        const std::vector<uint8_t> seen = Reachable(w.truth.geometry(), ok, StartIndex(w));
        int64_t reached = 0;
        for (uint8_t s : seen) reached += s;
        EXPECT_GT(static_cast<double>(reached) / static_cast<double>(total), 0.95) << kind << " seed " << seed << " res " << res;
      }
    }
  }
}

TEST(WorldGenerators, ResolutionIndependent) {
  for (const auto& kind : WorldKinds()) {
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      const GeneratedWorld fine = GenerateWorld(kind, seed, 0.25), coarse = GenerateWorld(kind, seed, 0.5);
      EXPECT_EQ(fine.truth.width(), 2 * coarse.truth.width());
      EXPECT_NEAR(OccupiedFraction(fine.truth), OccupiedFraction(coarse.truth), 0.02) << kind << " seed " << seed;
      EXPECT_LT((fine.default_start - coarse.default_start).norm(), 1e-9) << kind;
      // The same places are occupied: most coarse cells agree with the fine
      // cell at their lower-left quarter.
      int agree = 0;
      const OccupancyGrid& c = coarse.truth;
      for (int iy = 0; iy < c.height(); ++iy)
        for (int ix = 0; ix < c.width(); ++ix) agree += c.at(ix, iy) == fine.truth.at(2 * ix, 2 * iy);
      EXPECT_GT(static_cast<double>(agree) / c.size(), 0.9) << kind << " seed " << seed;
    }
  }
}

TEST(WorldGenerators, ForestKeepsTheStartClear) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const GeneratedWorld w = GenerateWorld("forest", seed);
    for (int i = 0; i < w.truth.size(); ++i) {
      if ((w.truth.geometry().CellCenter(i) - w.default_start).norm() < 4.5) {
        ASSERT_EQ(w.truth.at(i), Cell::kFree) << "seed " << seed;
      }
    }
  }
}

// Occupied runs at most 0.5 m long with free space on both sides: walls.
int64_t ThinWallCells(const OccupancyGrid& g) {
  const int max_run = static_cast<int>(std::lround(0.5 / g.resolution()));
  int64_t count = 0;
  for (int iy = 1; iy < g.height() - 1; ++iy) {
    for (int ix = 1; ix < g.width() - 1;) {
      if (g.at(ix, iy) != Cell::kOccupied) {
        ++ix;
        continue;
      }
      int end = ix;
      while (end < g.width() && g.at(end, iy) == Cell::kOccupied) ++end;
      if (g.at(ix - 1, iy) == Cell::kFree && end < g.width() && end - ix <= max_run) count += end - ix;
      ix = end;
    }
  }
  return count;
}

TEST(WorldGenerators, UrbanBuildingsHaveExplorableRooms) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const GeneratedWorld w = GenerateWorld("urban", seed);
    EXPECT_GT(ThinWallCells(w.truth), 100) << "seed " << seed << ": no interior walls";
  }
}

// Loops in the tunnel network leave rock islands not attached to the border.
TEST(WorldGenerators, TunnelNetworkHasLoops) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const GeneratedWorld w = GenerateWorld("tunnel", seed);
    std::vector<uint8_t> rock(static_cast<size_t>(w.truth.size()));
    for (int i = 0; i < w.truth.size(); ++i) rock[i] = w.truth.IsOccupied(i);
    const std::vector<uint8_t> attached = Reachable(w.truth.geometry(), rock, 0);
    int64_t islands = 0;
    for (size_t i = 0; i < rock.size(); ++i) islands += rock[i] && !attached[i];
    EXPECT_GT(islands, 0) << "seed " << seed;
  }
}

}  // namespace
}  // namespace dexplore
