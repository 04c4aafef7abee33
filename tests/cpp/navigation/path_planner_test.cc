#include "dexplore/navigation/path_planner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <queue>
#include <stdexcept>
#include <vector>

#include "dexplore/common/rng.h"
#include "dexplore/map/occupancy_grid.h"
#include "testing/grids.h"

namespace dexplore {
namespace {

constexpr double kSqrt2 = 1.41421356237309504880;

// This suite's grids sit off the origin, so world/cell conversions are exercised.
GridGeometry Geometry(int width, int height, double resolution, Eigen::Vector2d origin = {-3.0, 2.0}) {
  return fixtures::Geometry(width, height, resolution, origin);
}

// Random ternary map: p_occ occupied, p_unknown unknown, the rest free.
OccupancyGrid RandomGrid(Rng& rng, int width, int height, double p_occ, double p_unknown) {
  OccupancyGrid grid(Geometry(width, height, 0.5));
  for (int i = 0; i < grid.size(); ++i) {
    const double u = rng.Uniform();
    grid.Set(i, u < p_occ ? Cell::kOccupied : (u < p_occ + p_unknown ? Cell::kUnknown : Cell::kFree));
  }
  return grid;
}

int RandomCellOfState(Rng& rng, const OccupancyGrid& grid, Cell state) {
  for (;;) {
    const int i = static_cast<int>(rng.UniformInt(static_cast<uint64_t>(grid.size())));
    if (grid.at(i) == state) return i;
  }
}

int CellOf(const OccupancyGrid& grid, const Eigen::Vector2d& p) {
  const Eigen::Vector2i c = grid.geometry().WorldToCell(p);
  return grid.geometry().Index(c.x(), c.y());
}

struct PathCheck {
  bool valid = true;
  double cost = 0.0;  // penalised length, metres
  std::string why;
};

// Walks the path from the start cell and checks every contract of Plan:
// 8-neighbour steps, exact cell centres, never occupied, no corner cutting,
// unknown avoided when not passable; also returns the penalised cost.
PathCheck CheckPath(const OccupancyGrid& grid, const std::vector<uint8_t>& inflated, int start, int goal,
                    const std::vector<Eigen::Vector2d>& path, const PathOptions& options) {
  PathCheck out;
  const GridGeometry& g = grid.geometry();
  auto fail = [&](const std::string& why) {
    out.valid = false;
    out.why = why;
    return out;
  };
  int prev = start;
  for (const Eigen::Vector2d& p : path) {
    const int c = CellOf(grid, p);
    if ((g.CellCenter(c) - p).norm() > 1e-12) return fail("not a cell centre");
    const int px = prev % g.width, py = prev / g.width, cx = c % g.width, cy = c / g.width;
    const int dx = cx - px, dy = cy - py;
    if (std::abs(dx) > 1 || std::abs(dy) > 1 || (dx == 0 && dy == 0)) return fail("not an 8-neighbour step");
    if (grid.IsOccupied(c)) return fail("entered an occupied cell");
    if (!options.unknown_passable && grid.at(c) == Cell::kUnknown) return fail("entered an unknown cell");
    if (dx != 0 && dy != 0 && (grid.IsOccupied(g.Index(px + dx, py)) || grid.IsOccupied(g.Index(px, py + dy))))
      return fail("cut a corner past an occupied cell");
    const double len = (dx != 0 && dy != 0) ? kSqrt2 * g.resolution : g.resolution;
    out.cost += len * ((!inflated.empty() && inflated[c]) ? 1.0 + options.inflation_penalty : 1.0);
    prev = c;
  }
  if (prev != goal) return fail("does not end at the goal cell");
  return out;
}

TEST(PathPlannerTest, AStarMatchesDijkstraAndPathsAreValidOnRandomGrids) {
  PathPlanner astar;
  PathPlanner dijkstra;
  std::vector<Eigen::Vector2d> path;
  std::vector<float> dist;
  int found = 0, not_found = 0;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    Rng rng(seed);
    const OccupancyGrid grid = RandomGrid(rng, 37 + static_cast<int>(seed), 29, 0.28, 0.12);
    const std::vector<uint8_t> inflated = InflateObstacles(grid, 0.5);
    for (bool unknown_passable : {true, false}) {
      for (double penalty : {0.0, 4.0}) {
        PathOptions options;
        options.unknown_passable = unknown_passable;
        options.inflation_penalty = penalty;
        const int s = RandomCellOfState(rng, grid, Cell::kFree);
        const Eigen::Vector2d start = grid.geometry().CellCenter(s);
        dijkstra.DistanceField(grid, inflated, start, options, &dist);
        ASSERT_EQ(dist.size(), static_cast<size_t>(grid.size()));
        EXPECT_EQ(dist[s], 0.0f);
        for (int q = 0; q < 25; ++q) {
          const int t = static_cast<int>(rng.UniformInt(static_cast<uint64_t>(grid.size())));
          // A random point inside the goal cell, not just its centre.
          const Eigen::Vector2d goal =
              grid.geometry().CellCenter(t) +
              Eigen::Vector2d(rng.Uniform(-0.24, 0.24), rng.Uniform(-0.24, 0.24)) * grid.resolution();
          const bool ok = astar.Plan(grid, inflated, start, goal, options, &path);
          if (t == s) {
            EXPECT_TRUE(ok);
            EXPECT_TRUE(path.empty());
            continue;
          }
          ASSERT_EQ(ok, std::isfinite(dist[t])) << "seed " << seed << " goal " << t;
          if (!ok) {
            EXPECT_TRUE(path.empty());
            ++not_found;
            continue;
          }
          ++found;
          const PathCheck check = CheckPath(grid, inflated, s, t, path, options);
          ASSERT_TRUE(check.valid) << check.why << " (seed " << seed << ")";
          EXPECT_NEAR(check.cost, dist[t], 1e-4 * (1.0 + dist[t])) << "seed " << seed;
        }
      }
    }
  }
  // The property is only meaningful if both outcomes were exercised.
  EXPECT_GT(found, 200);
  EXPECT_GT(not_found, 20);
}

TEST(PathPlannerTest, DistanceFieldIsSymmetricWithoutInflation) {
  PathPlanner planner;
  std::vector<float> from_a, from_b;
  int finite_pairs = 0;
  for (uint64_t seed = 100; seed < 106; ++seed) {
    Rng rng(seed);
    const OccupancyGrid grid = RandomGrid(rng, 31, 23, 0.3, 0.15);
    for (bool unknown_passable : {true, false}) {
      PathOptions options;
      options.unknown_passable = unknown_passable;
      for (int q = 0; q < 10; ++q) {
        const int a = RandomCellOfState(rng, grid, Cell::kFree);
        const int b = RandomCellOfState(rng, grid, Cell::kFree);
        planner.DistanceField(grid, {}, grid.geometry().CellCenter(a), options, &from_a);
        planner.DistanceField(grid, {}, grid.geometry().CellCenter(b), options, &from_b);
        if (std::isinf(from_a[b])) {
          EXPECT_TRUE(std::isinf(from_b[a]));
        } else {
          ++finite_pairs;
          EXPECT_NEAR(from_a[b], from_b[a], 1e-4);
        }
      }
    }
  }
  EXPECT_GT(finite_pairs, 30);
}

TEST(PathPlannerTest, DistanceFieldExactValuesAndUnreachable) {
  OccupancyGrid grid(Geometry(5, 5, 1.0, {0.0, 0.0}), Cell::kFree);
  grid.Set(grid.geometry().Index(2, 2), Cell::kOccupied);
  PathPlanner planner;
  std::vector<float> dist;
  planner.DistanceField(grid, {}, {0.5, 0.5}, PathOptions{}, &dist);
  EXPECT_FLOAT_EQ(dist[grid.geometry().Index(4, 0)], 4.0f);
  EXPECT_FLOAT_EQ(dist[grid.geometry().Index(1, 1)], static_cast<float>(kSqrt2));
  // Octile distance is achievable below the obstacle: (0,0) (1,0) (2,0) (3,1) (4,2).
  EXPECT_FLOAT_EQ(dist[grid.geometry().Index(4, 2)], static_cast<float>(2.0 * kSqrt2 + 2.0));
  EXPECT_EQ(dist[grid.geometry().Index(2, 2)], PathPlanner::kUnreachable);
}

TEST(PathPlannerTest, NoCornerCuttingPastAnOccupiedCell) {
  OccupancyGrid grid(Geometry(3, 3, 1.0, {0.0, 0.0}), Cell::kFree);
  grid.Set(grid.geometry().Index(1, 0), Cell::kOccupied);
  PathPlanner planner;
  std::vector<Eigen::Vector2d> path;
  ASSERT_TRUE(planner.Plan(grid, {}, {0.5, 0.5}, {1.5, 1.5}, PathOptions{}, &path));
  ASSERT_EQ(path.size(), 2u);
  EXPECT_EQ(path[0], Eigen::Vector2d(0.5, 1.5));
  EXPECT_EQ(path[1], Eigen::Vector2d(1.5, 1.5));
  // Without the obstacle the single diagonal step is taken.
  grid.Set(grid.geometry().Index(1, 0), Cell::kFree);
  ASSERT_TRUE(planner.Plan(grid, {}, {0.5, 0.5}, {1.5, 1.5}, PathOptions{}, &path));
  ASSERT_EQ(path.size(), 1u);
  EXPECT_EQ(path[0], Eigen::Vector2d(1.5, 1.5));
}

TEST(PathPlannerTest, StartCellIsAlwaysAllowed) {
  OccupancyGrid grid(Geometry(6, 3, 0.5, {0.0, 0.0}), Cell::kFree);
  const int start = grid.geometry().Index(0, 1);
  grid.Set(start, Cell::kOccupied);
  std::vector<uint8_t> inflated(static_cast<size_t>(grid.size()), 0);
  inflated[start] = 1;
  PathPlanner planner;
  std::vector<Eigen::Vector2d> path;
  ASSERT_TRUE(planner.Plan(grid, inflated, grid.geometry().CellCenter(start), {2.75, 0.75}, PathOptions{}, &path));
  EXPECT_EQ(path.size(), 5u);
  // Also from an unknown start when unknown is not passable.
  grid.Set(start, Cell::kUnknown);
  PathOptions known_only;
  known_only.unknown_passable = false;
  EXPECT_TRUE(planner.Plan(grid, inflated, grid.geometry().CellCenter(start), {2.75, 0.75}, known_only, &path));
}

TEST(PathPlannerTest, StartCellEqualsGoalCellGivesEmptyPath) {
  OccupancyGrid grid(Geometry(4, 4, 0.5, {0.0, 0.0}), Cell::kFree);
  PathPlanner planner;
  std::vector<Eigen::Vector2d> path = {{9.0, 9.0}};
  EXPECT_TRUE(planner.Plan(grid, {}, {0.6, 0.6}, {0.9, 0.9}, PathOptions{}, &path));
  EXPECT_TRUE(path.empty());
}

TEST(PathPlannerTest, GoalOutOfBoundsOccupiedOrUnreachableFails) {
  OccupancyGrid grid(Geometry(9, 9, 1.0, {0.0, 0.0}), Cell::kFree);
  // A closed ring of walls around cell (6, 6).
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      if (dx != 0 || dy != 0) grid.Set(grid.geometry().Index(6 + dx, 6 + dy), Cell::kOccupied);
  PathPlanner planner;
  std::vector<Eigen::Vector2d> path = {{9.0, 9.0}};
  const Eigen::Vector2d start(0.5, 0.5);
  EXPECT_FALSE(planner.Plan(grid, {}, start, {-0.1, 3.0}, PathOptions{}, &path));
  EXPECT_TRUE(path.empty());
  EXPECT_FALSE(planner.Plan(grid, {}, start, {9.0, 3.0}, PathOptions{}, &path));
  EXPECT_FALSE(planner.Plan(grid, {}, start, {std::nan(""), 3.0}, PathOptions{}, &path));
  EXPECT_FALSE(planner.Plan(grid, {}, start, {5.5, 6.5}, PathOptions{}, &path));  // occupied
  EXPECT_FALSE(planner.Plan(grid, {}, start, {6.5, 6.5}, PathOptions{}, &path));  // enclosed
  EXPECT_TRUE(path.empty());
  EXPECT_TRUE(planner.Plan(grid, {}, start, {8.5, 8.5}, PathOptions{}, &path));
  EXPECT_FALSE(path.empty());
}

TEST(PathPlannerTest, UnknownPassableControlsUnknownCells) {
  // A free band on rows 0 and 6, unknown between them, except the goal row.
  OccupancyGrid grid(Geometry(12, 7, 0.5, {0.0, 0.0}), Cell::kUnknown);
  for (int ix = 0; ix < 12; ++ix) {
    grid.Set(grid.geometry().Index(ix, 0), Cell::kFree);
    grid.Set(grid.geometry().Index(ix, 6), Cell::kFree);
  }
  for (int iy = 0; iy < 7; ++iy) grid.Set(grid.geometry().Index(11, iy), Cell::kFree);
  grid.Set(grid.geometry().Index(0, 3), Cell::kFree);
  const Eigen::Vector2d start = grid.geometry().CellCenter(0, 3);
  const Eigen::Vector2d goal = grid.geometry().CellCenter(11, 3);
  PathPlanner planner;
  std::vector<Eigen::Vector2d> path;
  PathOptions optimistic;
  ASSERT_TRUE(planner.Plan(grid, {}, start, goal, optimistic, &path));
  EXPECT_EQ(path.size(), 11u);  // straight through the unknown
  PathOptions known_only;
  known_only.unknown_passable = false;
  // Start (0, 3) is walled by unknown above and below: no known route.
  EXPECT_FALSE(planner.Plan(grid, {}, start, goal, known_only, &path));
  for (int iy = 1; iy < 6; ++iy) grid.Set(grid.geometry().Index(0, iy), Cell::kFree);
  ASSERT_TRUE(planner.Plan(grid, {}, start, goal, known_only, &path));
  for (const Eigen::Vector2d& p : path) EXPECT_NE(grid.at(CellOf(grid, p)), Cell::kUnknown);
  EXPECT_GT(path.size(), 11u);
  // An unknown goal is unreachable through known space only.
  EXPECT_FALSE(planner.Plan(grid, {}, start, grid.geometry().CellCenter(5, 3), known_only, &path));
}

TEST(PathPlannerTest, InflationPenaltyMakesPathsDetourWhenAFreeDetourExists) {
  OccupancyGrid grid(Geometry(20, 11, 0.5, {0.0, 0.0}), Cell::kFree);
  std::vector<uint8_t> inflated(static_cast<size_t>(grid.size()), 0);
  for (int iy = 3; iy <= 7; ++iy)
    for (int ix = 5; ix <= 14; ++ix) inflated[grid.geometry().Index(ix, iy)] = 1;
  const Eigen::Vector2d start = grid.geometry().CellCenter(0, 5);
  const Eigen::Vector2d goal = grid.geometry().CellCenter(19, 5);
  const int s = grid.geometry().Index(0, 5), t = grid.geometry().Index(19, 5);
  PathPlanner planner;
  std::vector<Eigen::Vector2d> path;
  PathOptions no_penalty;
  no_penalty.inflation_penalty = 0.0;
  ASSERT_TRUE(planner.Plan(grid, inflated, start, goal, no_penalty, &path));
  EXPECT_NEAR(CheckPath(grid, inflated, s, t, path, no_penalty).cost, 19 * 0.5, 1e-9);
  PathOptions penalty;
  penalty.inflation_penalty = 4.0;
  ASSERT_TRUE(planner.Plan(grid, inflated, start, goal, penalty, &path));
  for (const Eigen::Vector2d& p : path) EXPECT_EQ(inflated[CellOf(grid, p)], 0);
  // When the band spans the whole map there is no free detour: go through it.
  for (int iy = 0; iy < 11; ++iy) inflated[grid.geometry().Index(10, iy)] = 1;
  for (int iy = 0; iy < 11; ++iy) grid.Set(grid.geometry().Index(9, iy), iy == 5 ? Cell::kFree : Cell::kOccupied);
  ASSERT_TRUE(planner.Plan(grid, inflated, start, goal, penalty, &path));
  const PathCheck check = CheckPath(grid, inflated, s, t, path, penalty);
  EXPECT_TRUE(check.valid) << check.why;
}

TEST(PathPlannerTest, DeterministicAndBuffersReusedAcrossGeometries) {
  Rng rng(7);
  const OccupancyGrid big = RandomGrid(rng, 60, 45, 0.2, 0.1);
  const OccupancyGrid small = RandomGrid(rng, 10, 8, 0.2, 0.1);
  const std::vector<uint8_t> inflated = InflateObstacles(big, 0.5);
  const Eigen::Vector2d start = big.geometry().CellCenter(RandomCellOfState(rng, big, Cell::kFree));
  const Eigen::Vector2d goal = big.geometry().CellCenter(RandomCellOfState(rng, big, Cell::kFree));
  PathPlanner fresh;
  std::vector<Eigen::Vector2d> first, again, reused;
  const bool ok = fresh.Plan(big, inflated, start, goal, PathOptions{}, &first);
  ASSERT_TRUE(ok);
  ASSERT_FALSE(first.empty());
  EXPECT_TRUE(fresh.Plan(big, inflated, start, goal, PathOptions{}, &again));
  EXPECT_EQ(first, again);

  PathPlanner busy;
  std::vector<float> dist;
  std::vector<Eigen::Vector2d> scratch;
  busy.DistanceField(small, {}, small.geometry().CellCenter(0), PathOptions{}, &dist);
  for (int i = 0; i < 50; ++i)
    busy.Plan(big, inflated, big.geometry().CellCenter(RandomCellOfState(rng, big, Cell::kFree)), goal,
              PathOptions{}, &scratch);
  busy.DistanceField(small, {}, small.geometry().CellCenter(3), PathOptions{}, &dist);
  EXPECT_TRUE(busy.Plan(big, inflated, start, goal, PathOptions{}, &reused));
  EXPECT_EQ(first, reused);
}

TEST(PathPlannerTest, InvalidInputThrows) {
  OccupancyGrid grid(Geometry(4, 4, 0.5, {0.0, 0.0}), Cell::kFree);
  PathPlanner planner;
  std::vector<Eigen::Vector2d> path;
  std::vector<float> dist;
  EXPECT_THROW(planner.Plan(grid, {}, {-1.0, 0.5}, {0.5, 0.5}, PathOptions{}, &path), std::invalid_argument);
  EXPECT_THROW(planner.DistanceField(grid, {}, {5.0, 0.5}, PathOptions{}, &dist), std::invalid_argument);
  EXPECT_THROW(planner.Plan(grid, std::vector<uint8_t>(3, 0), {0.2, 0.2}, {1.5, 1.5}, PathOptions{}, &path),
               std::invalid_argument);
  PathOptions bad;
  bad.inflation_penalty = -1.0;
  EXPECT_THROW(planner.Plan(grid, {}, {0.2, 0.2}, {1.5, 1.5}, bad, &path), std::invalid_argument);
  EXPECT_THROW(planner.Plan(grid, {}, {0.2, 0.2}, {1.5, 1.5}, PathOptions{}, nullptr), std::invalid_argument);
}

TEST(PathPlannerTest, BoundedFieldAndItsPathsMatchTheFullField) {
  Rng rng(11);
  const OccupancyGrid grid = RandomGrid(rng, 40, 30, 0.15, 0.0);
  const Eigen::Vector2d start = grid.geometry().CellCenter(grid.geometry().Index(20, 15));
  PathPlanner full, bounded;
  PathOptions options;
  std::vector<float> d_full, d_bounded;
  full.DistanceField(grid, {}, start, options, &d_full);
  options.max_cost_m = 5.0;
  bounded.DistanceField(grid, {}, start, options, &d_bounded);
  int within = 0;
  for (int i = 0; i < grid.size(); ++i) {
    if (d_full[i] <= 5.0f) {
      ++within;
      EXPECT_FLOAT_EQ(d_bounded[i], d_full[i]) << "cell " << i;
      std::vector<Eigen::Vector2d> path;
      ASSERT_TRUE(bounded.PathInField(grid.geometry(), grid.geometry().CellCenter(i), &path) || d_full[i] == 0.0f);
      if (!path.empty()) {
        EXPECT_LT((path.back() - grid.geometry().CellCenter(i)).norm(), 1e-9);
      }
    } else {
      EXPECT_EQ(d_bounded[i], PathPlanner::kUnreachable) << "cell " << i;
    }
  }
  EXPECT_GT(within, 10);
  std::vector<Eigen::Vector2d> path;
  std::vector<Eigen::Vector2d> plan;
  bounded.Plan(grid, {}, start, start + Eigen::Vector2d(1.0, 0.0), PathOptions{}, &plan);  // found or not
  EXPECT_FALSE(bounded.PathInField(grid.geometry(), start + Eigen::Vector2d(1.0, 0.0), &path))
      << "a Plan() in between invalidates the field";
  options.max_cost_m = 0.0;
  EXPECT_THROW(bounded.DistanceField(grid, {}, start, options, &d_bounded), std::invalid_argument);
}

// Without paths (keep_paths = false) the field is the same bit for bit, with and
// without inflation, unknown passable or not; PathInField then has nothing to trace.
TEST(PathPlannerTest, FieldWithoutPathsHasTheSameDistances) {
  Rng rng(23);
  PathPlanner without;  // reused: its padded grid and queues carry over between fields
  for (int trial = 0; trial < 12; ++trial) {
    const OccupancyGrid grid = RandomGrid(rng, 50, 40, trial < 8 ? 0.2 : 0.02, 0.3);
    std::vector<uint8_t> inflated(static_cast<size_t>(grid.size()), 0);
    if (trial % 2 == 1)
      for (auto& v : inflated) v = rng.Uniform() < 0.2 ? 1 : 0;
    const Eigen::Vector2d start = grid.geometry().CellCenter(static_cast<int>(rng.UniformInt(grid.size())));
    PathOptions options;
    options.unknown_passable = trial % 4 < 2;
    if (trial == 11) options.max_cost_m = 6.0;
    PathPlanner with;
    std::vector<float> d_with, d_without;
    with.DistanceField(grid, inflated, start, options, &d_with);
    options.keep_paths = false;
    without.DistanceField(grid, inflated, start, options, &d_without);
    ASSERT_EQ(d_with.size(), d_without.size());
    int reached = 0;
    for (size_t i = 0; i < d_with.size(); ++i) {
      ASSERT_EQ(d_with[i], d_without[i]) << "trial " << trial << " cell " << i;  // bit for bit (both may be inf)
      reached += std::isfinite(d_with[i]) ? 1 : 0;
    }
    EXPECT_GT(reached, 1);
    std::vector<Eigen::Vector2d> path;
    EXPECT_FALSE(without.PathInField(grid.geometry(), start + Eigen::Vector2d(1.0, 0.0), &path));
  }
}

// A plain Dijkstra with parents, written from the contract alone (path_planner.h): a heap
// of (cost, cell), a parent replaced only by a strictly cheaper step, so of equal-cost
// predecessors the first popped, the one of lowest (cost, index), keeps the cell.
struct ReferenceField {
  std::vector<double> cost;
  std::vector<int> parent;
};

ReferenceField ReferenceDijkstra(const OccupancyGrid& grid, const std::vector<uint8_t>& inflated, int start,
                                 const PathOptions& options) {
  const GridGeometry& g = grid.geometry();
  const double inf = std::numeric_limits<double>::infinity();
  ReferenceField f{std::vector<double>(static_cast<size_t>(grid.size()), inf),
                   std::vector<int>(static_cast<size_t>(grid.size()), -1)};
  const auto enterable = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= g.width || y >= g.height) return false;
    const Cell c = grid.at(g.Index(x, y));
    return c == Cell::kFree || (options.unknown_passable && c == Cell::kUnknown);
  };
  const double factor = 1.0 + options.inflation_penalty;
  std::priority_queue<std::pair<double, int>, std::vector<std::pair<double, int>>, std::greater<>> heap;
  std::vector<bool> done(static_cast<size_t>(grid.size()), false);
  f.cost[static_cast<size_t>(start)] = 0.0;
  heap.push({0.0, start});
  while (!heap.empty()) {
    const auto [gu, u] = heap.top();
    heap.pop();
    if (done[static_cast<size_t>(u)] || gu != f.cost[static_cast<size_t>(u)]) continue;
    done[static_cast<size_t>(u)] = true;
    if (gu > options.max_cost_m) break;
    const int ux = u % g.width, uy = u / g.width;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        if (!enterable(ux + dx, uy + dy)) continue;
        const bool diagonal = dx != 0 && dy != 0;
        if (diagonal && !(enterable(ux + dx, uy) && enterable(ux, uy + dy))) continue;  // no corner cutting
        const int v = g.Index(ux + dx, uy + dy);
        const bool band = !inflated.empty() && inflated[static_cast<size_t>(v)] != 0;
        const double step = diagonal ? kSqrt2 * g.resolution : g.resolution;
        const double ng = gu + (band ? step * factor : step);
        if (ng < f.cost[static_cast<size_t>(v)]) {
          f.cost[static_cast<size_t>(v)] = ng;
          f.parent[static_cast<size_t>(v)] = u;
          heap.push({ng, v});
        }
      }
    }
  }
  return f;
}

