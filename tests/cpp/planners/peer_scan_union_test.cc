#include "dexplore/planners/peer_scan_union.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "dexplore/common/rng.h"
#include "dexplore/planners/predicted_map.h"
#include "testing/grids.h"

namespace dexplore {
namespace {

// Property: after EnsureAround(box), a rollout sees a cell of the box as known
// exactly where the belief knows it or some active sensor's scan (Reach on the
// same base) reaches it. Random sensors that join, stay and leave over several
// syncs, obstacles that appear (shadowing kept scans), and boxes anywhere on the
// grid, the border included.
TEST(PeerScanUnion, MarksExactlyWhatTheActiveScansReach) {
  Rng rng(31);
  const GridGeometry g = fixtures::Geometry(90, 70, 0.5, {1.0, -2.0});
  int checked = 0, marked_cells = 0;
  for (int trial = 0; trial < 6; ++trial) {
    // Obstacles known, the rest unknown; free space is learned sync by sync.
    const OccupancyGrid truth = fixtures::RandomGrid(g, 0.02, rng);
    OccupancyGrid belief(g);
    for (int i = 0; i < g.size(); ++i)
      if (truth.IsOccupied(i)) belief.Set(i, Cell::kOccupied);
    PredictedMap map(g, 60, 6.0);
    PeerScanUnion scans;
    std::vector<int32_t> sensors;
    for (int sync = 0; sync < 8; ++sync) {
      // New obstacles, and the plans change: some sensors leave, others join.
      for (int k = 0; k < 3; ++k) belief.Set(static_cast<int>(rng.UniformInt(g.size())), Cell::kOccupied);
      for (int k = 0; k < g.size() / 40; ++k) {
        const int c = static_cast<int>(rng.UniformInt(g.size()));
        if (!belief.IsKnown(c)) belief.Set(c, Cell::kFree);
      }
      map.Reset(belief);
      std::vector<int32_t> kept;
      for (const int32_t s : sensors)
        if (rng.Uniform() < 0.6) kept.push_back(s);
      sensors = kept;
      const int joining = 5 + static_cast<int>(rng.UniformInt(20));
      for (int k = 0; k < joining; ++k) sensors.push_back(static_cast<int32_t>(rng.UniformInt(g.size())));
      if (trial == 0 && sync == 3) sensors.clear();  // no plans at all for one sync
      scans.Update(&map, sensors);
      for (int box = 0; box < 4; ++box) {
        const int x0 = static_cast<int>(rng.UniformInt(g.width)) - 5, y0 = static_cast<int>(rng.UniformInt(g.height)) - 5;
        const int x1 = x0 + static_cast<int>(rng.UniformInt(30)), y1 = y0 + static_cast<int>(rng.UniformInt(30));
        scans.EnsureAround(&map, x0, y0, x1, y1);
        // What the active scans reach, computed directly on the same base.
        std::vector<uint8_t> reached(static_cast<size_t>(g.size()), 0);
        std::vector<int32_t> cells;
        for (const int32_t s : sensors) {
          cells.clear();
          map.BeginReach();
          map.Reach(g.CellCenter(s), &cells);
          for (const int32_t id : cells) reached[static_cast<size_t>(map.GridIndexOf(id))] = 1;
        }
        map.BeginRollout();
        for (int y = std::max(y0, 0); y <= std::min(y1, g.height - 1); ++y)
          for (int x = std::max(x0, 0); x <= std::min(x1, g.width - 1); ++x) {
            const int i = g.Index(x, y);
            const bool expected = belief.IsKnown(i) || reached[static_cast<size_t>(i)] != 0;
            ASSERT_EQ(map.IsKnown(i), expected) << "trial " << trial << " sync " << sync << " cell " << x << "," << y;
            ++checked;
            marked_cells += !belief.IsKnown(i) && expected;
          }
      }
    }
  }
  EXPECT_GT(checked, 10000);
  EXPECT_GT(marked_cells, 1000);  // the scans marked something
}

}  // namespace
}  // namespace dexplore
