#include "dexplore/planners/predicted_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "dexplore/common/rng.h"
#include "dexplore/sensing/lidar.h"
#include "testing/grids.h"

namespace dexplore {
namespace {

GridGeometry Geometry(int w = 80, int h = 60, double res = 0.5) { return fixtures::Geometry(w, h, res, {-3.0, 2.0}); }

// A belief whose cells are, independently, occupied with probability p_occupied, free up to
// p_known, else unknown (one draw per cell, in index order).
OccupancyGrid RandomBelief(const GridGeometry& g, double p_occupied, double p_known, Rng& rng) {
  OccupancyGrid belief(g);
  for (int i = 0; i < g.size(); ++i) {
    const double u = rng.Uniform();
    if (u < p_occupied) belief.Set(i, Cell::kOccupied);
    else if (u < p_known) belief.Set(i, Cell::kFree);
  }
  return belief;
}

std::vector<int> KnownCells(const PredictedMap& m) {
  std::vector<int> out;
  for (int i = 0; i < m.geometry().size(); ++i)
    if (m.IsKnown(i)) out.push_back(i);
  return out;
}

// BaseClearIn answers from per-tile counts: no base cell occupied in the 8 x 8 tiles covering
// the box, also after Resets that add and remove obstacles.
TEST(PredictedMap, BaseClearInIsTheOccupancyOfTheTilesCoveringTheBox) {
  const GridGeometry g = Geometry(45, 37);
  Rng rng(5);
  PredictedMap map(g, 90, 8.0);
  for (int round = 0; round < 4; ++round) {
    const OccupancyGrid belief = RandomBelief(g, 0.002 + 0.004 * round, 0.7, rng);
    map.Reset(belief);
    for (int trial = 0; trial < 500; ++trial) {
      int x0 = static_cast<int>(rng.UniformInt(45)), x1 = static_cast<int>(rng.UniformInt(45));
      int y0 = static_cast<int>(rng.UniformInt(37)), y1 = static_cast<int>(rng.UniformInt(37));
      if (x0 > x1) std::swap(x0, x1);
      if (y0 > y1) std::swap(y0, y1);
      bool clear = true;
      for (int y = (y0 / 8) * 8; y <= std::min((y1 / 8) * 8 + 7, g.height - 1); ++y)
        for (int x = (x0 / 8) * 8; x <= std::min((x1 / 8) * 8 + 7, g.width - 1); ++x)
          clear = clear && !belief.IsOccupied(g.Index(x, y));
      ASSERT_EQ(map.BaseClearIn(x0, y0, x1, y1), clear) << round << " " << x0 << "," << y0 << " " << x1 << "," << y1;
    }
  }
}

TEST(PredictedMap, OptimisticScanReachesUnknownWithinRange) {
  const GridGeometry g = Geometry();
  OccupancyGrid belief(g);
  PredictedMap map(g, 90, 8.0);
  map.Reset(belief);
  map.BeginRollout();
  const Eigen::Vector2d p = g.CellCenter(40, 30);
  const int gained = map.Sense(p);
  EXPECT_EQ(gained, static_cast<int>(KnownCells(map).size()));
  EXPECT_LT(map.trie_size(), map.ray_cells());  // shared prefixes
  for (int i = 0; i < g.size(); ++i) {
    const double d = (g.CellCenter(i) - p).norm();
    if (map.IsKnown(i)) {
      EXPECT_LE(d, 8.0 + g.resolution) << i;
    }
    if (d <= 3.0) {
      EXPECT_TRUE(map.IsKnown(i)) << i;  // beams 4 deg apart leave no gap this close
    }
  }
  EXPECT_GT(gained, 500);
  EXPECT_EQ(map.Sense(p), 0);  // already predicted in this rollout
  map.BeginRollout();          // the overlay is gone
  EXPECT_EQ(map.Sense(p), gained);
}

TEST(PredictedMap, BeamsStopAtKnownOccupiedCellsAndBaseIsKept) {
  const GridGeometry g = Geometry();
  OccupancyGrid belief(g);
  for (int y = 0; y < g.height; ++y) belief.Set(g.Index(46, y), Cell::kOccupied);  // a wall 3 m east
  for (int x = 30; x < 40; ++x) belief.Set(g.Index(x, 30), Cell::kFree);
  PredictedMap map(g, 90, 8.0);
  map.Reset(belief);
  map.BeginRollout();
  const int gained = map.Sense(g.CellCenter(40, 30));
  for (int y = 0; y < g.height; ++y) {
    for (int x = 47; x < g.width; ++x) EXPECT_FALSE(map.IsKnown(g.Index(x, y))) << x << "," << y;
    EXPECT_TRUE(map.IsOccupied(g.Index(46, y)));
  }
  // Cells known in the base are not counted as gain.
  EXPECT_EQ(gained + 10 + g.height, static_cast<int>(KnownCells(map).size()));
  // A sensor on an occupied cell, or off the map, sees nothing.
  EXPECT_EQ(map.Sense(g.CellCenter(46, 10)), 0);
  EXPECT_EQ(map.Sense({-100.0, 0.0}), 0);
}

TEST(PredictedMap, NearTheBorderNothingLeaksOut) {
  const GridGeometry g = Geometry(30, 20);
  OccupancyGrid belief(g);
  PredictedMap map(g, 90, 8.0);
  map.Reset(belief);
  map.BeginRollout();
  const int corner = map.Sense(g.CellCenter(0, 0));
  EXPECT_GT(corner, 50);
  EXPECT_EQ(corner, static_cast<int>(KnownCells(map).size()));
  map.BeginRollout();
  EXPECT_GT(map.Sense(g.CellCenter(15, 10)), corner);
}

// Six sensor positions on Geometry()'s grid (some off it, to the west).
std::vector<Eigen::Vector2d> RandomPositions(Rng& rng) {
  std::vector<Eigen::Vector2d> positions;
  for (int k = 0; k < 6; ++k) positions.push_back({rng.Uniform(-4.0, 40.0), rng.Uniform(1.0, 33.0)});
  return positions;
}

// A new rollout sensing at each position: the cells it gained.
int SenseInNewRollout(PredictedMap& map, const std::vector<Eigen::Vector2d>& positions) {
  map.BeginRollout();
  int sensed = 0;
  for (const auto& p : positions) sensed += map.Sense(p);
  return sensed;
}

// A new rollout's Reach lists at each position, in one list.
std::vector<int32_t> ReachInNewRollout(PredictedMap& map, const std::vector<Eigen::Vector2d>& positions) {
  map.BeginRollout();
  map.BeginReach();
  std::vector<int32_t> cells;
  for (const auto& p : positions) map.Reach(p, &cells);
  return cells;
}

// Property: the cached form of a replay (Reach lists, then MarkKnown) leaves
// exactly the prediction that Sense at the same positions leaves.
TEST(PredictedMap, ReachListsEqualSensing) {
  const GridGeometry g = Geometry();
  Rng rng(9);
  for (int trial = 0; trial < 20; ++trial) {
    OccupancyGrid belief = RandomBelief(g, 0.08, 0.4, rng);
    PredictedMap map(g, 90, 8.0);
    map.Reset(belief);
    const std::vector<Eigen::Vector2d> positions = RandomPositions(rng);
    const int sensed = SenseInNewRollout(map, positions);
    const std::vector<int> by_sense = KnownCells(map);
    const std::vector<int32_t> cells = ReachInNewRollout(map, positions);
    EXPECT_EQ(static_cast<int>(cells.size()), sensed);
    map.MarkKnown(cells);
    EXPECT_EQ(KnownCells(map), by_sense);
    // Own sensing after a replay only counts what the replay left unknown.
    const int after = map.Sense(positions[0]);
    EXPECT_EQ(after, 0);
  }
}

// The same where no cell is occupied and most are known: every footprint is clear, so Reach
// walks its rows and skips the blocks of four cells the base knows (a block with one
// unknown cell anywhere in it is looked at cell by cell).
TEST(PredictedMap, ReachListsEqualSensingInMostlyKnownOpenSpace) {
  const GridGeometry g = Geometry();
  Rng rng(19);
  for (const double p_known : {0.7, 0.95, 0.995}) {
    for (int trial = 0; trial < 10; ++trial) {
      const OccupancyGrid belief = RandomBelief(g, 0.0, p_known, rng);
      PredictedMap map(g, 90, 8.0);
      map.Reset(belief);
      const std::vector<Eigen::Vector2d> positions = RandomPositions(rng);
      const int sensed = SenseInNewRollout(map, positions);
      const std::vector<int> by_sense = KnownCells(map);
      const std::vector<int32_t> cells = ReachInNewRollout(map, positions);
      ASSERT_EQ(static_cast<int>(cells.size()), sensed) << "p_known " << p_known << " trial " << trial;
      map.MarkKnown(cells);
      EXPECT_EQ(KnownCells(map), by_sense) << "p_known " << p_known << " trial " << trial;
      // A peer's scan marks cells known for every rollout, not in the base: Reach reports
      // the same list with it as without (its marks are the one stamp just below kFree).
      ASSERT_FALSE(cells.empty());
      map.AddPeerScan(cells);
      EXPECT_EQ(ReachInNewRollout(map, positions), cells) << "p_known " << p_known << " trial " << trial;
      map.RemovePeerScan(cells);
    }
  }
}

// What the planner's caches (tree nodes' scans, peers' replays) rely on: a Reach() list as
// runs (ToRuns) marks and counts what Sense() does, with peer marks and earlier marks in the
// overlay, and stays exact while the belief only gains known cells and no cell within
// reach_cells() of the sensor turns occupied.
TEST(PredictedMap, RunsOfAReachListSenseExactlyWhileNoObstacleAppearsWithinReach) {
  const GridGeometry g = Geometry();
  Rng rng(31);
  int bridged = 0, stale_checked = 0;
  for (int trial = 0; trial < 30; ++trial) {
    OccupancyGrid belief = RandomBelief(g, 0.05, 0.5, rng);
    PredictedMap map(g, 90, 8.0);
    map.Reset(belief);
    const Eigen::Vector2d p(rng.Uniform(-4.0, 40.0), rng.Uniform(1.0, 33.0));
    const Eigen::Vector2i sensor = g.WorldToCell(p);
    std::vector<int32_t> cells;
    map.BeginReach();
    map.Reach(p, &cells);
    std::vector<int32_t> sorted = cells;
    std::vector<PredictedMap::IdRun> runs;
    map.ToRuns(&sorted, &runs);
    int32_t run_cells = 0;
    for (const auto& r : runs) run_cells += r.length;
    bridged += run_cells > static_cast<int32_t>(cells.size());
    for (int change = 0; change < 4; ++change) {
      // Peer marks and an earlier scan in the overlay, as a rollout has them.
      std::vector<int32_t> peer;
      for (int k = 0; k < 200; ++k) peer.push_back(map.IdOf(static_cast<int>(rng.UniformInt(g.size()))));
      map.AddPeerScan(peer);
      const Eigen::Vector2d earlier(rng.Uniform(-4.0, 40.0), rng.Uniform(1.0, 33.0));
      map.BeginRollout();
      map.Sense(earlier);
      const int expected_gain = map.Sense(p);
      const std::vector<int> expected_known = KnownCells(map);
      map.BeginRollout();
      map.Sense(earlier);
      EXPECT_EQ(map.MarkRuns(runs), expected_gain) << "trial " << trial << " change " << change;
      EXPECT_EQ(KnownCells(map), expected_known) << "trial " << trial << " change " << change;
      map.BeginRollout();
      map.Sense(earlier);
      EXPECT_EQ(map.MarkKnown(cells), expected_gain);
      map.RemovePeerScan(peer);
      // The belief learns more: unknown cells turn free anywhere, occupied only beyond reach.
      for (int k = 0; k < 300; ++k) {
        const int i = static_cast<int>(rng.UniformInt(g.size()));
        if (belief.IsKnown(i)) continue;
        const bool far = std::abs(i % g.width - sensor.x()) > map.reach_cells() ||
                         std::abs(i / g.width - sensor.y()) > map.reach_cells();
        belief.Set(i, far && rng.Uniform() < 0.3 ? Cell::kOccupied : Cell::kFree);
      }
      map.Reset(belief);
      ++stale_checked;
    }
  }
  EXPECT_GT(bridged, 10);  // runs did bridge known gaps
  EXPECT_EQ(stale_checked, 120);
}

// ReachesUnknown answers whether Reach would report anything, near the border
// and outside the grid too, on beliefs from mostly unknown to all known.
TEST(PredictedMap, ReachesUnknownIffReachReportsCells) {
  const GridGeometry g = Geometry();
  Rng rng(17);
  int yes = 0, no = 0;
  for (const double known : {0.3, 0.9, 0.995, 1.0}) {
    for (int trial = 0; trial < 5; ++trial) {
      OccupancyGrid belief = RandomBelief(g, 0.1 * known, known, rng);
      PredictedMap map(g, 90, 3.0);
      map.Reset(belief);
      for (int k = 0; k < 40; ++k) {
        const Eigen::Vector2d p(rng.Uniform(-5.0, 39.0), rng.Uniform(0.0, 34.0));  // the grid: x -3..37, y 2..32
        map.BeginReach();
        std::vector<int32_t> cells;
        map.Reach(p, &cells);
        ASSERT_EQ(map.ReachesUnknown(p), !cells.empty()) << "at " << p.transpose() << " known " << known;
        (cells.empty() ? no : yes) += 1;
      }
    }
  }
  EXPECT_GT(yes, 0);
  EXPECT_GT(no, 0);
}

// Reach() reports cell ids; their grid indices.
std::set<int32_t> GridIndices(const PredictedMap& map, const std::vector<int32_t>& ids) {
  std::set<int32_t> out;
  for (const int32_t id : ids) {
    const int index = map.GridIndexOf(id);
    EXPECT_EQ(map.IdOf(index), id);
    out.insert(index);
  }
  return out;
}

// The truth's occupied cells as a belief: everything else unknown.
OccupancyGrid OccupiedOnly(const OccupancyGrid& truth) {
  OccupancyGrid belief(truth.geometry());
  for (int i = 0; i < truth.size(); ++i)
    if (truth.IsOccupied(i)) belief.Set(i, Cell::kOccupied);
  return belief;
}

// Free cells a lidar scan of `truth` from `p` observes.
std::set<int32_t> LidarFreeCells(const Lidar& lidar, const OccupancyGrid& truth, const Eigen::Vector2d& p) {
  OccupancyGrid belief(truth.geometry());
  std::vector<int32_t> observed;
  lidar.Scan(truth, p, &belief, &observed);
  std::set<int32_t> free;
  for (const int32_t c : observed)
    if (!truth.IsOccupied(c)) free.insert(c);
  return free;
}

// The rollout sensor sees what the lidar sees. On a base belief holding only
// the truth's occupied cells, the optimistic scan reaches exactly the free
// cells the lidar observes on the truth (same beams, range and grid), corners
// included. The occupied cells where beams stop are the one legitimate
// difference: the lidar observes them, the prediction knows them already
// from the base and does not report them, so only the free cells are compared.
TEST(PredictedMap, SeesWhatTheLidarSeesThroughDiagonalGaps) {
  std::vector<OccupancyGrid> truths;
  // Diagonal walls whose cells touch only at corners, with corner-only gaps.
  truths.push_back(fixtures::FromAscii({"..........#.",
                                        ".#......#...",
                                        "..#....#....",
                                        "...#..#.....",
                                        "....##......",
                                        "............",
                                        "...#.#.#....",
                                        "....#.#.#...",
                                        ".....#.#....",
                                        "...........#"},
                                       0.5));
  // A checkerboard: every gap is diagonal.
  std::vector<std::string> checker(14, std::string(16, '.'));
  for (int r = 2; r < 12; ++r)
    for (int x = 2; x < 14; ++x)
      if ((r + x) % 2 == 0 && (r != 7 || x != 7)) checker[static_cast<size_t>(r)][static_cast<size_t>(x)] = '#';
  truths.push_back(fixtures::FromAscii(checker, 0.25));
  Rng rng(31);
  truths.push_back(fixtures::RandomGrid(fixtures::Geometry(40, 30, 0.1, {1.0, -2.0}), 0.3, rng));
  truths.push_back(fixtures::RandomGrid(fixtures::Geometry(30, 30, 0.5), 0.1, rng));

  int compared = 0;
  for (const OccupancyGrid& truth : truths) {
    const GridGeometry& g = truth.geometry();
    for (const int beams : {360, 90, 72, 8, 7}) {
      for (const double range_m : {1.2, 8.0}) {
        const Lidar lidar({beams, range_m}, g);
        PredictedMap map(g, beams, range_m);
        map.Reset(OccupiedOnly(truth));
        // Random points, and on the small maps every cell (the border ones included).
        std::vector<Eigen::Vector2d> positions;
        for (int k = 0; k < 12; ++k)
          positions.emplace_back(g.origin.x() + rng.Uniform(0.0, g.width * g.resolution),
                                 g.origin.y() + rng.Uniform(0.0, g.height * g.resolution));
        if (g.size() <= 300)
          for (int i = 0; i < g.size(); ++i) positions.push_back(g.CellCenter(i));
        for (const Eigen::Vector2d& p : positions) {
          map.BeginReach();
          std::vector<int32_t> reached;
          map.Reach(p, &reached);
          const std::set<int32_t> reached_set = GridIndices(map, reached);
          ASSERT_EQ(reached_set, LidarFreeCells(lidar, truth, p))
              << "beams " << beams << " range " << range_m << " at " << p.transpose() << "\n"
              << fixtures::ToAscii(truth);
          map.BeginRollout();
          EXPECT_EQ(map.Sense(p), static_cast<int>(reached.size()));
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 5 * 2 * (4 * 12 + 120 + 224));
}

// The case that used to differ: a beam exactly through a corner with one side
// occupied. The lidar stops there; the rollout sensor used to step past the
// other, free side and see the cells beyond.
TEST(PredictedMap, BeamThroughACornerStopsAtAnOccupiedSide) {
  const OccupancyGrid truth = fixtures::FromAscii({".....",
                                                   ".....",
                                                   ".#...",  // (1, 2): y side of the 45-degree beam's corner (2, 2)
                                                   ".....",
                                                   "....."});
  const GridGeometry& g = truth.geometry();
  const Eigen::Vector2d sensor = g.CellCenter(0, 0);
  const Lidar lidar({8, 5.0}, g);  // beam 1 at exactly 45 degrees
  OccupancyGrid seen(g);
  lidar.Scan(truth, sensor, &seen);
  EXPECT_EQ(seen.at(1, 2), Cell::kOccupied);
  EXPECT_EQ(seen.at(2, 1), Cell::kFree);  // the other side
  EXPECT_EQ(seen.at(2, 2), Cell::kUnknown);
  PredictedMap map(g, 8, 5.0);
  map.Reset(OccupiedOnly(truth));
  map.BeginRollout();
  map.Sense(sensor);
  EXPECT_TRUE(map.IsKnown(g.Index(2, 1)));
  EXPECT_FALSE(map.IsKnown(g.Index(2, 2)));
  EXPECT_FALSE(map.IsKnown(g.Index(3, 3)));
}

// Far from obstacles a scan takes a faster path (row runs instead of the ray trie). It
// must still see exactly what the lidar sees: on sparse obstacles, with footprints clear
// and not, as obstacles appear and vanish between Resets, and with part of the prediction
// already known (the base's free cells, an earlier scan of the same rollout).
TEST(PredictedMap, ScansFarFromObstaclesSeeWhatTheLidarSees) {
  const GridGeometry g = Geometry(120, 100, 0.5);
  Rng rng(41);
  int clear_checked = 0;
  for (int trial = 0; trial < 6; ++trial) {
    OccupancyGrid truth(g, Cell::kFree);
    for (int k = 0; k < 6; ++k) truth.Set(static_cast<int>(rng.UniformInt(g.size())), Cell::kOccupied);
    for (const int beams : {90, 37}) {
      const Lidar lidar({beams, 8.0}, g);
      PredictedMap map(g, beams, 8.0);
      // Obstacles seen earlier and gone now must not keep the slow path, nor leave stale state.
      OccupancyGrid earlier = OccupiedOnly(truth);
      for (int k = 0; k < 8; ++k) earlier.Set(static_cast<int>(rng.UniformInt(g.size())), Cell::kOccupied);
      map.Reset(earlier);
      map.Reset(OccupiedOnly(truth));
      for (int k = 0; k < 40; ++k) {
        const Eigen::Vector2d p(g.origin.x() + rng.Uniform(0.0, g.width * g.resolution),
                                g.origin.y() + rng.Uniform(0.0, g.height * g.resolution));
        map.BeginReach();
        std::vector<int32_t> reached;
        map.Reach(p, &reached);
        const std::set<int32_t> lidar_free = LidarFreeCells(lidar, truth, p);
        ASSERT_EQ(GridIndices(map, reached), lidar_free) << "beams " << beams << " at "
                                                                                  << p.transpose();
        ASSERT_EQ(reached.size(), lidar_free.size());  // each cell once
        EXPECT_EQ(map.ReachesUnknown(p), !reached.empty());
        map.BeginRollout();
        EXPECT_EQ(map.Sense(p), static_cast<int>(reached.size()));
        EXPECT_EQ(map.Sense(p), 0);
        bool clear = true;
        for (int i = 0; i < g.size() && clear; ++i)
          clear = !(truth.IsOccupied(i) && (g.CellCenter(i) - p).norm() < 12.0);
        clear_checked += clear;
      }
      // Part of the area known: the gain counts only what the scan adds.
      OccupancyGrid partly = OccupiedOnly(truth);
      for (int i = 0; i < g.size(); i += 3)
        if (!truth.IsOccupied(i)) partly.Set(i, Cell::kFree);
      map.Reset(partly);
      const Eigen::Vector2d a = g.CellCenter(60, 50), b = g.CellCenter(66, 52);
      map.BeginRollout();
      const int first = map.Sense(a), second = map.Sense(b);
      std::set<int32_t> expected_a, expected_b;
      for (const int32_t c : LidarFreeCells(lidar, truth, a))
        if (!partly.IsKnown(c)) expected_a.insert(c);
      for (const int32_t c : LidarFreeCells(lidar, truth, b))
        if (!partly.IsKnown(c) && !expected_a.count(c)) expected_b.insert(c);
      EXPECT_EQ(first, static_cast<int>(expected_a.size()));
      EXPECT_EQ(second, static_cast<int>(expected_b.size()));
    }
  }
  EXPECT_GT(clear_checked, 100);  // the fast path was exercised
}

// Where every cell a scan could see is known in the base, it gains and reaches nothing (a
// shortcut by per-tile counts of unknown cells). Against the lidar across Resets that make
// a region known, move it, and leave part of it unknown again.
TEST(PredictedMap, ScansInKnownSpaceGainOnlyWhatIsUnknownAcrossResets) {
  const GridGeometry g = Geometry(120, 100, 0.5);
  Rng rng(43);
  OccupancyGrid truth(g, Cell::kFree);
  for (int k = 0; k < 10; ++k) truth.Set(static_cast<int>(rng.UniformInt(g.size())), Cell::kOccupied);
  const Lidar lidar({90, 8.0}, g);
  PredictedMap map(g, 90, 8.0);
  int nothing_to_see = 0, something_to_see = 0;
  // Known: a band of columns [x0, x1) that moves, grows and shrinks between Resets.
  for (const auto& [x0, x1] : std::vector<std::pair<int, int>>{{0, 70}, {20, 120}, {0, 120}, {50, 90}, {10, 60}}) {
    OccupancyGrid belief = OccupiedOnly(truth);
    for (int i = 0; i < g.size(); ++i) {
      const int x = i % g.width;
      if (x >= x0 && x < x1 && !truth.IsOccupied(i)) belief.Set(i, Cell::kFree);
    }
    map.Reset(belief);
    for (int k = 0; k < 40; ++k) {
      const Eigen::Vector2d p = g.CellCenter(x0 + static_cast<int>(rng.UniformInt(x1 - x0)),
                                             static_cast<int>(rng.UniformInt(g.height)));
      std::set<int32_t> expected;
      for (const int32_t c : LidarFreeCells(lidar, truth, p))
        if (!belief.IsKnown(c)) expected.insert(c);
      (expected.empty() ? nothing_to_see : something_to_see) += 1;
      map.BeginReach();
      std::vector<int32_t> reached;
      map.Reach(p, &reached);
      ASSERT_EQ(GridIndices(map, reached), expected) << "band " << x0 << ".." << x1 << " at " << p.transpose();
      EXPECT_EQ(map.ReachesUnknown(p), !expected.empty());
      map.BeginRollout();
      EXPECT_EQ(map.Sense(p), static_cast<int>(expected.size()));
    }
  }
  EXPECT_GT(nothing_to_see, 20);  // the shortcut was taken
  EXPECT_GT(something_to_see, 20);
}

TEST(PredictedMap, ResetReportsNewlyOccupiedCellsAndEpochsWrap) {
  const GridGeometry g = Geometry(20, 20);
  OccupancyGrid belief(g);
  belief.Set(5, Cell::kOccupied);
  PredictedMap map(g, 36, 3.0);
  map.Reset(belief);
  EXPECT_EQ(map.newly_occupied(), std::vector<int32_t>{5});
  belief.Set(7, Cell::kFree);
  map.Reset(belief);
  EXPECT_TRUE(map.newly_occupied().empty());
  belief.Set(7, Cell::kOccupied);
  belief.Set(300, Cell::kOccupied);
  map.Reset(belief);
  EXPECT_EQ(map.newly_occupied(), (std::vector<int32_t>{7, 300}));

  map.BeginRollout();
  const int first = map.Sense(g.CellCenter(10, 10));
  for (int i = 0; i < 70000; ++i) map.BeginRollout();  // past the 16-bit stamp range
  EXPECT_EQ(map.Sense(g.CellCenter(10, 10)), first);
  EXPECT_THROW(PredictedMap(g, 0, 3.0), std::invalid_argument);
  EXPECT_THROW(map.Reset(OccupancyGrid(Geometry(21, 20))), std::invalid_argument);
}

}  // namespace
}  // namespace dexplore