// DistanceField() with paths against the reference: every distance bit for bit and, for
// every cell within reach, PathInField() is the reference's parent chain cell by cell (its
// ties included: uniform free space and 0 inflation penalty make many).
TEST(PathPlannerTest, PathInFieldIsTheReferenceDijkstrasParentChain) {
  Rng rng(41);
  PathPlanner planner;  // reused across geometries
  int traced = 0, tied = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const OccupancyGrid grid = RandomGrid(rng, 20 + 3 * (trial % 5), 17 + trial % 7, trial < 16 ? 0.2 : 0.03, 0.15);
    std::vector<uint8_t> inflated;
    if (trial % 3 == 1) inflated = InflateObstacles(grid, 0.5);
    if (trial % 3 == 2) {
      inflated.assign(static_cast<size_t>(grid.size()), 0);
      for (auto& v : inflated) v = rng.Uniform() < 0.3 ? 1 : 0;
    }
    PathOptions options;
    options.unknown_passable = trial % 2 == 0;
    options.inflation_penalty = trial % 4 == 3 ? 0.0 : 4.0;
    if (trial % 5 == 4 || trial % 7 == 3) options.max_cost_m = trial % 2 == 0 ? 5.0 : 2.2;
    // Any start: free, unknown or occupied (the search always leaves it).
    const int s = static_cast<int>(rng.UniformInt(static_cast<uint64_t>(grid.size())));
    const ReferenceField ref = ReferenceDijkstra(grid, inflated, s, options);
    std::vector<float> dist;
    if (options.max_cost_m < std::numeric_limits<double>::infinity()) {
      // A bounded search rewrites only its neighbourhood: leave a whole field from elsewhere
      // in the arrays first (in this planner's and in the thread's scratch).
      PathOptions whole = options;
      whole.max_cost_m = std::numeric_limits<double>::infinity();
      const Eigen::Vector2d elsewhere = grid.geometry().CellCenter(RandomCellOfState(rng, grid, Cell::kFree));
      planner.DistanceField(grid, inflated, elsewhere, whole, &dist);
      whole.keep_paths = false;
      planner.DistanceField(grid, inflated, elsewhere, whole, &dist);
      PathOptions no_paths = options;
      no_paths.keep_paths = false;
      planner.DistanceField(grid, inflated, grid.geometry().CellCenter(s), no_paths, &dist);
      for (int t = 0; t < grid.size(); ++t) {
        const double c = ref.cost[static_cast<size_t>(t)];
        ASSERT_EQ(dist[static_cast<size_t>(t)], c <= options.max_cost_m ? static_cast<float>(c) : PathPlanner::kUnreachable)
            << "trial " << trial << " cell " << t << " (without paths)";
      }
      whole.keep_paths = true;
      planner.DistanceField(grid, inflated, elsewhere, whole, &dist);
    }
    planner.DistanceField(grid, inflated, grid.geometry().CellCenter(s), options, &dist);
    std::vector<Eigen::Vector2d> path;
    for (int t = 0; t < grid.size(); ++t) {
      const double c = ref.cost[static_cast<size_t>(t)];
      const bool within = c < std::numeric_limits<double>::infinity() && c <= options.max_cost_m;
      ASSERT_EQ(dist[static_cast<size_t>(t)], within ? static_cast<float>(c) : PathPlanner::kUnreachable)
          << "trial " << trial << " cell " << t;
      const bool ok = planner.PathInField(grid.geometry(), grid.geometry().CellCenter(t), &path);
      ASSERT_EQ(ok, within) << "trial " << trial << " cell " << t;
      if (!ok) continue;
      std::vector<Eigen::Vector2d> expected;
      for (int v = t; v != s; v = ref.parent[static_cast<size_t>(v)]) expected.push_back(grid.geometry().CellCenter(v));
      std::reverse(expected.begin(), expected.end());
      ASSERT_EQ(path, expected) << "trial " << trial << " cell " << t;
      ++traced;
    }
    // Count the cells with two predecessors at exactly their cost (a tie the rule decides),
    // so that the tie rule is known to be exercised.
    const GridGeometry& g = grid.geometry();
    const auto enterable = [&](int x, int y) {
      if (x < 0 || y < 0 || x >= g.width || y >= g.height) return false;
      const Cell c = grid.at(g.Index(x, y));
      return c == Cell::kFree || (options.unknown_passable && c == Cell::kUnknown);
    };
    for (int v = 0; v < grid.size(); ++v) {
      const double cv = ref.cost[static_cast<size_t>(v)];
      if (v == s || !(cv < std::numeric_limits<double>::infinity() && cv <= options.max_cost_m)) continue;
      const int vx = v % g.width, vy = v / g.width;
      const bool band = !inflated.empty() && inflated[static_cast<size_t>(v)] != 0;
      int at_cost = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int ux = vx - dx, uy = vy - dy;  // the step u -> v is (dx, dy)
          if ((dx == 0 && dy == 0) || ux < 0 || uy < 0 || ux >= g.width || uy >= g.height) continue;
          const bool diagonal = dx != 0 && dy != 0;
          if (diagonal && !(enterable(ux + dx, uy) && enterable(ux, uy + dy))) continue;
          const double step = diagonal ? kSqrt2 * g.resolution : g.resolution;
          at_cost += ref.cost[static_cast<size_t>(g.Index(ux, uy))] +
                             (band ? step * (1.0 + options.inflation_penalty) : step) == cv ? 1 : 0;
        }
      }
      tied += at_cost > 1 ? 1 : 0;
    }
  }
  EXPECT_GT(traced, 3000);
  EXPECT_GT(tied, 200);
}

