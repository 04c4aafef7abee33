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
  // One robot fits in a square smaller than a diameter: said in the singular.
  try {
    SampleStarts(truth, truth.geometry().CellCenter(40, 40), 0.9, 3, 1.0, rng);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("holds only 1 robot but 3 were asked for"), std::string::npos) << e.what();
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

// The cluttered world at 0.1 m cells (each 0.5 m cell becomes 5 x 5).
OccupancyGrid FineWorld(uint64_t seed) {
  const OccupancyGrid coarse = ClutteredWorld(seed);
  const GridGeometry& c = coarse.geometry();
  GridGeometry g{c.width * 5, c.height * 5, 0.1, c.origin};
  OccupancyGrid fine(g, Cell::kFree);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) fine.Set(g.Index(x, y), coarse.at(x / 5, y / 5));
  return fine;
}

// Knowledge, counted the slow way: explorable truth cells whose centre lies in a belief cell
// the robot knows, over all explorable truth cells.
double KnowledgeByHand(const Episode& episode, int robot) {
  const OccupancyGrid& truth = episode.truth();
  const OccupancyGrid& belief = episode.belief(robot);
  const std::vector<uint8_t>& explorable = episode.coverage().explorable();
  int64_t known = 0, total = 0;
  for (int i = 0; i < truth.size(); ++i) {
    if (!explorable[static_cast<size_t>(i)]) continue;
    ++total;
    const Eigen::Vector2i c = belief.geometry().WorldToCell(truth.geometry().CellCenter(i));
    if (belief.IsKnown(belief.geometry().Index(c.x(), c.y()))) ++known;
  }
  return static_cast<double>(known) / static_cast<double>(total);
}

TEST(Episode, KnowledgeCountsTheExplorableTruthCellsOfEveryKnownBeliefCell) {
  // Planning at the truth's resolution (one truth cell a belief cell), at 0.5 m (25) and at
  // 2 m (400, more than a byte holds): the sampled knowledge is the count by hand, exactly.
  for (const double planning : {0.1, 0.5, 2.0}) {
    OccupancyGrid truth = FineWorld(3);
    Rng rng(3);
    auto starts = SampleStarts(truth, truth.geometry().CellCenter(200, 200), 5.0, 3, 1.0, rng);
    EpisodeParams params;
    params.duration_s = 40.0;
    params.stop_coverage = 1.0;
    params.planning_resolution_m = planning;
    params.sample_period_s = params.dt_s;  // a sample after every step
    auto episode = MakeEpisode(truth, starts, params, "frontier", MethodParams{}, 3);
    for (const double until : {2.0, 20.0, 40.0}) {
      episode->RunUntil(until);
      for (int i = 0; i < episode->num_robots(); ++i) {
        const double sampled = episode->knowledge_series()[static_cast<size_t>(i)].back();
        EXPECT_GT(sampled, 0.0) << "planning " << planning << " m, t " << until << " s, robot " << i;
        EXPECT_EQ(sampled, KnowledgeByHand(*episode, i))
            << "planning " << planning << " m, t " << until << " s, robot " << i;
      }
    }
  }
}

TEST(Episode, PlansAtThePlanningResolutionWhileCoverageStaysOnTheTruth) {
  OccupancyGrid truth = FineWorld(2);
  Rng rng(2);
  const Eigen::Vector2d centre = truth.geometry().CellCenter(200, 200);
  auto starts = SampleStarts(truth, centre, 5.0, 3, 1.0, rng);
  EpisodeParams params;
  params.duration_s = 120.0;
  params.stop_coverage = 1.0;
  auto episode = MakeEpisode(truth, starts, params, "frontier", MethodParams{}, 2);
  // Automatic: half the 1 m diameter.
  EXPECT_DOUBLE_EQ(episode->belief_geometry().resolution, 0.5);
  EXPECT_EQ(episode->belief_geometry().width, 80);
  EXPECT_EQ(episode->belief(0).geometry(), episode->belief_geometry());
  EXPECT_EQ(episode->truth().geometry().resolution, 0.1);
  episode->RunUntil(120.0);
  const auto m = episode->Metrics();
  EXPECT_EQ(m.at("explorable_cells"), static_cast<double>(episode->coverage().explorable_count()));
  EXPECT_GT(m.at("coverage_final"), 0.5);
  // Coverage counts truth cells a beam crossed; a robot's knowledge counts the
  // truth cells whose belief cell it knows: with 25 truth cells per belief
  // cell, knowledge of a robot that saw everything it knows is close to coverage.
  EXPECT_GT(m.at("knowledge_mean"), 0.3);
  EXPECT_LE(m.at("knowledge_mean"), 1.0);
  for (int i = 0; i < episode->num_robots(); ++i) {
    const Eigen::Vector2i c = truth.geometry().WorldToCell(episode->robot(i).position);
    EXPECT_EQ(truth.at(c.x(), c.y()), Cell::kFree);
  }
  // An explicit resolution finer than the truth is an error naming the key.
  params.planning_resolution_m = 0.05;
  try {
    MakeEpisode(truth, starts, params, "frontier", MethodParams{}, 2);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("planning_resolution_m"), std::string::npos);
  }
}

TEST(Episode, SameResolutionBeliefsKeepTheTruthGeometry) {
  auto episode = Make(1, 2, 10.0);
  EXPECT_EQ(episode->belief_geometry(), episode->truth().geometry());
}

