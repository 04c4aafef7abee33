#include "dexplore/sensing/scan_insertion.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "dexplore/common/rng.h"
#include "dexplore/sensing/lidar.h"
#include "testing/grids.h"

namespace dexplore {
namespace {

GridGeometry OffsetGeometry(int w, int h, double res) { return fixtures::Geometry(w, h, res, {-3.0, 2.0}); }

OccupancyGrid RandomTruth(Rng& rng, double density) { return fixtures::RandomGrid(OffsetGeometry(60, 50, 0.5), density, rng); }

TEST(ScanInsertion, SingleBeamFreesUpToTheHitAndMarksTheHitCell) {
  OccupancyGrid belief(OffsetGeometry(20, 5, 1.0));
  const float range = 4.5f;
  RangeScan scan;
  scan.origin = belief.geometry().CellCenter(2, 2);  // x = -0.5
  scan.range_max = 8.0;
  scan.ranges = &range;
  scan.num_ranges = 1;
  const ScanInsertStats stats = InsertScan(scan, &belief);
  EXPECT_EQ(stats.beams_used, 1);
  // Cells 2..6 along the row are crossed before 4.5 m; the end point lies in cell 7.
  for (int ix = 2; ix <= 6; ++ix) EXPECT_EQ(belief.at(ix, 2), Cell::kFree) << ix;
  EXPECT_EQ(belief.at(7, 2), Cell::kOccupied);
  EXPECT_EQ(belief.at(8, 2), Cell::kUnknown);
  EXPECT_EQ(belief.at(1, 2), Cell::kUnknown);
  EXPECT_EQ(stats.newly_known, 6);
}

TEST(ScanInsertion, InvalidAndNoReturnReadings) {
  OccupancyGrid belief(OffsetGeometry(30, 5, 1.0));
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float ranges[4] = {inf, nan, 0.05f, -1.0f};
  RangeScan scan;
  scan.origin = belief.geometry().CellCenter(2, 2);
  scan.angle_increment = 0.0;  // every beam along +x
  scan.range_min = 0.1;
  scan.range_max = 6.0;
  scan.ranges = ranges;
  scan.num_ranges = 4;
  const ScanInsertStats stats = InsertScan(scan, &belief);
  EXPECT_EQ(stats.beams_used, 1);
  EXPECT_EQ(stats.beams_skipped, 3);
  for (int ix = 2; ix <= 8; ++ix) EXPECT_EQ(belief.at(ix, 2), Cell::kFree) << ix;  // up to 6 m from the centre
  EXPECT_EQ(belief.at(9, 2), Cell::kUnknown);
  EXPECT_EQ(belief.known_count(), 7);
}

TEST(ScanInsertion, AnyFiniteRangeMaxIsSafeAndBeyondTheGridChangesNothing) {
  // A range_max of FLT_MAX or DBL_MAX (a hostile or broken sender) once overflowed an int cast. Any
  // range longer than the grid's diagonal marks what a range just past it marks: the beams leave the grid.
  Rng rng(7);
  const OccupancyGrid truth = RandomTruth(rng, 0.05);
  const GridGeometry& g = truth.geometry();
  std::vector<float> ranges(64);
  for (size_t i = 0; i < ranges.size(); ++i)
    ranges[i] = i % 3 == 0 ? std::numeric_limits<float>::infinity() : i % 3 == 1 ? 3.0f : 1e30f;
  RangeScan scan;
  scan.origin = g.CellCenter(30, 25);
  scan.angle_increment = 2.0 * M_PI / static_cast<double>(ranges.size());
  scan.ranges = ranges.data();
  scan.num_ranges = ranges.size();
  const double diagonal_m = std::hypot(g.width, g.height) * g.resolution;
  scan.range_max = diagonal_m + 1.0;
  OccupancyGrid reference(g);
  const ScanInsertStats expected = InsertScan(scan, &reference);
  ASSERT_GT(expected.newly_known, 100);
  for (const double range_max : {1e6, 3e38, static_cast<double>(std::numeric_limits<float>::max()),
                                 std::numeric_limits<double>::max()}) {
    scan.range_max = range_max;
    OccupancyGrid belief(g);
    const ScanInsertStats stats = InsertScan(scan, &belief);
    EXPECT_EQ(stats.newly_known, expected.newly_known) << range_max;
    EXPECT_EQ(stats.beams_used, expected.beams_used) << range_max;
    EXPECT_TRUE(belief.cells() == reference.cells()) << range_max;
  }
}

TEST(ScanInsertion, SensorOutsideTheGridOrNonFiniteObservesNothing) {
  OccupancyGrid belief(OffsetGeometry(10, 10, 1.0));
  const float range = 3.0f;
  RangeScan scan;
  scan.origin = Eigen::Vector2d(-100.0, 0.0);
  scan.ranges = &range;
  scan.num_ranges = 1;
  EXPECT_EQ(InsertScan(scan, &belief).beams_skipped, 1);
  scan.origin = belief.geometry().CellCenter(5, 5);
  scan.yaw = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(InsertScan(scan, &belief).beams_skipped, 1);
  EXPECT_EQ(belief.known_count(), 0);
  EXPECT_THROW(InsertScan(scan, nullptr), std::invalid_argument);
  scan.ranges = nullptr;
  EXPECT_THROW(InsertScan(scan, &belief), std::invalid_argument);
}

TEST(ScanInsertion, NeverContradictsTheTruthAndMatchesLidarScan) {
  // (also with float-rounded beam angles)
  // Ranges from Lidar::Ranges (measured from the sensor cell's centre) inserted
  // from that centre: every cell marked is marked truthfully, and almost every
  // cell Lidar::Scan observes is observed with the same state.
  Rng rng(42);
  int64_t compared = 0, agreed = 0, extra = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const OccupancyGrid truth = RandomTruth(rng, trial % 3 == 0 ? 0.02 : 0.1);
    const GridGeometry& g = truth.geometry();
    int cell;
    do cell = static_cast<int>(rng.UniformInt(static_cast<uint64_t>(truth.size())));
    while (truth.IsOccupied(cell));
    const Eigen::Vector2d centre = g.CellCenter(cell);
    const Lidar lidar(LidarParams{360, 8.0}, g);
    std::vector<double> ranges;
    lidar.Ranges(truth, centre, &ranges);
    std::vector<float> rf(ranges.begin(), ranges.end());
    RangeScan scan;
    scan.origin = centre;
    // Every other trial with the increment rounded to float, as a LaserScan carries it.
    scan.angle_increment = trial % 2 ? static_cast<double>(static_cast<float>(2.0 * M_PI / 360.0)) : 2.0 * M_PI / 360.0;
    scan.range_max = 8.0;
    scan.ranges = rf.data();
    scan.num_ranges = rf.size();
    OccupancyGrid inserted(g), reference(g);
    std::vector<int32_t> changed;
    const ScanInsertStats stats = InsertScan(scan, &inserted, &changed);
    lidar.Scan(truth, centre, &reference);
    EXPECT_EQ(stats.newly_known, inserted.known_count());
    EXPECT_EQ(static_cast<int64_t>(changed.size()), stats.changed);
    for (int i = 0; i < truth.size(); ++i) {
      if (inserted.IsKnown(i)) {
        ASSERT_EQ(inserted.at(i), truth.at(i)) << "trial " << trial << " cell " << i;
        if (!reference.IsKnown(i)) ++extra;
      }
      if (reference.IsKnown(i)) {
        ++compared;
        agreed += inserted.at(i) == reference.at(i);
      }
    }
  }
  EXPECT_GT(compared, 10000);
  EXPECT_GE(static_cast<double>(agreed), 0.999 * static_cast<double>(compared));
  EXPECT_LE(static_cast<double>(extra), 0.001 * static_cast<double>(compared));
}

// Observe() is a join (unknown < free < occupied), so inserting into a belief
// equals that belief joined cell by cell with the same scan inserted into an
// empty map. Beliefs known all around the sensor (where beams without a return
// are not walked), partly known and unknown; readings that hit, miss and are invalid.
TEST(ScanInsertion, IntoAKnownBeliefIsTheJoinWithTheScanAlone) {
  Rng rng(7);
  int known_around = 0;
  for (int trial = 0; trial < 90; ++trial) {
    const OccupancyGrid truth = RandomTruth(rng, trial % 3 == 0 ? 0.01 : 0.08);
    const GridGeometry& g = truth.geometry();
    int cell;
    do cell = static_cast<int>(rng.UniformInt(static_cast<uint64_t>(truth.size())));
    while (truth.IsOccupied(cell));
    // Off the cell centre, as a robot's scan.
    const Eigen::Vector2d origin = g.CellCenter(cell) + Eigen::Vector2d(rng.Uniform(-0.2, 0.2), rng.Uniform(-0.2, 0.2));
    const Lidar lidar(LidarParams{360, 8.0}, g);
    std::vector<double> ranges;
    lidar.Ranges(truth, origin, &ranges);
    std::vector<float> rf(ranges.begin(), ranges.end());
    for (float& r : rf)
      if (rng.Uniform() < 0.02) r = std::numeric_limits<float>::quiet_NaN();
    RangeScan scan;
    scan.origin = origin;
    scan.range_max = 8.0;
    scan.ranges = rf.data();
    scan.num_ranges = rf.size();
    // The prior belief: every cell known (free or occupied at random, not the
    // truth), two thirds of them, none, or all but those beyond 12 cells (6 m,
    // short of the 8 m range) from the sensor.
    OccupancyGrid prior(g);
    const int kind = trial % 4;
    const double known_share = kind == 0 || kind == 3 ? 1.0 : (kind == 1 ? 0.67 : 0.0);
    const Eigen::Vector2i c = g.WorldToCell(origin);
    for (int i = 0; i < prior.size(); ++i) {
      const int dx = i % g.width - c.x(), dy = i / g.width - c.y();
      if (kind == 3 && std::max(std::abs(dx), std::abs(dy)) > 12) continue;
      if (rng.Uniform() < known_share) prior.Observe(i, rng.Uniform() < 0.1 ? Cell::kOccupied : Cell::kFree);
    }
    known_around += kind == 0;
    OccupancyGrid alone(g), inserted = prior;
    const ScanInsertStats alone_stats = InsertScan(scan, &alone);
    std::vector<int32_t> changed;
    const ScanInsertStats stats = InsertScan(scan, &inserted, &changed);
    EXPECT_EQ(stats.beams_used, alone_stats.beams_used);
    EXPECT_EQ(stats.beams_skipped, alone_stats.beams_skipped);
    std::vector<int32_t> differ;
    int64_t newly = 0;
    for (int i = 0; i < g.size(); ++i) {
      const Cell expected = std::max(prior.at(i), alone.at(i));
      ASSERT_EQ(inserted.at(i), expected) << "trial " << trial << " cell " << i;
      if (inserted.at(i) != prior.at(i)) differ.push_back(i);
      newly += !prior.IsKnown(i) && inserted.IsKnown(i);
    }
    // A cell may change twice (unknown, free, occupied): `changed` lists each change.
    EXPECT_EQ(stats.changed, static_cast<int64_t>(changed.size()));
    std::sort(changed.begin(), changed.end());
    changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
    EXPECT_EQ(changed, differ);
    EXPECT_EQ(stats.newly_known, newly);
  }
  EXPECT_GT(known_around, 20);
}

// A beam at exactly 45 degrees passes a cell corner every cell: both side
// cells and the diagonal cell after them are crossed (GridTraversal's rule).
// A reading that ends on a corner marks nothing occupied: the sender's beam
// may have stopped at either side cell or at the diagonal one.
TEST(ScanInsertion, DiagonalBeamThroughCorners) {
  const OccupancyGrid empty = fixtures::FromAscii(std::vector<std::string>(8, "........"));
  const GridGeometry& g = empty.geometry();
  RangeScan scan;
  scan.origin = g.CellCenter(1, 1);
  scan.yaw = M_PI / 4;
  scan.range_max = 3.0;
  scan.num_ranges = 1;
  const float no_return = 3.0f;  // from (1.5, 1.5): corners at 0.71 and 2.12 m, the next at 3.54 m
  scan.ranges = &no_return;
  OccupancyGrid belief(g);
  InsertScan(scan, &belief);
  EXPECT_EQ(fixtures::ToAscii(belief),
            "????????\n"
            "????????\n"
            "????????\n"
            "????????\n"
            "??..????\n"
            "?...????\n"
            "?..?????\n"
            "????????\n");

  // A hit exactly at the corner (4, 4): the cells before it are free, nothing is occupied.
  scan.range_max = 8.0;
  const float at_corner = static_cast<float>(2.5 * std::sqrt(2.0));
  scan.ranges = &at_corner;
  OccupancyGrid hit(g);
  InsertScan(scan, &hit);
  EXPECT_EQ(fixtures::ToAscii(hit),
            "????????\n"
            "????????\n"
            "????????\n"
            "????????\n"
            "??..????\n"
            "?...????\n"
            "?..?????\n"
            "????????\n");
  // Past the corner: the diagonal cell (4, 4) is the hit.
  const float past = static_cast<float>(2.5 * std::sqrt(2.0) + 0.3);
  scan.ranges = &past;
  OccupancyGrid beyond(g);
  InsertScan(scan, &beyond);
  EXPECT_EQ(beyond.at(4, 3), Cell::kFree);
  EXPECT_EQ(beyond.at(3, 4), Cell::kFree);
  EXPECT_EQ(beyond.at(4, 4), Cell::kOccupied);
}

TEST(ScanInsertion, ObservationsAreConservative) {
  OccupancyGrid belief(OffsetGeometry(20, 5, 1.0));
  const float near = 2.2f, far = 8.0f;
  RangeScan scan;
  scan.origin = belief.geometry().CellCenter(2, 2);
  scan.range_max = 10.0;
  scan.num_ranges = 1;
  scan.ranges = &near;
  InsertScan(scan, &belief);
  ASSERT_EQ(belief.at(4, 2), Cell::kOccupied);
  scan.ranges = &far;  // a later beam through the same cell does not clear it
  std::vector<int32_t> changed;
  const ScanInsertStats stats = InsertScan(scan, &belief, &changed);
  EXPECT_EQ(belief.at(4, 2), Cell::kOccupied);
  EXPECT_EQ(belief.at(10, 2), Cell::kOccupied);
  EXPECT_EQ(stats.changed, static_cast<int64_t>(changed.size()));
  for (int32_t c : changed) EXPECT_NE(c, belief.geometry().Index(4, 2));
}

}  // namespace
}  // namespace dexplore