TEST(PathPlannerTest, SettleInOrderReportsTheFieldInOrderAndStopsExactly) {
  PathPlanner settler, field;
  std::vector<float> dist;
  int stopped_runs = 0;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    Rng rng(100 + seed);
    const OccupancyGrid grid = RandomGrid(rng, 33 + static_cast<int>(seed), 27, 0.22, 0.15);
    const std::vector<uint8_t> inflated = InflateObstacles(grid, 0.5);
    for (bool unknown_passable : {true, false}) {
      for (double max_cost : {std::numeric_limits<double>::infinity(), 4.0}) {
        PathOptions options;
        options.unknown_passable = unknown_passable;
        options.max_cost_m = max_cost;
        const Eigen::Vector2d start = grid.geometry().CellCenter(RandomCellOfState(rng, grid, Cell::kFree));
        field.DistanceField(grid, inflated, start, options, &dist);
        // The whole order: every finite cell once, exact values, nondecreasing.
        std::vector<int32_t> order;
        std::vector<double> costs;
        std::vector<int> seen(static_cast<size_t>(grid.size()), 0);
        const bool stopped = settler.SettleInOrder(grid, inflated, start, options, [&](int32_t c, double cost) {
          order.push_back(c);
          costs.push_back(cost);
          ++seen[static_cast<size_t>(c)];
          return false;
        });
        EXPECT_FALSE(stopped);
        for (int i = 0; i < grid.size(); ++i) {
          const bool finite = std::isfinite(dist[static_cast<size_t>(i)]);
          ASSERT_EQ(seen[static_cast<size_t>(i)], finite ? 1 : 0) << "cell " << i;
        }
        for (size_t k = 0; k < order.size(); ++k) {
          ASSERT_EQ(static_cast<float>(costs[k]), dist[static_cast<size_t>(order[k])]) << "cell " << order[k];
          ASSERT_LE(costs[k], max_cost);
          if (k > 0) {
            ASSERT_LE(costs[k - 1], costs[k]);
          }
        }
        // Stopping anywhere: the same prefix with the same values.
        if (order.size() < 3) continue;
        const size_t stop_at = static_cast<size_t>(rng.UniformInt(order.size()));
        size_t k = 0;
        const bool stopped_early = settler.SettleInOrder(grid, inflated, start, options, [&](int32_t c, double cost) {
          EXPECT_EQ(c, order[k]);
          EXPECT_EQ(cost, costs[k]);
          return k++ == stop_at;
        });
        EXPECT_TRUE(stopped_early);
        EXPECT_EQ(k, stop_at + 1);
        ++stopped_runs;
        std::vector<Eigen::Vector2d> path;
        EXPECT_FALSE(settler.PathInField(grid.geometry(), grid.geometry().CellCenter(order[0]), &path))
            << "SettleInOrder leaves no field";
      }
    }
  }
  EXPECT_GT(stopped_runs, 20);
  Rng small_rng(3);
  const OccupancyGrid grid = RandomGrid(small_rng, 8, 8, 0.0, 0.0);
  EXPECT_THROW(settler.SettleInOrder(grid, {}, {-100.0, 0.0}, PathOptions{}, [](int32_t, double) { return false; }),
               std::invalid_argument);
  EXPECT_THROW(settler.SettleInOrder(grid, {}, grid.geometry().CellCenter(0), PathOptions{}, PathPlanner::SettleFn{}),
               std::invalid_argument);
  // A callback may not start another search on the thread (they share its scratch);
  // the thread's searches work again afterwards.
  PathPlanner inner;
  EXPECT_THROW(settler.SettleInOrder(grid, {}, grid.geometry().CellCenter(0), PathOptions{},
                                     [&](int32_t, double) {
                                       inner.SettleInOrder(grid, {}, grid.geometry().CellCenter(1), PathOptions{},
                                                           [](int32_t, double) { return false; });
                                       return false;
                                     }),
               std::logic_error);
  int reported = 0;
  settler.SettleInOrder(grid, {}, grid.geometry().CellCenter(0), PathOptions{}, [&](int32_t, double) {
    ++reported;
    return false;
  });
  EXPECT_EQ(reported, grid.size());
}

}  // namespace
}  // namespace dexplore
