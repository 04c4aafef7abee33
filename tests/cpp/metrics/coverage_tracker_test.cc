#include "dexplore/metrics/coverage_tracker.h"

#include <gtest/gtest.h>

#include "dexplore/common/rng.h"

namespace dexplore {
namespace {

OccupancyGrid Corridor() {
  // 6x3 free corridor walled in, plus an unreachable free pocket at (4, 1)... split by a wall at x=3.
  GridGeometry g{8, 5, 1.0, Eigen::Vector2d::Zero()};
  OccupancyGrid grid(g, Cell::kOccupied);
  for (int y = 1; y <= 3; ++y)
    for (int x = 1; x <= 6; ++x) grid.Set(g.Index(x, y), Cell::kFree);
  for (int y = 1; y <= 3; ++y) grid.Set(g.Index(3, y), Cell::kOccupied);
  return grid;
}

TEST(ExplorableSet, ReachableFreeCellsOnly) {
  const OccupancyGrid truth = Corridor();
  const auto mask = ExplorableSet(truth, {truth.geometry().Index(1, 1)});
  int count = 0;
  for (uint8_t m : mask) count += m;
  EXPECT_EQ(count, 6);  // x in {1, 2}, y in {1, 2, 3}; the far side is cut off
  EXPECT_EQ(mask[truth.geometry().Index(5, 2)], 0);
  EXPECT_EQ(mask[truth.geometry().Index(3, 2)], 0);  // occupied cells are never explorable
}

TEST(ExplorableSet, NoCornerCutting) {
  GridGeometry g{4, 4, 1.0, Eigen::Vector2d::Zero()};
  OccupancyGrid truth(g, Cell::kOccupied);
  truth.Set(g.Index(1, 1), Cell::kFree);
  truth.Set(g.Index(2, 2), Cell::kFree);  // only diagonally adjacent
  const auto mask = ExplorableSet(truth, {g.Index(1, 1)});
  EXPECT_EQ(mask[g.Index(2, 2)], 0);
}

TEST(CoverageTracker, CoverageAndOverlapCountDistinctRobots) {
  const OccupancyGrid truth = Corridor();
  const GridGeometry& g = truth.geometry();
  CoverageTracker tracker(ExplorableSet(truth, {g.Index(1, 1)}), 3);
  EXPECT_EQ(tracker.explorable_count(), 6);
  tracker.Mark(g.Index(1, 1), 0);
  tracker.Mark(g.Index(1, 1), 0);  // the same robot twice is not overlap
  EXPECT_DOUBLE_EQ(tracker.overlap(), 0.0);
  tracker.Mark(g.Index(1, 1), 1);
  tracker.Mark(g.Index(1, 1), 2);  // a third robot does not count twice
  tracker.Mark(g.Index(2, 1), 2);
  tracker.Mark(g.Index(0, 0), 1);  // a wall: not explorable
  EXPECT_DOUBLE_EQ(tracker.coverage(), 2.0 / 6.0);
  EXPECT_DOUBLE_EQ(tracker.overlap(), 1.0 / 2.0);
  // Per robot: who saw an explorable cell first, and who saw it after another.
  EXPECT_EQ(tracker.first_count(0), 1);
  EXPECT_EQ(tracker.first_count(1), 0);
  EXPECT_EQ(tracker.first_count(2), 1);
  EXPECT_EQ(tracker.late_count(0), 0);
  EXPECT_EQ(tracker.late_count(1), 1);
  EXPECT_EQ(tracker.late_count(2), 1);
  EXPECT_EQ(tracker.first_count(0) + tracker.first_count(1) + tracker.first_count(2), tracker.covered_count());
}

TEST(CoverageTracker, RandomMarksKeepInvariants) {
  GridGeometry g{30, 30, 0.5, Eigen::Vector2d::Zero()};
  OccupancyGrid truth(g, Cell::kFree);
  Rng rng(7);
  CoverageTracker tracker(ExplorableSet(truth, {0}), 5);
  double last = 0.0;
  for (int i = 0; i < 5000; ++i) {
    tracker.Mark(static_cast<int>(rng.UniformInt(static_cast<uint64_t>(g.size()))), static_cast<int>(rng.UniformInt(5)));
    EXPECT_GE(tracker.coverage(), last);  // monotone
    last = tracker.coverage();
    EXPECT_GE(tracker.overlap(), 0.0);
    EXPECT_LE(tracker.overlap(), 1.0);
  }
  // Recount from the masks.
  int64_t covered = 0, overlapped = 0;
  for (uint64_t m : tracker.masks()) {
    covered += m != 0;
    overlapped += __builtin_popcountll(m) >= 2;
  }
  EXPECT_EQ(covered, tracker.covered_count());
  EXPECT_DOUBLE_EQ(tracker.overlap(), double(overlapped) / double(covered));
}

TEST(CoverageTracker, RejectsBadTeamSizes) {
  std::vector<uint8_t> mask(4, 1);
  EXPECT_THROW(CoverageTracker(mask, 0), std::invalid_argument);
  EXPECT_THROW(CoverageTracker(mask, 129), std::invalid_argument);
  EXPECT_THROW(CoverageTracker(std::vector<uint8_t>(4, 0), 2), std::invalid_argument);
}

TEST(CoverageTracker, TeamsAbove64RobotsCountLikeSmallOnes) {
  // Robots 3 and 100 share cell 0, robots 64 and 127 each have a cell, robot 127 overlaps robot 3 on cell 2.
  CoverageTracker t(std::vector<uint8_t>(4, 1), 128);
  EXPECT_EQ(t.words_per_cell(), 2);
  t.Mark(0, 3);
  t.Mark(0, 100);
  t.Mark(0, 100);  // again: nothing new
  t.Mark(1, 64);
  t.Mark(2, 127);
  t.Mark(2, 3);
  t.Mark(2, 64);  // a third observer: still one overlapped cell
  EXPECT_EQ(t.covered_count(), 3);
  EXPECT_DOUBLE_EQ(t.overlap(), 2.0 / 3.0);
  EXPECT_EQ(t.first_count(3), 1);
  EXPECT_EQ(t.late_count(100), 1);
  EXPECT_EQ(t.first_count(127), 1);
  EXPECT_EQ(t.late_count(3), 1);
  EXPECT_EQ(t.late_count(64), 1);
  EXPECT_EQ(t.first_count(64), 1);
}

TEST(FirstCrossing, InterpolatesAndReportsNotReached) {
  const std::vector<double> t{0, 1, 2, 3};
  const std::vector<double> v{0.0, 0.5, 0.8, 1.0};
  EXPECT_NEAR(FirstCrossing(t, v, 0.9), 2.5, 1e-12);
  EXPECT_NEAR(FirstCrossing(t, v, 0.5), 1.0, 1e-12);
  EXPECT_LT(FirstCrossing(t, {0.0, 0.1, 0.2, 0.3}, 0.9), 0.0);
}

}  // namespace
}  // namespace dexplore
