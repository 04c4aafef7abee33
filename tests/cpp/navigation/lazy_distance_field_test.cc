#include "dexplore/navigation/lazy_distance_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <thread>
#include <vector>

#include "dexplore/common/rng.h"
#include "dexplore/map/occupancy_grid.h"
#include "dexplore/navigation/path_planner.h"
#include "testing/grids.h"

namespace dexplore {
namespace {

// Random ternary map off the origin: p_occ occupied, p_unknown unknown, the rest free.
OccupancyGrid RandomGrid(Rng& rng, int width, int height, double p_occ, double p_unknown) {
  OccupancyGrid grid(fixtures::Geometry(width, height, 0.5, {-3.0, 2.0}));
  for (int i = 0; i < grid.size(); ++i) {
    const double u = rng.Uniform();
    grid.Set(i, u < p_occ ? Cell::kOccupied : (u < p_occ + p_unknown ? Cell::kUnknown : Cell::kFree));
  }
  return grid;
}

std::vector<uint8_t> RandomBand(Rng& rng, int size, double p) {
  std::vector<uint8_t> band(static_cast<size_t>(size));
  for (uint8_t& b : band) b = rng.Uniform() < p ? 1 : 0;
  return band;
}

bool SameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

struct Case {
  OccupancyGrid grid;
  std::vector<uint8_t> band;
  Eigen::Vector2d start;
  PathOptions options;
};

// Grids with walls of occupied and unknown cells (so components are split), inflation bands or
// none, unknown passable or not, and starts on free, unknown and occupied cells.
std::vector<Case> RandomCases() {
  Rng rng(20261224);
  std::vector<Case> cases;
  for (int i = 0; i < 24; ++i) {
    const int w = 6 + static_cast<int>(rng.UniformInt(30)), h = 6 + static_cast<int>(rng.UniformInt(30));
    Case c{RandomGrid(rng, w, h, 0.12 + 0.25 * rng.Uniform(), 0.25 * rng.Uniform()), {}, {}, {}};
    if (i % 3 != 0) c.band = RandomBand(rng, c.grid.size(), 0.3);
    c.options.unknown_passable = i % 4 == 1;
    c.options.inflation_penalty = i % 2 == 0 ? 4.0 : 0.0;
    const int s = static_cast<int>(rng.UniformInt(static_cast<uint64_t>(c.grid.size())));
    c.start = c.grid.geometry().CellCenter(s) + Eigen::Vector2d(0.1, -0.1);
    cases.push_back(std::move(c));
  }
  return cases;
}

std::vector<float> FullField(const Case& c) {
  PathPlanner planner;
  PathOptions options = c.options;
  options.keep_paths = false;
  std::vector<float> dist;
  planner.DistanceField(c.grid, c.band, c.start, options, &dist);
  return dist;
}

TEST(LazyDistanceFieldTest, EveryAnswerIsTheFullFieldsBitForBitInAnyQueryOrder) {
  Rng order(7);
  int reachable = 0, unreachable = 0;
  for (const Case& c : RandomCases()) {
    const std::vector<float> full = FullField(c);
    LazyDistanceField lazy;
    lazy.Reset(c.grid, c.band, c.start, c.options);
    // Reachability needs no search, and agrees with the field everywhere.
    for (int cell = 0; cell < c.grid.size(); ++cell) {
      ASSERT_EQ(lazy.Reachable(cell), std::isfinite(full[static_cast<size_t>(cell)])) << "cell " << cell;
      (lazy.Reachable(cell) ? reachable : unreachable) += 1;
    }
    // Queries in a random order, each resuming the search as far as it needs.
    for (int q = 0; q < 3 * c.grid.size(); ++q) {
      const int cell = static_cast<int>(order.UniformInt(static_cast<uint64_t>(c.grid.size())));
      ASSERT_TRUE(SameBits(lazy.Distance(cell), full[static_cast<size_t>(cell)])) << "cell " << cell;
      ASSERT_TRUE(lazy.Settled(cell));
    }
  }
  EXPECT_GT(reachable, 1000);
  EXPECT_GT(unreachable, 1000);
}

TEST(LazyDistanceFieldTest, ANearQueryLeavesFarCellsUnsettledAndSettleMoreGoesOnInOrder) {
  // An open 40 x 40 grid: the start's neighbour is settled at once, the far corner is not.
  OccupancyGrid grid(fixtures::Geometry(40, 40, 0.5, {0.0, 0.0}));
  for (int i = 0; i < grid.size(); ++i) grid.Set(i, Cell::kFree);
  PathOptions options;
  LazyDistanceField lazy;
  lazy.Reset(grid, {}, grid.geometry().CellCenter(0), options);
  EXPECT_FLOAT_EQ(lazy.Distance(1), 0.5f);
  EXPECT_FALSE(lazy.Settled(grid.size() - 1));
  const std::vector<float> full = FullField(Case{grid, {}, grid.geometry().CellCenter(0), options});
  // The rest arrives in nondecreasing cost, each cell once, at the full field's values.
  std::vector<int> seen(static_cast<size_t>(grid.size()), 0);
  double last = 0.0;
  int count = 0;
  const bool stopped = lazy.SettleMore([&](int32_t cell, double cost) {
    EXPECT_GE(cost, last);
    last = cost;
    ++seen[static_cast<size_t>(cell)];
    EXPECT_TRUE(SameBits(static_cast<float>(cost), full[static_cast<size_t>(cell)]));
    return ++count == 100;  // stop, then go on from the next cell
  });
  EXPECT_TRUE(stopped);
  EXPECT_FALSE(lazy.SettleMore([&](int32_t cell, double cost) {
    EXPECT_GE(cost, last);
    last = cost;
    ++seen[static_cast<size_t>(cell)];
    return false;
  }));
  int settled_twice = 0, settled_once = 0;
  for (int n : seen) {
    if (n > 1) ++settled_twice;
    if (n == 1) ++settled_once;
  }
  EXPECT_EQ(settled_twice, 0);
  // The first two cells (the start and cell 1) were settled by the query before.
  EXPECT_GE(settled_once, grid.size() - 2);
  EXPECT_TRUE(lazy.Settled(grid.size() - 1));
  EXPECT_TRUE(SameBits(lazy.Distance(grid.size() - 1), full.back()));
}

TEST(LazyDistanceFieldTest, AnswersForTheGridAsItWasAtReset) {
  OccupancyGrid grid(fixtures::Geometry(10, 3, 1.0, {0.0, 0.0}));
  for (int i = 0; i < grid.size(); ++i) grid.Set(i, Cell::kFree);
  LazyDistanceField lazy;
  PathOptions options;
  lazy.Reset(grid, {}, {0.5, 1.5}, options);
  for (int y = 0; y < 3; ++y) grid.Set(grid.geometry().Index(5, y), Cell::kOccupied);  // a wall, after Reset
  EXPECT_TRUE(lazy.Reachable(grid.geometry().Index(9, 1)));
  EXPECT_FLOAT_EQ(lazy.Distance(grid.geometry().Index(9, 1)), 9.0f);
  lazy.Reset(grid, {}, {0.5, 1.5}, options);  // now the wall counts
  EXPECT_FALSE(lazy.Reachable(grid.geometry().Index(9, 1)));
  EXPECT_EQ(lazy.Distance(grid.geometry().Index(9, 1)), PathPlanner::kUnreachable);
  EXPECT_TRUE(lazy.Settled(grid.geometry().Index(9, 1)));
}

TEST(LazyDistanceFieldTest, AFieldStopsAnsweringOnceAnotherOnItsThreadIsReset) {
  OccupancyGrid grid(fixtures::Geometry(12, 12, 0.5, {0.0, 0.0}));
  for (int i = 0; i < grid.size(); ++i) grid.Set(i, Cell::kFree);
  PathOptions options;
  LazyDistanceField first, second;
  first.Reset(grid, {}, grid.geometry().CellCenter(0), options);
  EXPECT_TRUE(first.ready());
  EXPECT_FLOAT_EQ(first.Distance(1), 0.5f);
  second.Reset(grid, {}, grid.geometry().CellCenter(5), options);  // the thread's arrays are second's now
  EXPECT_FALSE(first.ready());
  EXPECT_THROW(first.Distance(1), std::logic_error);
  EXPECT_THROW(first.Reachable(1), std::logic_error);
  EXPECT_THROW(first.SettleMore([](int32_t, double) { return false; }), std::logic_error);
  EXPECT_FLOAT_EQ(second.Distance(4), 0.5f);
  first.Reset(grid, {}, grid.geometry().CellCenter(0), options);  // answers again, from its own start
  EXPECT_FLOAT_EQ(first.Distance(2), 1.0f);
  // Another thread has arrays of its own: it can neither read this thread's field nor disturb it.
  bool refused = false;
  std::thread other([&] {
    try {
      first.Distance(2);
    } catch (const std::logic_error&) {
      refused = true;
    }
    LazyDistanceField theirs;
    theirs.Reset(grid, {}, grid.geometry().CellCenter(7), options);
  });
  other.join();
  EXPECT_TRUE(refused);
  EXPECT_TRUE(first.ready());
  EXPECT_FLOAT_EQ(first.Distance(3), 1.5f);
}

TEST(LazyDistanceFieldTest, BadInputIsRefusedWithTheProblemNamed) {
  OccupancyGrid grid(fixtures::Geometry(8, 8, 0.5, {0.0, 0.0}));
  LazyDistanceField lazy;
  EXPECT_THROW(lazy.Distance(0), std::logic_error);  // before Reset
  PathOptions options;
  EXPECT_THROW(lazy.Reset(grid, {}, {-1.0, 1.0}, options), std::invalid_argument);        // start off the grid
  EXPECT_THROW(lazy.Reset(grid, {1, 0}, {1.0, 1.0}, options), std::invalid_argument);     // band of the wrong size
  PathOptions bounded;
  bounded.max_cost_m = 3.0;
  EXPECT_THROW(lazy.Reset(grid, {}, {1.0, 1.0}, bounded), std::invalid_argument);         // a bounded field
  PathOptions negative;
  negative.inflation_penalty = -1.0;
  EXPECT_THROW(lazy.Reset(grid, {}, {1.0, 1.0}, negative), std::invalid_argument);
  lazy.Reset(grid, {}, {1.0, 1.0}, options);
  EXPECT_THROW(lazy.Distance(-1), std::out_of_range);
  EXPECT_THROW(lazy.Distance(grid.size()), std::out_of_range);
  EXPECT_THROW(lazy.Reachable(grid.size()), std::out_of_range);
  EXPECT_THROW(lazy.SettleMore(PathPlanner::SettleFn{}), std::invalid_argument);
}

}  // namespace
}  // namespace dexplore
