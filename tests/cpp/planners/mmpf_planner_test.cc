#include "dexplore/planners/mmpf_planner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "dexplore/navigation/frontiers.h"
#include "dexplore/planners/planner_factory.h"
#include "testing/grids.h"
#include "testing/planner_inputs.h"

namespace dexplore {
namespace {

using fixtures::FromAscii;

// The same metric world sampled at cell centres.
OccupancyGrid FromMetric(double width_m, double height_m, double res,
                         const std::function<Cell(double, double)>& cell) {
  GridGeometry g;
  g.width = static_cast<int>(std::lround(width_m / res));
  g.height = static_cast<int>(std::lround(height_m / res));
  g.resolution = res;
  OccupancyGrid grid(g);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const Eigen::Vector2d c = g.CellCenter(x, y);
      grid.Set(g.Index(x, y), cell(c.x(), c.y()));
    }
  return grid;
}

// 14 x 8 m room: walls 0.5 m thick, a block at x in [5, 6], y < 4 m, unknown
// beyond x = 10 m.
Cell RoomWithBlock(double x, double y) {
  if (x < 0.5 || x > 13.5 || y < 0.5 || y > 7.5) return Cell::kOccupied;
  if (x > 5.0 && x < 6.0 && y < 4.0) return Cell::kOccupied;
  return x > 10.0 ? Cell::kUnknown : Cell::kFree;
}

int CellAt(const OccupancyGrid& grid, const Eigen::Vector2d& p) {
  const Eigen::Vector2i c = grid.geometry().WorldToCell(p);
  return grid.geometry().Index(c.x(), c.y());
}

struct Fixture : fixtures::PlannerInputs {
  Fixture() : PlannerInputs(/*seed=*/7) {}
};

MmpfField FieldFor(const OccupancyGrid& belief, const MmpfParams& params, std::vector<Eigen::Vector2d> teammates = {},
                   std::vector<Eigen::Vector2d> recent = {}) {
  MmpfField field(params);
  field.Reset(belief, ClusterFrontierTargets(belief, FindFrontierCells(belief), params.cluster_radius_m),
              std::move(teammates), std::move(recent));
  return field;
}

TEST(WaveFront, DistancesOnASmallMaze) {
  const OccupancyGrid maze = FromAscii({"#######",
                                        "#..#..#",
                                        "#.##.##",
                                        "#.....#",
                                        "#?#####"},
                                       1.0);
  const GridGeometry& g = maze.geometry();
  WaveFront wave;
  std::vector<int32_t> steps;
  wave.Compute(maze, {g.Index(1, 3)}, false, &steps);
  const auto at = [&](int x, int y) { return steps[static_cast<size_t>(g.Index(x, y))]; };
  EXPECT_EQ(at(1, 3), 0);
  EXPECT_EQ(at(2, 3), 1);
  EXPECT_EQ(at(1, 2), 1);
  EXPECT_EQ(at(1, 1), 2);
  EXPECT_EQ(at(3, 1), 4);
  EXPECT_EQ(at(5, 1), 6);
  EXPECT_EQ(at(4, 2), 6);
  EXPECT_EQ(at(4, 3), 7);
  EXPECT_EQ(at(5, 3), 8);
  EXPECT_EQ(at(3, 3), WaveFront::kUnreached) << "occupied";
  EXPECT_EQ(at(1, 0), WaveFront::kUnreached) << "unknown is not entered";

  wave.Compute(maze, {g.Index(1, 3)}, true, &steps);
  EXPECT_EQ(at(2, 1), 2);
  EXPECT_EQ(at(4, 2), 4);
  EXPECT_EQ(at(5, 3), 5);

  // Several sources: distance to the nearest.
  wave.Compute(maze, {g.Index(1, 3), g.Index(5, 3)}, false, &steps);
  EXPECT_EQ(at(4, 3), 1);
  EXPECT_EQ(at(3, 1), 4);
  EXPECT_EQ(at(4, 1), 3);
  EXPECT_THROW(wave.Compute(maze, {-1}, false, &steps), std::invalid_argument);
}

TEST(OpenFrontierCells, DropsCellsThatTouchUnknownOnlyThroughACorner) {
  // The inside of a thicket stays unknown: the free cells diagonal to it are
  // frontier cells that no visit resolves. The open unknown on the right is kept.
  const OccupancyGrid grid = FromAscii({"#########",
                                        "#.......?",
                                        "#..##...?",
                                        "#.#?#...?",
                                        "#..##...?",
                                        "#########"},
                                       1.0);
  const GridGeometry& g = grid.geometry();
  const std::vector<int> frontier = FindFrontierCells(grid);
  ASSERT_TRUE(std::binary_search(frontier.begin(), frontier.end(), g.Index(2, 3))) << "diagonal to the inside";
  const std::vector<int> open = OpenFrontierCells(grid, frontier);
  EXPECT_FALSE(std::binary_search(open.begin(), open.end(), g.Index(2, 3)));
  EXPECT_FALSE(std::binary_search(open.begin(), open.end(), g.Index(2, 1)));
  for (int y = 1; y <= 4; ++y) EXPECT_TRUE(std::binary_search(open.begin(), open.end(), g.Index(7, y))) << y;
  EXPECT_EQ(open.size(), 4u);
}

TEST(ClusterFrontierTargets, RadiusInMetresAndGainInMetresOfFrontier) {
  const OccupancyGrid grid = FromAscii({"#########",
                                        "#......??",
                                        "#......??",
                                        "#......??",
                                        "#########"},
                                       0.5);
  const std::vector<int> frontier = FindFrontierCells(grid);
  ASSERT_EQ(frontier.size(), 3u);
  const std::vector<MmpfTarget> singles = ClusterFrontierTargets(grid, frontier, 0.15);
  ASSERT_EQ(singles.size(), 3u);
  for (const MmpfTarget& t : singles) EXPECT_DOUBLE_EQ(t.gain_m, 0.5);
  const std::vector<MmpfTarget> merged = ClusterFrontierTargets(grid, frontier, 1.0);
  ASSERT_EQ(merged.size(), 1u);
  EXPECT_EQ(merged[0].size, 3);
  EXPECT_DOUBLE_EQ(merged[0].gain_m, 1.5);
  EXPECT_EQ(merged[0].cell, frontier[1]) << "the middle cell represents the cluster";
}

TEST(MmpfField, PotentialFollowsTheFormula) {
  // One frontier cell at the end of a corridor.
  const OccupancyGrid grid = FromAscii({"#######",
                                        "#.....?",
                                        "#######"},
                                       0.5);
  MmpfParams params;
  const GridGeometry& g = grid.geometry();
  MmpfField field = FieldFor(grid, params, {{1.25, 0.75}}, {{0.75, 0.75}});
  ASSERT_EQ(field.targets().size(), 1u);
  const int cell = g.Index(2, 1);  // 1.5 m = 3 steps from the target (5, 1)
  EXPECT_DOUBLE_EQ(field.Attraction(cell), -1.0 * 0.5 / 1.5);
  EXPECT_DOUBLE_EQ(field.Repulsion(cell), 2.5);                 // teammate on the cell centre
  EXPECT_DOUBLE_EQ(field.RevisitPenalty(cell), 0.5 * 0.5);      // 0.5 m from the recent position
  EXPECT_DOUBLE_EQ(field.Potential(cell), -0.5 / 1.5 + 2.5 + 0.25);
  EXPECT_DOUBLE_EQ(field.Attraction(g.Index(5, 1)), -0.5 / params.min_distance_m) << "d is clamped";
  EXPECT_TRUE(std::isinf(field.Potential(g.Index(0, 1)))) << "walls are never descended into";
}

TEST(MmpfField, GradientStepMovesDownhill) {
  const OccupancyGrid grid = FromMetric(14.0, 8.0, 0.5, RoomWithBlock);
  MmpfField field = FieldFor(grid, MmpfParams{});
  int cell = CellAt(grid, {2.2, 5.3});
  const int first = field.LowestNeighbour(cell);
  ASSERT_NE(first, cell);
  EXPECT_EQ(first, cell + 1) << "east, towards the frontier";
  for (int step = 0; step < 12; ++step) {
    const int next = field.LowestNeighbour(cell);
    if (next == cell) break;
    EXPECT_LT(field.Potential(next), field.Potential(cell));
    const int dx = std::abs(next % grid.width() - cell % grid.width());
    const int dy = std::abs(next / grid.width() - cell / grid.width());
    EXPECT_EQ(dx + dy, 1) << "4-neighbour steps";
    cell = next;
  }
  EXPECT_GT(grid.geometry().CellCenter(cell).x(), 7.0);
}

TEST(MmpfField, TeammateRepulsionShiftsTheGoal) {
  const OccupancyGrid grid = FromMetric(14.0, 8.0, 0.5, RoomWithBlock);
  const int start = CellAt(grid, {7.2, 4.1});
  MmpfField alone = FieldFor(grid, MmpfParams{});
  const Eigen::Vector2d end_alone = grid.geometry().CellCenter(alone.Descend(start, 3));
  const Eigen::Vector2d teammate(8.0, 5.5);
  MmpfField shared = FieldFor(grid, MmpfParams{}, {teammate});
  const Eigen::Vector2d end_shared = grid.geometry().CellCenter(shared.Descend(start, 3));
  EXPECT_GT((end_shared - end_alone).norm(), 0.9);
  EXPECT_GT((end_shared - teammate).norm(), (end_alone - teammate).norm());
}

TEST(MmpfPlanner, ResolutionIndependentGoals) {
  struct Case {
    Eigen::Vector2d robot;
    std::vector<Eigen::Vector2d> teammates;
  };
  const std::vector<Case> cases = {
      {{2.2, 2.3}, {}}, {{2.2, 5.3}, {}}, {{7.1, 2.1}, {}}, {{7.2, 4.1}, {{8.0, 5.5}}}, {{3.3, 6.1}, {{4.5, 5.5}}}};
  for (const Case& c : cases) {
    Eigen::Vector2d goals[2];
    int i = 0;
    for (const double res : {0.25, 0.5}) {
      Fixture f;
      f.belief = FromMetric(14.0, 8.0, res, RoomWithBlock);
      f.neighbors = c.teammates;
      MmpfPlanner planner(MmpfParams{}, f.robot);
      const Decision d = planner.Decide(f.Context(c.robot));
      ASSERT_TRUE(d.has_goal);
      goals[i++] = d.goal;
    }
    // Within one cell of the coarser (0.5 m) map.
    EXPECT_LE((goals[0] - goals[1]).norm(), 0.5)
        << "robot " << c.robot.transpose() << ": " << goals[0].transpose() << " vs " << goals[1].transpose();
  }
}

TEST(MmpfPlanner, DescendsTowardsTheFrontier) {
  Fixture f;
  f.belief = FromMetric(14.0, 8.0, 0.5, RoomWithBlock);
  MmpfPlanner planner(MmpfParams{}, f.robot);
  const Decision d = planner.Decide(f.Context({2.2, 5.3}));
  ASSERT_TRUE(d.has_goal);
  EXPECT_NEAR((d.goal - Eigen::Vector2d(2.2, 5.3)).lpNorm<1>(), 3.0, 0.6) << "3 m of 4-neighbour steps";
  EXPECT_GT(d.goal.x(), 4.0);
  EXPECT_EQ(planner.Diagnostics().at("mmpf_descents"), 1.0);
}

TEST(MmpfPlanner, LocalMinimumFallsBackToTheBestTarget) {
  // A long corridor, frontier far east, a teammate just east of the robot:
  // the repulsion pushes the descent west into a local minimum.
  Fixture f;
  f.belief = FromAscii({"##################################",
                        "#...............................??",
                        "#...............................??",
                        "#...............................??",
                        "##################################"},
                       0.5);
  f.neighbors = {{4.0, 1.25}};
  MmpfPlanner planner(MmpfParams{}, f.robot);
  const Decision d = planner.Decide(f.Context({3.25, 1.25}));
  ASSERT_TRUE(d.has_goal);
  EXPECT_EQ(planner.Diagnostics().at("mmpf_direct"), 1.0);
  EXPECT_NEAR(d.goal.x(), 15.75, 1e-9) << "a frontier cell";
  // Committed: the next decision keeps the target although the teammate stays.
  const Decision again = planner.Decide(f.Context({5.0, 1.25}, 1.0));
  EXPECT_EQ(again.goal, d.goal);
}

TEST(MmpfPlanner, OnlyAReportAboutTheLastGoalGivesUpTheTarget) {
  // The committed target of LocalMinimumFallsBackToTheBestTarget.
  Fixture f;
  f.belief = FromAscii({"##################################",
                        "#...............................??",
                        "#...............................??",
                        "#...............................??",
                        "##################################"},
                       0.5);
  f.neighbors = {{4.0, 1.25}};
  MmpfPlanner planner(MmpfParams{}, f.robot);
  const Decision d = planner.Decide(f.Context({3.25, 1.25}));
  ASSERT_TRUE(d.has_goal);
  ASSERT_EQ(planner.Diagnostics().at("mmpf_direct"), 1.0);
  planner.OnGoalUnreachable({8.0, 1.25});  // an earlier goal's late report
  const Decision again = planner.Decide(f.Context({5.0, 1.25}, 1.0));
  EXPECT_EQ(again.goal, d.goal) << "still committed";
  planner.OnGoalUnreachable(again.goal);
  const Decision other = planner.Decide(f.Context({5.0, 1.25}, 2.0));
  EXPECT_FALSE(other.has_goal && other.goal == d.goal) << "the target is given up";
}

TEST(MmpfField, RevisitPenaltyPushesAwayFromTheRecentPath) {
  // Two frontiers, west (nearer) and east; the robot came from the west.
  const OccupancyGrid grid = FromAscii({"?##########################?",
                                        "?..........................?",
                                        "?..........................?",
                                        "?##########################?"},
                                       0.5);
  const int start = CellAt(grid, {6.25, 1.0});
  MmpfField fresh = FieldFor(grid, MmpfParams{});
  EXPECT_LT(grid.geometry().CellCenter(fresh.Descend(start, 6)).x(), 6.0) << "the nearer frontier attracts";
  MmpfField returning = FieldFor(grid, MmpfParams{}, {}, {{5.0, 1.0}, {6.0, 1.0}});
  EXPECT_GT(grid.geometry().CellCenter(returning.Descend(start, 6)).x(), 6.5) << "away from the recent path";
}

TEST(MmpfPlanner, NoGoalWhenEverythingIsKnownAndDeterministic) {
  Fixture f;
  f.belief = FromMetric(14.0, 8.0, 0.5, [](double x, double y) {
    return RoomWithBlock(x, y) == Cell::kOccupied ? Cell::kOccupied : Cell::kFree;
  });
  MmpfPlanner planner(MmpfParams{}, f.robot);
  EXPECT_FALSE(planner.Decide(f.Context({2.2, 2.3})).has_goal);

  Fixture a, b;
  a.belief = b.belief = FromMetric(14.0, 8.0, 0.25, RoomWithBlock);
  a.neighbors = b.neighbors = {{4.0, 6.0}};
  MmpfPlanner pa(MmpfParams{}, a.robot), pb(MmpfParams{}, b.robot);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d p(2.2 + k, 2.3 + 0.5 * k);
    EXPECT_EQ(pa.Decide(a.Context(p, k)).goal, pb.Decide(b.Context(p, k)).goal);
  }
}

TEST(MmpfPlanner, FactoryAndValidation) {
  MethodParams params;
  RobotParams robot;
  EXPECT_EQ(MakePlanner("mmpf", params, robot, 0)->name(), "mmpf");
  EXPECT_DOUBLE_EQ(MakePlanner("mmpf", params, robot, 0)->replan_period_s(), 1.0);
  params.mmpf.descent_length_m = -1.0;
  EXPECT_THROW(MakePlanner("mmpf", params, robot, 0), std::invalid_argument);
}

}  // namespace
}  // namespace dexplore
