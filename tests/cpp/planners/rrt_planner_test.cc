#include "dexplore/planners/rrt_planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "dexplore/planners/planner_factory.h"
#include "dexplore/planners/rrt_tree.h"
#include "testing/grids.h"
#include "testing/planner_inputs.h"

namespace dexplore {
namespace {

using fixtures::FromAscii;

// A 20 x 20 m box at 0.5 m: border walls, free for x < 10 m, unknown beyond.
OccupancyGrid HalfKnownBox() {
  OccupancyGrid grid = fixtures::WalledBox(fixtures::Geometry(40, 40, 0.5), Cell::kUnknown);
  for (int y = 1; y < 39; ++y)
    for (int x = 1; x < 20; ++x) grid.Set(grid.geometry().Index(x, y), Cell::kFree);
  return grid;
}

bool NextToKnownFree(const OccupancyGrid& grid, const Eigen::Vector2d& p) {
  const GridGeometry& g = grid.geometry();
  const Eigen::Vector2i c = g.WorldToCell(p);
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      if (g.InBounds(c.x() + dx, c.y() + dy) && grid.at(c.x() + dx, c.y() + dy) == Cell::kFree) return true;
  return false;
}

struct Fixture : fixtures::PlannerInputs {
  Fixture() : PlannerInputs(/*seed=*/7) {}
};

TEST(CheckSegment, FreeBlockedUnknown) {
  const OccupancyGrid grid = FromAscii({"....#???", "........"}, 1.0);
  // Row y = 1 (top): free x 0..3, wall at x = 4, unknown beyond; row y = 0 free.
  Eigen::Vector2d hit;
  EXPECT_EQ(CheckSegment(grid, {0.5, 0.5}, {7.5, 0.5}), SegmentResult::kFree);
  EXPECT_EQ(CheckSegment(grid, {0.5, 1.5}, {6.5, 1.5}), SegmentResult::kBlocked);
  EXPECT_EQ(CheckSegment(grid, {7.5, 0.5}, {7.5, 1.5}, &hit), SegmentResult::kUnknown);
  EXPECT_EQ(grid.geometry().WorldToCell(hit), Eigen::Vector2i(7, 1));
  EXPECT_EQ(CheckSegment(grid, {0.5, 0.5}, {-1.0, 0.5}), SegmentResult::kBlocked) << "leaving the map is blocked";
}

TEST(CheckSegment, NeverSlipsBetweenTwoOccupiedCorners) {
  // The unknown cell (1, 1) touches the free cell (0, 0) only at a corner
  // between two occupied cells, like the inside of a thicket.
  const OccupancyGrid grid = FromAscii({"#?", ".#"}, 0.5);
  for (const double tilt : {0.0, 0.01, -0.01, 0.1, -0.1}) {
    const Eigen::Vector2d from(0.25, 0.25), to(0.75 + tilt, 0.75 - tilt);
    EXPECT_EQ(CheckSegment(grid, from, to), SegmentResult::kBlocked) << tilt;
  }
  // Through a corner beside a free cell: the unknown is reached.
  const OccupancyGrid open = FromAscii({".?", ".#"}, 0.5);
  Eigen::Vector2d hit;
  EXPECT_EQ(CheckSegment(open, {0.25, 0.25}, {0.75, 0.75}, &hit), SegmentResult::kBlocked) << "one side occupied";
  EXPECT_EQ(CheckSegment(open, {0.25, 0.25}, {0.6, 0.9}, &hit), SegmentResult::kUnknown);
  EXPECT_EQ(open.geometry().WorldToCell(hit), Eigen::Vector2i(1, 1));
  // The side met first is unknown, the other occupied: still blocked.
  const OccupancyGrid unknown_first = FromAscii({"#.", ".?"}, 0.5);
  EXPECT_EQ(CheckSegment(unknown_first, {0.25, 0.25}, {0.75, 0.75}), SegmentResult::kBlocked);
  const OccupancyGrid both_unknown = FromAscii({"?.", ".?"}, 0.5);
  EXPECT_EQ(CheckSegment(both_unknown, {0.25, 0.25}, {0.75, 0.75}, &hit), SegmentResult::kUnknown);
  EXPECT_NEAR((hit - Eigen::Vector2d(0.5, 0.5)).norm(), 0.0, 1e-5) << "the corner, nudged along the segment";
}

TEST(RrtTree, NearestMatchesBruteForce) {
  GridGeometry g;
  g.width = g.height = 60;
  g.resolution = 0.5;
  RrtTree tree(g, 2.0);
  Rng rng(3);
  tree.Reset({15.0, 15.0});
  const OccupancyGrid free_map(g, Cell::kFree);
  Eigen::Vector2d unused;
  for (int i = 0; i < 300; ++i) tree.Extend(free_map, 1.0, rng, &unused);
  ASSERT_GT(tree.size(), 200u);
  for (int q = 0; q < 200; ++q) {
    const Eigen::Vector2d p(rng.Uniform(0.0, 30.0), rng.Uniform(0.0, 30.0));
    int brute = 0;
    for (size_t v = 1; v < tree.size(); ++v)
      if ((tree.vertices()[v] - p).squaredNorm() < (tree.vertices()[static_cast<size_t>(brute)] - p).squaredNorm())
        brute = static_cast<int>(v);
    EXPECT_EQ(tree.Nearest(p), brute);
  }
}

TEST(RrtTree, DetectsFrontierPointsOnlyAtTheUnknownBoundary) {
  const OccupancyGrid grid = HalfKnownBox();
  RrtTree tree(grid.geometry());
  tree.Reset({5.0, 10.0});
  Rng rng(11);
  std::vector<Eigen::Vector2d> found;
  Eigen::Vector2d p;
  for (int i = 0; i < 3000; ++i)
    if (tree.Extend(grid, 1.0, rng, &p) == ExtendResult::kFrontier) found.push_back(p);
  ASSERT_GT(found.size(), 20u);
  for (const Eigen::Vector2d& f : found) {
    const Eigen::Vector2i c = grid.geometry().WorldToCell(f);
    EXPECT_EQ(grid.at(c.x(), c.y()), Cell::kUnknown) << f.transpose();
    EXPECT_TRUE(NextToKnownFree(grid, f)) << f.transpose();
    EXPECT_NEAR(f.x(), 10.0, 0.15) << "the boundary is the line x = 10 m";
  }
  for (const Eigen::Vector2d& v : tree.vertices()) {
    const Eigen::Vector2i c = grid.geometry().WorldToCell(v);
    EXPECT_EQ(grid.at(c.x(), c.y()), Cell::kFree);
  }
}

TEST(RrtTree, FindsNothingInAFullyKnownMap) {
  const OccupancyGrid grid = fixtures::FillUnknown(HalfKnownBox(), Cell::kFree);
  RrtTree tree(grid.geometry());
  tree.Reset({5.0, 10.0});
  Rng rng(5);
  Eigen::Vector2d p;
  int frontier = 0;
  for (int i = 0; i < 2000; ++i) frontier += tree.Extend(grid, 1.0, rng, &p) == ExtendResult::kFrontier;
  EXPECT_EQ(frontier, 0);
  EXPECT_GT(tree.size(), 500u);
}

TEST(MeanShift, MergesNearbyPointsAndKeepsDistantOnes) {
  const std::vector<Eigen::Vector2d> points = {{1.0, 1.0},  {1.1, 1.0}, {1.0, 1.1}, {1.1, 1.1},
                                               {5.0, 5.0},  {5.05, 5.0}, {9.0, 1.0}};
  std::vector<Eigen::Vector2d> modes = MeanShift(points, 0.3);
  ASSERT_EQ(modes.size(), 3u);
  // Largest cluster first.
  EXPECT_NEAR((modes[0] - Eigen::Vector2d(1.05, 1.05)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((modes[1] - Eigen::Vector2d(5.025, 5.0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((modes[2] - Eigen::Vector2d(9.0, 1.0)).norm(), 0.0, 1e-9);
  EXPECT_TRUE(MeanShift({}, 0.3).empty());
  EXPECT_EQ(MeanShift(points, 10.0).size(), 1u);
  EXPECT_THROW(MeanShift(points, 0.0), std::invalid_argument);
}

TEST(MeanShift, ModesAreAtLeastABandwidthApart) {
  Rng rng(21);
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 500; ++i) points.emplace_back(rng.Uniform(0.0, 6.0), rng.Uniform(0.0, 6.0));
  const std::vector<Eigen::Vector2d> modes = MeanShift(points, 0.3);
  ASSERT_LT(modes.size(), points.size());
  for (size_t i = 0; i < modes.size(); ++i)
    for (size_t j = i + 1; j < modes.size(); ++j) EXPECT_GT((modes[i] - modes[j]).norm(), 0.3);
}

TEST(UnknownArea, SquareMetresIndependentOfResolution) {
  for (const double res : {0.25, 0.5}) {
    GridGeometry g;
    g.width = g.height = static_cast<int>(10.0 / res);
    g.resolution = res;
    const OccupancyGrid unknown(g);
    const double area = UnknownAreaM2(unknown, {5.0, 5.0}, 1.0);
    EXPECT_NEAR(area, M_PI, 0.5) << "res " << res;
    const OccupancyGrid known(g, Cell::kFree);
    EXPECT_EQ(UnknownAreaM2(known, {5.0, 5.0}, 1.0), 0.0);
  }
}

TEST(Revenue, PicksTheBestRevenueWithAndWithoutHysteresis) {
  const RrtParams params;  // multiplier 3, hysteresis x2 within 3 m
  std::vector<RrtCandidate> c(3);
  c[0] = {{10.0, 0.0}, 2.0, 5.0};  // 6 - 5 = 1
  c[1] = {{0.0, 10.0}, 1.0, 1.0};  // 3 - 1 = 2
  c[2] = {{-9.0, 0.0}, 9.0, PathPlanner::kUnreachable};
  EXPECT_EQ(ChooseByRevenue(c, params, nullptr), 1);
  EXPECT_DOUBLE_EQ(Revenue(c[0], params, nullptr), 1.0);
  const Eigen::Vector2d goal_near_0(11.0, 1.0);
  EXPECT_DOUBLE_EQ(Revenue(c[0], params, &goal_near_0), 7.0);
  EXPECT_EQ(ChooseByRevenue(c, params, &goal_near_0), 0);
  const Eigen::Vector2d goal_far(20.0, 20.0);
  EXPECT_EQ(ChooseByRevenue(c, params, &goal_far), 1);
  c[0].cost_m = c[1].cost_m = PathPlanner::kUnreachable;
  EXPECT_EQ(ChooseByRevenue(c, params, nullptr), -1);
}

TEST(RrtPlanner, FilterDropsPointsThatAreNoLongerFrontier) {
  Fixture f;
  f.belief = HalfKnownBox();
  RrtPlanner planner(RrtParams{}, f.robot);
  planner.Think(f.Context({5.0, 10.0}), 1500);
  ASSERT_GT(planner.raw_points().size(), 10u);
  planner.FilterPoints(f.belief);
  ASSERT_GT(planner.frontier_points().size(), 3u);
  for (const Eigen::Vector2d& p : planner.frontier_points()) EXPECT_NEAR(p.x(), 10.0, 0.4);
  // The lower half of the unknown side becomes known: points there go.
  for (int y = 1; y < 20; ++y)
    for (int x = 20; x < 39; ++x) f.belief.Set(f.belief.geometry().Index(x, y), Cell::kFree);
  planner.FilterPoints(f.belief);
  ASSERT_FALSE(planner.frontier_points().empty());
  for (const Eigen::Vector2d& p : planner.frontier_points()) EXPECT_GT(p.y(), 9.5) << p.transpose();
}

TEST(RrtPlanner, DrivesTowardsTheOnlyFrontier) {
  Fixture f;
  // A corridor: free on the left, a wall segment, unknown at the right end.
  f.belief = FromAscii({"##############################",
                        "#...........................??",
                        "#...........................??",
                        "#...........................??",
                        "##############################"},
                       0.5);
  RrtPlanner planner(RrtParams{}, f.robot);
  for (int step = 0; step < 10; ++step) planner.Think(f.Context({1.25, 1.25}), 20);
  const Decision d = planner.Decide(f.Context({1.25, 1.25}));
  ASSERT_TRUE(d.has_goal);
  EXPECT_GT(d.goal.x(), 13.0);
  EXPECT_EQ(f.belief.at(f.belief.geometry().WorldToCell(d.goal).x(), f.belief.geometry().WorldToCell(d.goal).y()),
            Cell::kFree);
  EXPECT_EQ(planner.Diagnostics().at("rrt_fallbacks"), 0.0);
  ASSERT_EQ(d.plan.size(), 2u);
}

TEST(RrtPlanner, RevenueTradesGainAgainstPathCost) {
  // A one-cell unknown pocket close to the robot, a wider unknown side far away.
  const OccupancyGrid map = FromAscii({"####################",
                                       "#.................??",
                                       "#.................??",
                                       "#....?............??",
                                       "#.................??",
                                       "####################"},
                                      0.5);
  // Pocket: 0.25 m^2 x 3 - ~1.5 m = ~-0.75; right side: ~1.5 m^2 x 3 - ~8 m = ~-3.5.
  // With multiplier 10: pocket ~1, right side ~7.
  for (const double multiplier : {3.0, 10.0}) {
    Fixture f;
    f.belief = map;
    RrtParams params;
    params.decide_iterations = 2000;
    params.info_multiplier = multiplier;
    RrtPlanner planner(params, f.robot);
    const Decision d = planner.Decide(f.Context({1.25, 1.25}));
    ASSERT_TRUE(d.has_goal);
    if (multiplier == 3.0) {
      EXPECT_LT(d.goal.x(), 4.0) << "the pocket is worth more at the published multiplier";
    } else {
      EXPECT_GT(d.goal.x(), 7.5) << "a large multiplier favours the larger unknown area";
    }
  }
}

TEST(RrtPlanner, FallsBackToTheNearestFrontierCellWithoutPoints) {
  Fixture f;
  f.belief = HalfKnownBox();
  RrtParams params;
  params.decide_iterations = 0;
  RrtPlanner planner(params, f.robot);
  const Decision d = planner.Decide(f.Context({8.0, 10.0}));
  ASSERT_TRUE(d.has_goal);
  EXPECT_NEAR(d.goal.x(), 9.75, 1e-9) << "the frontier column is x in [9.5, 10) m";
  EXPECT_NEAR(d.goal.y(), 10.25, 0.51);
  EXPECT_EQ(planner.Diagnostics().at("rrt_fallbacks"), 1.0);
}

TEST(RrtPlanner, OnlyAReportAboutTheCurrentGoalGivesItUp) {
  Fixture f;
  f.belief = HalfKnownBox();
  RrtParams params;
  params.decide_iterations = 0;  // the nearest frontier cell: deterministic
  RrtPlanner planner(params, f.robot);
  const Decision first = planner.Decide(f.Context({8.0, 10.0}));
  ASSERT_TRUE(first.has_goal);
  planner.OnGoalUnreachable(first.goal + Eigen::Vector2d(0.0, 3.0));  // an earlier goal's late report
  const Decision again = planner.Decide(f.Context({8.0, 10.0}));
  ASSERT_TRUE(again.has_goal);
  EXPECT_EQ(again.goal, first.goal);
  planner.OnGoalUnreachable(again.goal);
  const Decision other = planner.Decide(f.Context({8.0, 10.0}));
  ASSERT_TRUE(other.has_goal);
  EXPECT_NE(other.goal, first.goal);
}

TEST(RrtPlanner, NoGoalWhenEverythingIsKnown) {
  Fixture f;
  f.belief = HalfKnownBox();
  for (int i = 0; i < f.belief.size(); ++i)
    if (!f.belief.IsKnown(i)) f.belief.Set(i, Cell::kFree);
  RrtPlanner planner(RrtParams{}, f.robot);
  EXPECT_FALSE(planner.Decide(f.Context({5.0, 10.0})).has_goal);
}

TEST(RrtPlanner, HysteresisKeepsTheCurrentGoalRegion) {
  Fixture f;
  // Two unknown sides at equal distance; once a side is chosen, small changes
  // must not make the robot switch.
  f.belief = FromAscii({"##########################",
                        "??......................??",
                        "??......................??",
                        "??......................??",
                        "##########################"},
                       0.5);
  RrtParams params;
  params.decide_iterations = 1500;
  RrtPlanner planner(params, f.robot);
  const Decision first = planner.Decide(f.Context({6.5, 1.25}));
  ASSERT_TRUE(first.has_goal);
  // Move the robot a little towards the other side: without hysteresis the
  // other side would now be cheaper.
  const Eigen::Vector2d position(first.goal.x() < 6.5 ? 7.5 : 5.5, 1.25);
  const Decision second = planner.Decide(f.Context(position));
  ASSERT_TRUE(second.has_goal);
  EXPECT_LT((second.goal - first.goal).norm(), 3.0);

  RrtParams no_hysteresis = params;
  no_hysteresis.hysteresis_gain = 1.0;
  RrtPlanner plain(no_hysteresis, f.robot);
  f.rng = Rng(7);
  const Decision a = plain.Decide(f.Context({6.5, 1.25}));
  const Decision b = plain.Decide(f.Context(position));
  ASSERT_TRUE(a.has_goal && b.has_goal);
  EXPECT_GT((b.goal - a.goal).norm(), 5.0) << "without hysteresis the nearer side wins";
}

TEST(RrtPlanner, SameSeedSameGoal) {
  Decision goals[2];
  for (int run = 0; run < 2; ++run) {
    Fixture f;
    f.belief = HalfKnownBox();
    f.rng = Rng(99);
    RrtPlanner planner(RrtParams{}, f.robot);
    for (int step = 0; step < 30; ++step) planner.Think(f.Context({3.0, 4.0}), 20);
    goals[run] = planner.Decide(f.Context({3.0, 4.0}));
  }
  ASSERT_TRUE(goals[0].has_goal);
  EXPECT_EQ(goals[0].goal, goals[1].goal);
}

TEST(RrtPlanner, FactoryAndValidation) {
  MethodParams params;
  RobotParams robot;
  EXPECT_EQ(MakePlanner("rrt", params, robot, 0)->name(), "rrt");
  params.rrt.local_eta_m = 0.0;
  EXPECT_THROW(MakePlanner("rrt", params, robot, 0), std::invalid_argument);
  EXPECT_DOUBLE_EQ(RrtPlanner(RrtParams{}, robot).replan_period_s(), RrtParams{}.replan_period_s);
}

}  // namespace
}  // namespace dexplore
