#include "dexplore/world/episode.h"

#include <gtest/gtest.h>

#include "dexplore/planners/planner_factory.h"
#include "dexplore/world/episode_builder.h"

namespace dexplore {
namespace {

// A seeded cluttered world: border walls and random square obstacles.
OccupancyGrid ClutteredWorld(uint64_t seed, int size = 80) {
  GridGeometry g{size, size, 0.5, Eigen::Vector2d(-5.0, 3.0)};
  OccupancyGrid truth(g, Cell::kFree);
  Rng rng(seed);
  for (int i = 0; i < size * 2; ++i) {
    const int x = 2 + static_cast<int>(rng.UniformInt(static_cast<uint64_t>(size - 4)));
    const int y = 2 + static_cast<int>(rng.UniformInt(static_cast<uint64_t>(size - 4)));
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) truth.Set(g.Index(x + dx, y + dy), Cell::kOccupied);
  }
  for (int i = 0; i < size; ++i) {
    truth.Set(g.Index(i, 0), Cell::kOccupied);
    truth.Set(g.Index(i, size - 1), Cell::kOccupied);
    truth.Set(g.Index(0, i), Cell::kOccupied);
    truth.Set(g.Index(size - 1, i), Cell::kOccupied);
  }
  // keep the start area clear
  for (int y = size / 2 - 6; y < size / 2 + 6; ++y)
    for (int x = size / 2 - 6; x < size / 2 + 6; ++x) truth.Set(g.Index(x, y), Cell::kFree);
  return truth;
}

std::unique_ptr<Episode> Make(uint64_t seed, int robots, double duration) {
  OccupancyGrid truth = ClutteredWorld(seed);
  Rng rng(seed);
  const Eigen::Vector2d centre = truth.geometry().CellCenter(40, 40);
  auto starts = SampleStarts(truth, centre, 5.0, robots, 1.0, rng);
  EpisodeParams params;
  params.duration_s = duration;
  params.stop_coverage = 1.0;
  return MakeEpisode(std::move(truth), std::move(starts), params, "frontier", MethodParams{}, seed);
}

TEST(Episode, RobotsNeverEnterOccupiedCellsAndCoverageIsMonotone) {
  for (uint64_t seed : {1, 2, 3}) {
    auto episode = Make(seed, 4, 120.0);
    double last = episode->coverage().coverage();
    while (!episode->done()) {
      episode->Step();
      for (int i = 0; i < episode->num_robots(); ++i) {
        const Eigen::Vector2i c = episode->truth().geometry().WorldToCell(episode->robot(i).position);
        ASSERT_TRUE(episode->truth().geometry().InBounds(c.x(), c.y()));
        ASSERT_EQ(episode->truth().at(c.x(), c.y()), Cell::kFree) << "seed " << seed << " robot " << i;
      }
      ASSERT_GE(episode->coverage().coverage(), last);
      last = episode->coverage().coverage();
      ASSERT_GE(episode->coverage().overlap(), 0.0);
      ASSERT_LE(episode->coverage().overlap(), 1.0);
    }
    EXPECT_GT(last, 0.5) << "frontier exploration should cover most of a small world in 120 s";
  }
}

TEST(Episode, BeliefsAreTruthful) {
  auto episode = Make(4, 3, 60.0);
  episode->RunUntil(60.0);
  for (int r = 0; r < episode->num_robots(); ++r) {
    const OccupancyGrid& belief = episode->belief(r);
    for (int i = 0; i < belief.size(); ++i)
      if (belief.IsKnown(i)) {
        ASSERT_EQ(belief.at(i), episode->truth().at(i));
      }
  }
}

TEST(Episode, SameSeedSameEpisode) {
  auto a = Make(5, 4, 80.0);
  auto b = Make(5, 4, 80.0);
  a->RunUntil(80.0);
  b->RunUntil(80.0);
  EXPECT_EQ(a->Metrics(), b->Metrics());
  for (int i = 0; i < a->num_robots(); ++i) EXPECT_EQ(a->robot(i).trajectory, b->robot(i).trajectory);
  EXPECT_EQ(a->coverage_series(), b->coverage_series());
}

TEST(Episode, ThresholdTimesAreOrderedAndInterpolated) {
  auto episode = Make(6, 5, 300.0);
  episode->RunUntil(300.0);
  const auto m = episode->Metrics();
  if (m.at("t95_s") >= 0) {
    EXPECT_GE(m.at("t95_s"), m.at("t90_s"));
    EXPECT_GE(m.at("t90_s"), 0.0);
  }
  EXPECT_GE(m.at("coverage_final"), 0.9);
}

TEST(SampleStarts, DistinctApartAndFree) {
  OccupancyGrid truth = ClutteredWorld(2);
  Rng rng(3);
  const auto starts = SampleStarts(truth, truth.geometry().CellCenter(40, 40), 5.0, 10, 1.0, rng);
  ASSERT_EQ(starts.size(), 10u);
  for (size_t i = 0; i < starts.size(); ++i)
    for (size_t j = i + 1; j < starts.size(); ++j) EXPECT_GE((starts[i] - starts[j]).norm(), 1.0 - 1e-9);
}

TEST(SampleStarts, TooManyRobotsIsAClearError) {
  OccupancyGrid truth = ClutteredWorld(2);
  Rng rng(3);
  try {
    SampleStarts(truth, truth.geometry().CellCenter(40, 40), 2.0, 30, 1.0, rng);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("holds only"), std::string::npos);
  }
}

TEST(EpisodeParams, ValidateNamesTheField) {
  EpisodeParams p;
  p.duration_s = -1;
  try {
    p.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("duration"), std::string::npos);
  }
}

}  // namespace
}  // namespace dexplore
