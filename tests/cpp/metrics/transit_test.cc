#include "dexplore/metrics/transit.h"

#include <gtest/gtest.h>

#include <cmath>

#include "testing/grids.h"

namespace dexplore {
namespace {

// The exact transform against brute force, with and without the outside as a source.
TEST(Transit, SquaredDistancesAreExact) {
  const GridGeometry g = fixtures::Geometry(23, 17, 1.0);
  Rng rng(5);
  std::vector<uint8_t> source(static_cast<size_t>(g.size()));
  for (auto& s : source) s = rng.Uniform() < 0.03;
  for (const bool outside : {false, true}) {
    const std::vector<double> d = SquaredDistanceToSources(g, source, outside);
    for (int y = 0; y < g.height; ++y)
      for (int x = 0; x < g.width; ++x) {
        double best = 1e20;
        for (int v = 0; v < g.height; ++v)
          for (int u = 0; u < g.width; ++u)
            if (source[static_cast<size_t>(g.Index(u, v))]) best = std::min(best, double((x - u) * (x - u) + (y - v) * (y - v)));
        if (outside) {
          const double edge = std::min({x + 1, y + 1, g.width - x, g.height - y});
          best = std::min(best, edge * edge);
        }
        ASSERT_EQ(d[static_cast<size_t>(g.Index(x, y))], best) << x << ", " << y << " outside " << outside;
      }
  }
  EXPECT_GE(SquaredDistanceToSources(g, std::vector<uint8_t>(static_cast<size_t>(g.size()), 0), false)[0], 1e19);
}

// Two 6 x 6 m rooms joined by a 2 m wide, 6 m long corridor (walls 0.5 m), at two
// cell sizes: the corridor is transit, the rooms are not (but for their corners,
// which no 3 m disc reaches), and the shares agree across cell sizes.
TEST(Transit, CorridorsAreTransitRoomsAreNotAtAnyCellSize) {
  double corridor_share[2];
  int k = 0;
  for (const double res : {0.25, 0.1}) {
    const int w = static_cast<int>(std::lround(19.0 / res)), h = static_cast<int>(std::lround(7.0 / res));
    OccupancyGrid t(fixtures::Geometry(w, h, res), Cell::kOccupied);
    const auto free_box = [&](double x0, double y0, double x1, double y1) {
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const Eigen::Vector2d c = t.geometry().CellCenter(x, y);
          if (c.x() > x0 && c.x() < x1 && c.y() > y0 && c.y() < y1) t.Set(t.geometry().Index(x, y), Cell::kFree);
        }
    };
    free_box(0.5, 0.5, 6.5, 6.5);    // room A
    free_box(6.5, 2.5, 12.5, 4.5);   // corridor, 2 m wide
    free_box(12.5, 0.5, 18.5, 6.5);  // room B
    const std::vector<uint8_t> transit = TransitCells(t);
    const auto at = [&](double x, double y) { return transit[static_cast<size_t>(t.geometry().Index(
                                                  static_cast<int>(x / res), static_cast<int>(y / res)))]; };
    EXPECT_EQ(at(9.5, 3.5), 1) << "mid-corridor";
    EXPECT_EQ(at(7.0, 2.7), 1) << "corridor edge";
    EXPECT_EQ(at(3.5, 3.5), 0) << "room centre";
    EXPECT_EQ(at(1.0, 3.5), 0) << "room wall side";
    EXPECT_EQ(at(15.5, 6.2), 0) << "room B, near its wall";
    EXPECT_EQ(at(0.6, 0.6), 1) << "a room's very corner: no 3 m disc reaches it";
    int corridor = 0, corridor_transit = 0;
    for (int i = 0; i < t.size(); ++i) {
      const Eigen::Vector2d c = t.geometry().CellCenter(i);
      if (transit[static_cast<size_t>(i)]) {
        EXPECT_EQ(t.at(i), Cell::kFree);
      }
      if (t.at(i) == Cell::kFree && c.x() > 7.0 && c.x() < 12.0) {
        ++corridor;
        corridor_transit += transit[static_cast<size_t>(i)];
      }
    }
    corridor_share[k++] = double(corridor_transit) / corridor;
  }
  EXPECT_EQ(corridor_share[0], 1.0);
  EXPECT_EQ(corridor_share[1], 1.0);
  // A 4 m corridor is not transit: a 3 m disc fits.
  OccupancyGrid wide(fixtures::Geometry(80, 40, 0.25), Cell::kOccupied);
  for (int y = 10; y < 26; ++y)
    for (int x = 0; x < 80; ++x) wide.Set(wide.geometry().Index(x, y), Cell::kFree);
  const std::vector<uint8_t> none = TransitCells(wide);
  EXPECT_EQ(none[static_cast<size_t>(wide.geometry().Index(40, 18))], 0);
}

}  // namespace
}  // namespace dexplore
