#include "dexplore/intent/goal_intent.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "testing/grids.h"

namespace dexplore {
namespace {

// Two frontier clusters on a 1 m grid: A = cells x 0..9 of row 0 (10 m long),
// B = cells x 0..2 of row 20. Plans start at the robot (waypoint 0, never counted).
struct Clusters {
  GridGeometry g = fixtures::Geometry(30, 30, 1.0);
  std::vector<int> cells;
  std::vector<int> cluster_of;
  Clusters() {
    for (int x = 0; x < 10; ++x) {
      cells.push_back(g.Index(x, 0));
      cluster_of.push_back(0);
    }
    for (int x = 0; x < 3; ++x) {
      cells.push_back(g.Index(x, 20));
      cluster_of.push_back(1);
    }
  }
};

TEST(GoalIntent, ClaimsTheClustersWithinReachOfThePlanThinnedAndCapped) {
  const Clusters c;
  const Eigen::Vector2d robot(25.5, 25.5);  // far from both: only the waypoints after it count
  const std::vector<Eigen::Vector2d> to_a = {robot, {0.5, 2.5}};
  EXPECT_DOUBLE_EQ(DistanceToPlan(to_a, {0.5, 0.5}), 2.0);
  EXPECT_DOUBLE_EQ(DistanceToPlan({{3.0, 4.0}}, {0.0, 0.0}), 5.0);  // a plan of one point: that point
  const GoalIntent all = MakeGoalIntent(c.g, c.cells, c.cluster_of, to_a, 3.0, 4.0, 2.0, 16);
  EXPECT_EQ(all.radius_m, 4.0);
  // Cluster A only (B is 17.5 m away), whole (its far end too), points >= 2 m apart, nearest first.
  ASSERT_EQ(all.points.size(), 5u);
  EXPECT_EQ(all.points.front(), Eigen::Vector2d(0.5, 0.5));
  for (const auto& p : all.points) EXPECT_EQ(p.y(), 0.5);
  EXPECT_EQ(all.points.back(), Eigen::Vector2d(8.5, 0.5));
  EXPECT_EQ(MakeGoalIntent(c.g, c.cells, c.cluster_of, to_a, 3.0, 4.0, 2.0, 2).points.size(), 2u);
  // Out of reach of every cluster: no intent. A plan passing both claims both.
  EXPECT_TRUE(MakeGoalIntent(c.g, c.cells, c.cluster_of, {robot, {25.5, 10.5}}, 3.0, 4.0, 2.0, 16).empty());
  const GoalIntent both =
      MakeGoalIntent(c.g, c.cells, c.cluster_of, {robot, {0.5, 2.5}, {0.5, 18.5}}, 3.0, 4.0, 2.0, 16);
  EXPECT_EQ(both.points.size(), 7u);
  EXPECT_TRUE(MakeGoalIntent(c.g, c.cells, c.cluster_of, {}, 3.0, 4.0, 2.0, 16).empty());
}

TEST(GoalIntent, ClaimedCellsAreTheUnknownOnesInTheDiscs) {
  OccupancyGrid belief(fixtures::Geometry(20, 20, 1.0));
  for (int x = 0; x < 20; ++x) belief.Set(belief.geometry().Index(x, 10), Cell::kFree);  // a known row
  GoalIntent intent;
  intent.points = {{10.5, 10.5}};
  intent.radius_m = 2.0;
  std::vector<uint32_t> scratch;
  std::vector<int32_t> cells;
  ClaimedCells(belief, intent, &scratch, 1, &cells);
  // The 13 cell centres within 2 m of the point, less the 5 known ones of row 10.
  EXPECT_EQ(cells.size(), 13u - 5u);
  for (int32_t c : cells) EXPECT_FALSE(belief.IsKnown(c));
  cells.clear();
  intent.radius_m = 0.0;  // the point's cell and its neighbours
  ClaimedCells(belief, intent, &scratch, 2, &cells);
  EXPECT_EQ(cells.size(), 9u - 3u);
  // Two points whose discs overlap: each cell once.
  cells.clear();
  intent.points = {{10.5, 12.5}, {11.5, 12.5}};
  ClaimedCells(belief, intent, &scratch, 3, &cells);
  EXPECT_EQ(cells.size(), 12u);
  // Points off the map claim nothing.
  cells.clear();
  intent.points = {{-5.0, 3.0}};
  ClaimedCells(belief, intent, &scratch, 5, &cells);
  EXPECT_TRUE(cells.empty());
}

}  // namespace
}  // namespace dexplore
