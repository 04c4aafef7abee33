#include "dexplore/world/world_generators.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "dexplore/common/rng.h"
#include "dexplore/world/episode.h"

namespace dexplore {
namespace {

const std::vector<std::string> kGenerated{"forest", "urban", "tunnel"};
// The kinds with a 5 m start square and planning cells of 0.25-0.5 m (indoor: its hall, 0.05-0.1 m).
const std::vector<std::string> kOutdoor{"open", "forest", "urban", "tunnel"};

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
  EXPECT_EQ(WorldKinds(), (std::vector<std::string>{"open", "forest", "urban", "tunnel", "indoor"}));
  EXPECT_DOUBLE_EQ(DefaultResolution("urban"), 0.25);
  EXPECT_DOUBLE_EQ(DefaultResolution("indoor"), 0.05);
  const GeneratedWorld indoor = GenerateWorld("indoor", 1);
  EXPECT_DOUBLE_EQ(indoor.suggested_speed_mps, 0.22);
  EXPECT_DOUBLE_EQ(indoor.suggested_diameter_m, 0.21);
  for (const auto& k : kOutdoor) EXPECT_DOUBLE_EQ(SuggestedDurationS(k), 450.0) << k;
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
  for (const auto& kind : kOutdoor) {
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
  for (const auto& kind : kOutdoor) {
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


// ---------------------------------------------------------------- indoor

std::string ThrowMessage(void (*call)()) {
  try {
    call();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(IndoorWorld, DeterministicPerSeedAndSize) {
  const GeneratedWorld a = GenerateWorld("indoor", 3, 0.0, {40.0, 25.0}), b = GenerateWorld("indoor", 3, 0.0, {40.0, 25.0});
  EXPECT_EQ(a.truth.cells(), b.truth.cells());
  EXPECT_EQ(a.default_start, b.default_start);
  EXPECT_EQ(a.stats, b.stats);
  EXPECT_NE(a.truth.cells(), GenerateWorld("indoor", 4, 0.0, {40.0, 25.0}).truth.cells());
  // The default size is 30 x 20 m, given or not.
  EXPECT_EQ(GenerateWorld("indoor", 3).truth.cells(), GenerateWorld("indoor", 3, 0.0, {30.0, 20.0}).truth.cells());
}

TEST(IndoorWorld, SizeHonouredAndDurationFromIt) {
  struct Case {
    double w, h, duration;
  };
  // max(450, 5 W H / (5 x 0.22 x 2 x 1.5)) rounded up to 50 s.
  for (const Case& c : {Case{15, 10, 450}, Case{30, 20, 950}, Case{60, 40, 3650}, Case{37.5, 12.25, 700},
                        Case{200, 200, 60650}}) {
    EXPECT_DOUBLE_EQ(SuggestedDurationS("indoor", {c.w, c.h}), c.duration) << c.w << "x" << c.h;
    if (c.w > 100) continue;  // generating the largest floor takes a while; its size rule is the same
    const GeneratedWorld w = GenerateWorld("indoor", 2, 0.0, {c.w, c.h});
    EXPECT_NEAR(w.truth.width() * w.truth.resolution(), c.w, w.truth.resolution()) << c.w;
    EXPECT_NEAR(w.truth.height() * w.truth.resolution(), c.h, w.truth.resolution()) << c.h;
    EXPECT_DOUBLE_EQ(w.truth.resolution(), 0.05);
    EXPECT_DOUBLE_EQ(w.suggested_duration_s, c.duration);
    EXPECT_GE(w.stats.at("rooms"), 3) << c.w << "x" << c.h;
  }
  EXPECT_DOUBLE_EQ(SuggestedDurationS("indoor"), 950.0);
}

TEST(IndoorWorld, BadSizeOrResolutionThrows) {
  const std::string other = ThrowMessage(+[] { GenerateWorld("forest", 1, 0.0, {30.0, 20.0}); });
  EXPECT_NE(other.find("only indoor worlds take a size"), std::string::npos) << other;
  EXPECT_NE(other.find("drop the size"), std::string::npos) << other;
  for (auto call : {+[] { GenerateWorld("indoor", 1, 0.0, {5.0, 20.0}); },
                    +[] { GenerateWorld("indoor", 1, 0.0, {30.0, 250.0}); },
                    +[] { GenerateWorld("indoor", 1, 0.0, {30.0, 0.0}); },
                    +[] { GenerateWorld("indoor", 1, 0.0, {std::numeric_limits<double>::quiet_NaN(), 20.0}); }}) {
    const std::string msg = ThrowMessage(call);
    EXPECT_NE(msg.find("out of range"), std::string::npos) << msg;
    EXPECT_NE(msg.find("10..200 m"), std::string::npos) << msg;
  }
  EXPECT_THROW(CheckWorldSize("urban", {75.0, 50.0}), std::invalid_argument);  // the kind's own size, still not its to take
  EXPECT_NO_THROW(CheckWorldSize("urban", {0.0, 0.0}));
  const std::string coarse = ThrowMessage(+[] { GenerateWorld("indoor", 1, 0.25); });
  EXPECT_NE(coarse.find("too coarse for an indoor world"), std::string::npos) << coarse;
  EXPECT_NO_THROW(GenerateWorld("indoor", 1, 0.1, {15.0, 10.0}));
}

TEST(IndoorWorld, RoomsDoorsLoopsAndDeadEnds) {
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    const GeneratedWorld w = GenerateWorld("indoor", seed);
    const auto& s = w.stats;
    EXPECT_GE(s.at("door_width_min_m"), 0.8) << seed;
    EXPECT_LE(s.at("door_width_max_m"), 1.2) << seed;
    EXPECT_GE(s.at("doors"), s.at("rooms")) << seed << ": every room has a door";
    EXPECT_GE(s.at("rooms"), 15) << seed;
    EXPECT_GE(s.at("loops"), 1) << seed;
    EXPECT_GE(s.at("dead_ends"), 1) << seed;
    EXPECT_GE(s.at("furniture"), s.at("rooms")) << seed;
    EXPECT_GE(s.at("wall_thickness_m"), 0.1) << seed;
    EXPECT_LE(s.at("wall_thickness_m"), 0.2) << seed;
    // Walls and furniture take 10-30 % of the floor.
    const double floor_m2 = w.truth.width() * w.truth.height() * w.truth.resolution() * w.truth.resolution();
    EXPECT_NEAR(s.at("free_area_m2") / floor_m2, 1.0 - OccupiedFraction(w.truth), 1e-9);
    EXPECT_NEAR(OccupiedFraction(w.truth), 0.2, 0.1) << seed;
  }
}

// Openings in horizontal walls (doors, and corridors joining corridors):
// in a row through a wall, a run of free cells whose ends are wall, i.e.
// occupied for one wall thickness across with free cells beyond. No opening
// is narrower than a door (0.8 m, less a cell at either jamb).
TEST(IndoorWorld, DoorOpeningsAtLeastADoorWide) {
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const GeneratedWorld w = GenerateWorld("indoor", seed);
    const OccupancyGrid& g = w.truth;
    const double res = g.resolution();
    EXPECT_GT(ThinWallCells(g), 2000) << "seed " << seed << ": no interior walls";
    const int wall = static_cast<int>(std::lround(w.stats.at("wall_thickness_m") / res));
    // Occupied extent across (along y) at column x through row y, or -1 if it does not end in free cells.
    auto across = [&](int x, int y) {
      int lo = y, hi = y;
      while (lo > 0 && g.at(x, lo - 1) == Cell::kOccupied) --lo;
      while (hi < g.height() - 1 && g.at(x, hi + 1) == Cell::kOccupied) ++hi;
      if (lo == 0 || hi == g.height() - 1) return -1;
      return hi - lo + 1;
    };
    auto is_wall = [&](int x, int y) {
      const int n = across(x, y);
      return n >= wall - 1 && n <= wall + 1;
    };
    int doors = 0, narrow = 0;
    for (int iy = 1; iy < g.height() - 1; ++iy)
      for (int ix = 1; ix < g.width() - 1;) {
        if (g.at(ix, iy) != Cell::kFree || g.at(ix - 1, iy) != Cell::kOccupied || !is_wall(ix - 1, iy)) {
          ++ix;
          continue;
        }
        int end = ix;
        while (end < g.width() && g.at(end, iy) == Cell::kFree) ++end;
        if (end < g.width() && is_wall(end, iy)) {
          const double len = (end - ix) * res;
          narrow += len < 0.8 - 2 * res;
          doors += len >= 0.8 - 2 * res && len <= 1.2 + 2 * res;
        }
        ix = end;
      }
    EXPECT_GT(doors, 10) << "seed " << seed;
    EXPECT_EQ(narrow, 0) << "seed " << seed << ": an opening narrower than a door";
  }
}

TEST(IndoorWorld, PassableForATurtleBot) {
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    for (double res : {0.0, 0.1}) {
      const GeneratedWorld w = GenerateWorld("indoor", seed, res);
      const std::vector<uint8_t> inflated = InflateObstacles(w.truth, 0.75 * w.suggested_diameter_m);
      std::vector<uint8_t> ok = FreeMask(w.truth);
      int64_t total = 0;
      for (size_t i = 0; i < ok.size(); ++i) total += ok[i] = ok[i] && !inflated[i];
      const std::vector<uint8_t> seen = Reachable(w.truth.geometry(), ok, StartIndex(w));
      int64_t reached = 0;
      for (uint8_t v : seen) reached += v;
      EXPECT_GT(static_cast<double>(reached) / static_cast<double>(total), 0.99) << "seed " << seed << " res " << res;
    }
  }
}

// The team starts in a furniture-free hall: five TurtleBot3s fit in the
// indoor start area (3 m, python/dexplore/config.py WORLD_DEFAULTS), all in
// the hall, and the hall is at least 3.5 m a side.
TEST(IndoorWorld, StartHallHoldsTheTeam) {
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    for (const Eigen::Vector2d& size : {Eigen::Vector2d(30, 20), Eigen::Vector2d(15, 10), Eigen::Vector2d(10, 10)}) {
      const GeneratedWorld w = GenerateWorld("indoor", seed, 0.0, size);
      const OccupancyGrid& t = w.truth;
      for (int i = 0; i < t.size(); ++i) {
        if ((t.geometry().CellCenter(i) - w.default_start).cwiseAbs().maxCoeff() < 1.7) {
          ASSERT_EQ(t.at(i), Cell::kFree) << "seed " << seed << " size " << size.transpose();
        }
      }
      EXPECT_GE(w.stats.at("hall_area_m2"), 3.5 * 3.5);
      Rng rng(seed);
      const std::vector<Eigen::Vector2d> starts = SampleStarts(t, w.default_start, 3.0, 5, 0.21, rng);
      ASSERT_EQ(starts.size(), 5u);
      for (const auto& p : starts) EXPECT_LE((p - w.default_start).cwiseAbs().maxCoeff(), 1.5 + 1e-9);
    }
  }
}

}  // namespace
}  // namespace dexplore