TEST(Episode, DmceGlobalMergesEveryMapWhileDmceGlobalPlansMergesOnlyInRange) {
  OccupancyGrid truth = ClutteredWorld(3);
  const GridGeometry& g = truth.geometry();
  // Two robots far apart, behind walls: no radio link.
  std::vector<Eigen::Vector2d> starts{g.CellCenter(5, 5), g.CellCenter(74, 74)};
  for (const auto& s : starts) {
    const Eigen::Vector2i c = g.WorldToCell(s);
    for (int dy = -2; dy <= 2; ++dy)
      for (int dx = -2; dx <= 2; ++dx) truth.Set(g.Index(c.x() + dx, c.y() + dy), Cell::kFree);
  }
  EpisodeParams params;
  params.duration_s = 3.0;
  params.radio.range_m = 5.0;
  for (const char* method : {"dmce-global", "dmce-global-plans"}) {
    auto episode = MakeEpisode(truth, starts, params, method, MethodParams{}, 3);
    episode->RunUntil(3.0);
    const bool global = std::string(method) == "dmce-global";
    // Each robot knows the other's start surroundings only through a merge.
    const Eigen::Vector2i c0 = g.WorldToCell(starts[0]), c1 = g.WorldToCell(starts[1]);
    EXPECT_EQ(episode->belief(0).IsKnown(g.Index(c1.x(), c1.y())), global) << method;
    EXPECT_EQ(episode->belief(1).IsKnown(g.Index(c0.x(), c0.y())), global) << method;
  }
}

// A TurtleBot3 team in the cluttered world scaled to 0.1 m cells (8 x 8 m).
EpisodeParams RealisticParams() {
  EpisodeParams params;
  params.duration_s = 60.0;
  params.stop_coverage = 1.0;
  params.robot.speed_mps = 0.22;
  params.robot.diameter_m = 0.21;
  params.robot.lidar.range_m = 1.5;
  params.robot.lidar.rate_hz = 5.0;
  params.robot.lidar.range_min_m = 0.12;
  params.base.max_angular_speed_rps = 2.84;
  params.base.max_linear_accel_mps2 = 2.5;
  params.base.max_angular_accel_rps2 = 3.2;
  return params;
}

std::unique_ptr<Episode> MakeRealistic(uint64_t seed, const EpisodeParams& params, const std::string& method = "frontier") {
  OccupancyGrid coarse = ClutteredWorld(seed);
  GridGeometry g = coarse.geometry();
  g.resolution = 0.1;
  OccupancyGrid truth(g);
  for (int i = 0; i < g.size(); ++i) truth.Set(i, coarse.at(i));
  Rng rng(seed);
  auto starts = SampleStarts(truth, g.CellCenter(40, 40), 1.0, 3, 0.21, rng);
  return MakeEpisode(std::move(truth), std::move(starts), params, method, MethodParams{}, seed);
}

TEST(Episode, RealisticRobotsStayOnFreeCellsAndMapTruthfullyWithoutDrift) {
  auto episode = MakeRealistic(2, RealisticParams());
  double turned = 0.0;
  while (!episode->done()) {
    const double before = episode->robot(0).heading_rad;
    episode->Step();
    turned = std::max(turned, std::fabs(WrapAngle(episode->robot(0).heading_rad - before)));
    for (int i = 0; i < episode->num_robots(); ++i) {
      const Eigen::Vector2i c = episode->truth().geometry().WorldToCell(episode->robot(i).position);
      ASSERT_EQ(episode->truth().at(c.x(), c.y()), Cell::kFree);
      ASSERT_EQ(episode->robot(i).motion.estimate.position, episode->robot(i).position);  // no drift
    }
  }
  EXPECT_LE(turned, 2.84 * 0.1 + 1e-9);  // turning takes time
  const auto m = episode->Metrics();
  EXPECT_GT(m.at("coverage_final"), 0.2);
  EXPECT_LT(m.at("map_error"), 0.01);  // the belief agrees with the truth
}

TEST(Episode, DriftMisplacesTheMapAndNoiseIsSeeded) {
  EpisodeParams params = RealisticParams();
  params.localization.odom_distance_noise = 0.05;
  params.localization.odom_heading_drift = 0.05;
  params.localization.odom_turn_noise = 0.05;
  params.robot.lidar.noise_sigma_m = 0.02;
  params.robot.lidar.dropout = 0.05;
  params.robot.lidar.motion_distortion = true;
  auto a = MakeRealistic(2, params), b = MakeRealistic(2, params);
  a->RunUntil(60.0);
  b->RunUntil(60.0);
  EXPECT_EQ(a->Metrics(), b->Metrics());  // same seed, same episode
  double error = 0.0;
  for (int i = 0; i < a->num_robots(); ++i)
    error = std::max(error, (a->robot(i).motion.estimate.position - a->robot(i).position).norm());
  EXPECT_GT(error, 0.02);
  auto ideal = MakeRealistic(2, RealisticParams());
  ideal->RunUntil(60.0);
  EXPECT_GT(a->Metrics().at("map_error"), ideal->Metrics().at("map_error"));
  // A correction every 5 s with no residual: the estimate is the truth again after it.
  params.localization.correction_period_s = 5.0;
  auto corrected = MakeRealistic(2, params);
  corrected->RunUntil(10.0);
  for (int i = 0; i < corrected->num_robots(); ++i)
    EXPECT_LT((corrected->robot(i).motion.estimate.position - corrected->robot(i).position).norm(), 0.01);
}

TEST(EpisodeParams, MotionDistortionNeedsAScanRate) {
  EpisodeParams params;
  params.robot.lidar.motion_distortion = true;
  EXPECT_THROW(params.Validate(), std::invalid_argument);
  params.robot.lidar.rate_hz = 5.0;
  EXPECT_NO_THROW(params.Validate());
}

}  // namespace
}  // namespace dexplore
