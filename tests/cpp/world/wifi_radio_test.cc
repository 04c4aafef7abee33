// IndoorWifiRadio: routing by the link budget, its draws, Gilbert-Elliott
// bursts, and episodes that stay the same on any thread count.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "dexplore/world/episode.h"
#include "dexplore/world/episode_builder.h"
#include "dexplore/world/radio_model.h"
#include "dexplore/world/tick_pool.h"

namespace dexplore {
namespace {

RadioParams Wifi() {
  RadioParams p;
  p.model = kWifiRadio;
  return p;
}

// 300 m x 10 m at 1 m, a wall (full height) at x = 20.
OccupancyGrid Corridor() {
  GridGeometry g{300, 10, 1.0, Eigen::Vector2d(0.0, 0.0)};
  OccupancyGrid truth(g, Cell::kFree);
  for (int y = 0; y < 10; ++y) truth.Set(g.Index(20, y), Cell::kOccupied);
  return truth;
}

TEST(IndoorWifiRadio, MakeRadioPicksTheModelAndNamesAnUnknownOne) {
  RadioParams params;
  EXPECT_NE(dynamic_cast<const LineOfSightRadio*>(MakeRadio(params, false, false).get()), nullptr);
  EXPECT_NE(dynamic_cast<const IndoorWifiRadio*>(MakeRadio(Wifi(), false, false).get()), nullptr);
  params.model = "wlan";
  try {
    MakeRadio(params, false, false);
    FAIL() << "an unknown model made a radio";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "radio.model must be one of disk or wifi, got 'wlan'");
  }
}

TEST(IndoorWifiRadio, RoutesByTheLinkBudgetNotByRangeM) {
  const OccupancyGrid truth = Corridor();
  RadioParams params = Wifi();
  params.wifi_wall_loss_db = 30.0;
  const IndoorWifiRadio radio(params, false, false);
  // 0 -> 1: 10 m clear; 0 -> 2: 60 m clear (the disk's 15 m does not apply);
  // 0 -> 3: 25 m through the 30 dB wall; 0 -> 4: 250 m, past the budget's reach (~193 m).
  const std::vector<Eigen::Vector2d> at{{25.5, 5.5}, {35.5, 5.5}, {85.5, 5.5}, {0.5, 5.5}, {275.5, 5.5}};
  std::vector<uint8_t> row(at.size());
  radio.Route(truth, at, 0, row.data());
  EXPECT_EQ(row, (std::vector<uint8_t>{0, 1, 1, 0, 0}));
  radio.Route(truth, at, 3, row.data());
  EXPECT_EQ(row[0], 0);  // symmetric
  EXPECT_FALSE(radio.Perfect());
}

TEST(IndoorWifiRadio, DrawsOneNumberPerCopyAndTwoWithBursts) {
  const OccupancyGrid truth = Corridor();
  const std::vector<Eigen::Vector2d> at{{25.5, 5.5}, {35.5, 5.5}};
  LinkState link;
  Rng rng(3), reference(3);
  const IndoorWifiRadio plain(Wifi(), false, false);
  EXPECT_FALSE(plain.Fate(truth, at, 0, 1, RadioKind::kMap, link, rng).lost);  // 10 m clear: ~lossless
  reference.Uniform();
  EXPECT_EQ(rng.NextU64(), reference.NextU64());
  RadioParams bursty = Wifi();
  bursty.wifi_burst_start = 0.5;
  const IndoorWifiRadio radio(bursty, false, false);
  radio.Fate(truth, at, 0, 1, RadioKind::kMap, link, rng);
  reference.Uniform();
  const bool turned_bad = reference.Uniform() < 0.5;
  EXPECT_EQ(link.bad, turned_bad);
  EXPECT_EQ(rng.NextU64(), reference.NextU64());
}

TEST(IndoorWifiRadio, GlobalKindsReachEveryoneUnlessRadioLossTakesThem) {
  const OccupancyGrid truth = Corridor();
  const std::vector<Eigen::Vector2d> at{{25.5, 5.5}, {285.5, 5.5}};  // 260 m: far out of reach
  const IndoorWifiRadio radio(Wifi(), true, false);
  LinkState link;
  Rng rng(1), reference(1);
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(radio.Fate(truth, at, 0, 1, RadioKind::kPlan, link, rng).lost);
  EXPECT_EQ(rng.NextU64(), reference.NextU64());  // as on the disk: no draw without radio.loss
  int lost = 0;
  for (int i = 0; i < 100; ++i) lost += radio.Fate(truth, at, 0, 1, RadioKind::kBeacon, link, rng).lost;
  EXPECT_GT(lost, 95);  // a beacon that far is lost (~99.98 %; an episode does not even route it)
}

// Losses of `copies` copies over one clear 10 m link (link loss ~0), and the
// mean length of their runs of consecutive losses.
struct LossPattern {
  double rate, mean_run;
};
LossPattern Losses(const RadioParams& params, int copies, uint64_t seed) {
  const OccupancyGrid truth = Corridor();
  const std::vector<Eigen::Vector2d> at{{25.5, 5.5}, {35.5, 5.5}};
  const IndoorWifiRadio radio(params, false, false);
  LinkState link;
  Rng rng(seed);
  int lost = 0, runs = 0;
  bool previous = false;
  for (int i = 0; i < copies; ++i) {
    const bool now = radio.Fate(truth, at, 0, 1, RadioKind::kPlan, link, rng).lost;
    lost += now;
    runs += now && !previous;
    previous = now;
  }
  return {static_cast<double>(lost) / copies, runs > 0 ? static_cast<double>(lost) / runs : 0.0};
}

TEST(IndoorWifiRadio, GilbertElliottLosesInBurstsAtItsStationaryRate) {
  RadioParams bursty = Wifi();
  bursty.wifi_burst_start = 0.05;
  bursty.wifi_burst_end = 0.25;
  bursty.wifi_burst_loss = 0.9;
  const double stationary = 0.05 / (0.05 + 0.25) * 0.9;  // P(bad) x loss while bad = 0.15
  const LossPattern ge = Losses(bursty, 200000, 11);
  EXPECT_NEAR(ge.rate, stationary, 0.005);
  // Independent loss at the same rate: runs of 1 / (1 - p) ~ 1.18 copies.
  RadioParams independent = Wifi();
  independent.loss = stationary;
  const LossPattern iid = Losses(independent, 200000, 11);
  EXPECT_NEAR(iid.rate, stationary, 0.005);
  EXPECT_NEAR(iid.mean_run, 1.0 / (1.0 - stationary), 0.03);
  // Bursts: a bad spell lasts 1 / 0.25 = 4 copies, of which 90 % are lost.
  EXPECT_GT(ge.mean_run, 2.0 * iid.mean_run);
  // Off by default: the same wifi radio without bursts loses nothing on this link.
  EXPECT_EQ(Losses(Wifi(), 10000, 11).rate, 0.0);
}

// A cluttered 40 m x 40 m world with real robots (dmce: plans, maps, beacons)
// on the wifi radio with bursts, so copies are lost by walls, distance and bursts.
struct WifiRun {
  RadioCounters radio;
  std::vector<double> coverage;
  std::vector<Eigen::Vector2d> positions;
};
WifiRun RunWifiEpisode(int threads) {
  GridGeometry g{80, 80, 0.5, Eigen::Vector2d(0.0, 0.0)};
  OccupancyGrid truth(g, Cell::kFree);
  Rng world(5);
  for (int i = 0; i < 160; ++i) {
    const int x = 2 + static_cast<int>(world.UniformInt(76)), y = 2 + static_cast<int>(world.UniformInt(76));
    if (std::abs(x - 40) < 6 && std::abs(y - 40) < 6) continue;  // keep the start area clear
    truth.Set(g.Index(x, y), Cell::kOccupied);
  }
  Rng rng(5);
  auto starts = SampleStarts(truth, g.CellCenter(40, 40), 5.0, 4, 1.0, rng);
  EpisodeParams params;
  params.duration_s = 30.0;
  params.stop_coverage = 1.0;
  params.radio = Wifi();
  params.radio.wifi_wall_loss_db = 12.0;
  params.radio.wifi_burst_start = 0.1;
  SetEpisodeThreads(threads);
  auto episode = MakeEpisode(std::move(truth), std::move(starts), params, "dmce", MethodParams{}, 5);
  episode->RunUntil(params.duration_s);
  SetEpisodeThreads(0);
  WifiRun run{episode->radio_counters(), episode->coverage_series(), {}};
  for (int i = 0; i < episode->num_robots(); ++i) run.positions.push_back(episode->robot(i).position);
  return run;
}

TEST(IndoorWifiRadio, EpisodeIsTheSameOnAnyThreadCount) {
  const WifiRun one = RunWifiEpisode(1), two = RunWifiEpisode(2), three = RunWifiEpisode(3);
  EXPECT_GT(one.radio.lost, 0);
  EXPECT_GT(one.radio.delivered, one.radio.lost);
  for (const WifiRun* other : {&two, &three}) {
    EXPECT_EQ(other->radio.lost, one.radio.lost);
    EXPECT_EQ(other->radio.delivered, one.radio.delivered);
    EXPECT_EQ(other->radio.copies, one.radio.copies);
    EXPECT_EQ(other->coverage, one.coverage);
    EXPECT_EQ(other->positions, one.positions);
  }
}

}  // namespace
}  // namespace dexplore
