#include "dexplore/navigation/lazy_distance_field.h"

#include <gtest/gtest.h>

#include <algorithm>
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
// none, unknown passable or not, and starts on free, unknown and occupied cells; the last
// twelve mostly open and wider (the flood crosses eight cells at a time there).
std::vector<Case> RandomCases() {
  Rng rng(20261224);
  std::vector<Case> cases;
  for (int i = 0; i < 36; ++i) {
    const bool open = i >= 24;
    const int w = (open ? 20 : 6) + static_cast<int>(rng.UniformInt(open ? 50 : 30)),
              h = 6 + static_cast<int>(rng.UniformInt(30));
    const double p_occ = open ? 0.03 * rng.Uniform() : 0.12 + 0.25 * rng.Uniform();
    const double p_unknown = open ? 0.03 * rng.Uniform() : 0.25 * rng.Uniform();
    Case c{RandomGrid(rng, w, h, p_occ, p_unknown), {}, {}, {}};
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

TEST(LazyDistanceFieldTest, SettleNearestSettlesTheKNearestAndEveryTieOfTheKth) {
  Rng rng(31);
  int cases_with_ties = 0;
  for (const Case& c : RandomCases()) {
    const std::vector<float> full = FullField(c);
    for (int trial = 0; trial < 6; ++trial) {
      // Some cells twice, some unreachable, some at the start; sometimes a few queried first.
      std::vector<int32_t> cells;
      const int count = 1 + static_cast<int>(rng.UniformInt(12));
      for (int i = 0; i < count; ++i) cells.push_back(static_cast<int32_t>(rng.UniformInt(static_cast<uint64_t>(c.grid.size()))));
      if (count > 2) cells.push_back(cells[1]);
      const size_t k = static_cast<size_t>(rng.UniformInt(6));
      LazyDistanceField lazy;
      lazy.Reset(c.grid, c.band, c.start, c.options);
      if (trial % 2 == 1) lazy.Distance(cells[0]);
      lazy.SettleNearest(cells, k);
      std::vector<float> sorted;
      for (const int32_t cell : cells) sorted.push_back(full[static_cast<size_t>(cell)]);
      std::sort(sorted.begin(), sorted.end());
      if (k == 0) continue;
      const float kth = sorted[std::min(k, sorted.size()) - 1];
      int ties = 0;
      for (const int32_t cell : cells) {
        const float d = full[static_cast<size_t>(cell)];
        if (d == kth) ++ties;
        if (d <= kth) {
          ASSERT_TRUE(lazy.Settled(cell)) << "cell " << cell << " at " << d << " is among the " << k << " nearest";
          ASSERT_TRUE(SameBits(lazy.Distance(cell), d));
        }
      }
      if (ties > 1 && std::isfinite(kth)) ++cases_with_ties;
    }
  }
  EXPECT_GT(cases_with_ties, 3);  // ties at the k-th were exercised
}

TEST(LazyDistanceFieldTest, SettleNearestAlsoSettlesACellWhoseCostDiffersOnlyBelowAFloat) {
  // Paths of plain and inflated, orthogonal and diagonal steps in different orders sum to
  // doubles a few ulps apart, which can round to one float: two such cells tie as distances.
  OccupancyGrid grid(fixtures::Geometry(60, 60, 0.5, {0.0, 0.0}));
  for (int i = 0; i < grid.size(); ++i) grid.Set(i, Cell::kFree);
  Rng rng(5);
  const std::vector<uint8_t> band = RandomBand(rng, grid.size(), 0.3);
  PathOptions options;
  options.inflation_penalty = 0.7;
  const Eigen::Vector2d start = grid.geometry().CellCenter(grid.geometry().Index(7, 11));
  LazyDistanceField lazy;
  lazy.Reset(grid, band, start, options);
  std::vector<std::pair<double, int32_t>> order;
  lazy.SettleMore([&](int32_t cell, double cost) {
    order.emplace_back(cost, cell);
    return false;
  });
  int32_t first = -1, second = -1;
  for (size_t i = 1; i < order.size() && first < 0; ++i)
    if (order[i].first > order[i - 1].first &&
        static_cast<float>(order[i].first) == static_cast<float>(order[i - 1].first)) {
      first = order[i - 1].second;
      second = order[i].second;
    }
  ASSERT_GE(first, 0) << "no two costs a float apart: the grid no longer exercises the case";
  lazy.Reset(grid, band, start, options);
  lazy.SettleNearest({second, first}, 1);  // the nearest is `first`; `second` ties with it
  EXPECT_TRUE(lazy.Settled(first));
  EXPECT_TRUE(lazy.Settled(second));
  EXPECT_EQ(lazy.Distance(first), lazy.Distance(second));
}

TEST(LazyDistanceFieldTest, SettleNearestStopsShortOfTheFarCells) {
  OccupancyGrid grid(fixtures::Geometry(40, 40, 0.5, {0.0, 0.0}));
  for (int i = 0; i < grid.size(); ++i) grid.Set(i, Cell::kFree);
  LazyDistanceField lazy;
  lazy.Reset(grid, {}, grid.geometry().CellCenter(0), PathOptions{});
  const int32_t near = grid.geometry().Index(3, 0), far = grid.size() - 1;
  lazy.SettleNearest({far, near}, 1);
  EXPECT_TRUE(lazy.Settled(near));
  EXPECT_FALSE(lazy.Settled(far));
  lazy.SettleNearest({far, near}, 2);  // both: the far one too
  EXPECT_TRUE(lazy.Settled(far));
  EXPECT_THROW(lazy.SettleNearest({grid.size()}, 1), std::out_of_range);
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
