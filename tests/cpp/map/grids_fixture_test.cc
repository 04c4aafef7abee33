// The shared test fixtures of tests/cpp/testing/grids.h draw what they say.
#include <gtest/gtest.h>

#include <stdexcept>

#include "testing/grids.h"

namespace dexplore {
namespace {

TEST(GridsFixture, AsciiRowsRunTopToBottom) {
  const OccupancyGrid grid = fixtures::FromAscii({"#..", ".#?"}, 0.5, {1.0, -2.0});
  ASSERT_EQ(grid.width(), 3);
  ASSERT_EQ(grid.height(), 2);
  EXPECT_EQ(grid.resolution(), 0.5);
  EXPECT_EQ(grid.geometry().origin, Eigen::Vector2d(1.0, -2.0));
  EXPECT_EQ(grid.at(0, 1), Cell::kOccupied);  // top-left
  EXPECT_EQ(grid.at(1, 0), Cell::kOccupied);
  EXPECT_EQ(grid.at(2, 0), Cell::kUnknown);
  EXPECT_EQ(grid.at(0, 0), Cell::kFree);
  EXPECT_EQ(grid.known_count(), 5);
  EXPECT_EQ(fixtures::ToAscii(grid), "#..\n.#?\n");
  EXPECT_THROW(fixtures::FromAscii({"#..", ".#"}), std::invalid_argument);
  EXPECT_THROW(fixtures::FromAscii({"#x"}), std::invalid_argument);
  EXPECT_THROW(fixtures::FromAscii({}), std::invalid_argument);
}

TEST(GridsFixture, StandardLayouts) {
  const OccupancyGrid box = fixtures::WalledBox(fixtures::Geometry(4, 3), Cell::kUnknown);
  EXPECT_EQ(fixtures::ToAscii(box), "####\n#??#\n####\n");
  EXPECT_EQ(fixtures::ToAscii(fixtures::FillUnknown(box, Cell::kFree)), "####\n#..#\n####\n");
  Rng rng(1);
  const OccupancyGrid random = fixtures::RandomGrid(fixtures::Geometry(50, 40, 0.1), 0.25, rng);
  EXPECT_EQ(random.known_count(), random.size());
  int occupied = 0;
  for (int i = 0; i < random.size(); ++i) occupied += random.IsOccupied(i);
  EXPECT_NEAR(occupied, 0.25 * random.size(), 100);
}

}  // namespace
}  // namespace dexplore
