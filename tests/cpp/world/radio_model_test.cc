#include "dexplore/world/radio_model.h"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "dexplore/world/episode.h"

namespace dexplore {
namespace {

// An agent that broadcasts one plan and one beacon every tick (payload: its
// tick number) and records what the radio delivered, tick by tick.
class ScriptedPort final : public AgentPort {
 public:
  explicit ScriptedPort(const GridGeometry& g) : belief_(g) {}
  void Send(const TickInput& input) override {
    for (const Delivery& d : input.inbox) received.push_back({ticks, d.transmitter, d.kind, d.data[0]});
    ++ticks;
  }
  TickOutput Collect() override {
    TickOutput out;
    const uint8_t tick = static_cast<uint8_t>(ticks - 1);
    out.outbox.push_back({RadioKind::kPlan, {tick}});
    out.outbox.push_back({RadioKind::kBeacon, {tick}});
    return out;
  }
  const OccupancyGrid& belief() const override { return belief_; }
  AgentReport Report() const override { return {}; }

  struct Received {
    int at_tick, from;
    RadioKind kind;
    uint8_t sent_at_tick;
  };
  std::vector<Received> received;
  int ticks = 0;

 private:
  OccupancyGrid belief_;
};

struct Team {
  std::unique_ptr<Episode> episode;
  std::vector<std::shared_ptr<ScriptedPort>> ports;
};

// Robots on a row in an open 40 m x 10 m field, `spacing_m` apart.
Team MakeTeam(int robots, double spacing_m, const RadioParams& radio, const std::string& method = "frontier",
              uint64_t seed = 1) {
  GridGeometry g{40, 10, 1.0, Eigen::Vector2d(0.0, 0.0)};
  OccupancyGrid truth(g, Cell::kFree);
  std::vector<Eigen::Vector2d> starts;
  for (int i = 0; i < robots; ++i) starts.emplace_back(2.5 + spacing_m * i, 5.5);
  EpisodeParams params;
  params.duration_s = 100.0;
  params.stop_coverage = 1.0;
  params.radio = radio;
  Team team;
  std::vector<std::shared_ptr<AgentPort>> ports;
  for (int i = 0; i < robots; ++i) {
    team.ports.push_back(std::make_shared<ScriptedPort>(g));
    ports.push_back(team.ports.back());
  }
  team.episode = std::make_unique<Episode>(truth, starts, params, method, MethodParams{}, seed, ports);
  return team;
}

TEST(LineOfSightRadio, DrawsNothingWithoutLossAndOneNumberPerCopyWithIt) {
  RadioParams params;
  Rng rng(7), reference(7);
  const OccupancyGrid truth(GridGeometry{10, 10, 1.0, Eigen::Vector2d(0.0, 0.0)}, Cell::kFree);
  const std::vector<Eigen::Vector2d> at{{2.5, 2.5}, {5.5, 2.5}};
  LinkState link;
  const LineOfSightRadio perfect(params, false, false);
  EXPECT_TRUE(perfect.Perfect());
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(perfect.Fate(truth, at, 0, 1, RadioKind::kPlan, link, rng).lost);
  EXPECT_EQ(rng.NextU64(), reference.NextU64());  // the stream did not move
  params.loss = 0.5;
  const LineOfSightRadio lossy(params, false, false);
  EXPECT_FALSE(lossy.Perfect());
  const bool lost = lossy.Fate(truth, at, 0, 1, RadioKind::kPlan, link, rng).lost;
  EXPECT_EQ(lost, reference.Uniform() < 0.5);
  EXPECT_EQ(rng.NextU64(), reference.NextU64());  // exactly one draw
}

TEST(LineOfSightRadio, RoutesByRangeAndLineOfSightAndGlobalKindsToEveryone) {
  GridGeometry g{20, 5, 1.0, Eigen::Vector2d(0.0, 0.0)};
  OccupancyGrid truth(g, Cell::kFree);
  for (int y = 0; y < 5; ++y) truth.Set(g.Index(10, y), Cell::kOccupied);  // a wall between x 10 and 11
  RadioParams params;
  params.range_m = 6.0;
  const LineOfSightRadio radio(params, true, false);
  const std::vector<Eigen::Vector2d> at{{2.5, 2.5}, {7.5, 2.5}, {12.5, 2.5}, {8.6, 2.5}};
  std::vector<uint8_t> row(4);
  radio.Route(truth, at, 1, row.data());
  EXPECT_EQ(row, (std::vector<uint8_t>{1, 0, 0, 1}));  // robot 2: behind the wall; self: never
  radio.Route(truth, at, 0, row.data());
  EXPECT_EQ(row, (std::vector<uint8_t>{0, 1, 0, 0}));  // robot 3: 6.1 m away, out of range
  EXPECT_TRUE(radio.Global(RadioKind::kPlan));
  EXPECT_FALSE(radio.Global(RadioKind::kMap));
  EXPECT_FALSE(radio.Global(RadioKind::kBeacon));
}

TEST(EpisodeRadio, DeliversAtTheNextTickWithoutDelay) {
  Team team = MakeTeam(2, 3.0, RadioParams{});
  for (int k = 0; k < 5; ++k) team.episode->Step();
  const auto& got = team.ports[1]->received;
  ASSERT_EQ(got.size(), 8u);  // ticks 1-4, a plan and a beacon each
  for (const auto& r : got) {
    EXPECT_EQ(r.from, 0);
    EXPECT_EQ(r.at_tick, r.sent_at_tick + 1);
  }
  const RadioCounters c = team.episode->radio_counters();
  EXPECT_EQ(c.transmissions[0], 10);
  EXPECT_EQ(c.copies[0], 10);
  EXPECT_EQ(c.lost, 0);
  EXPECT_EQ(c.delivered, 20);  // ticks 1-4 handed over, plus the last step's waiting in the inboxes
  EXPECT_EQ(team.episode->Inbox(1).size(), 2u);
}

TEST(EpisodeRadio, DelaysCopiesBySimTime) {
  RadioParams radio;
  radio.delay_s = 0.3;  // dt 0.1: three ticks later
  Team team = MakeTeam(2, 3.0, radio);
  for (int k = 0; k < 10; ++k) team.episode->Step();
  const auto& got = team.ports[0]->received;
  ASSERT_FALSE(got.empty());
  EXPECT_EQ(got.front().at_tick, 3);
  for (const auto& r : got) EXPECT_EQ(r.at_tick, r.sent_at_tick + 3);
  EXPECT_EQ(got.size(), 2u * 7u);  // sent at ticks 0-6 arrived by tick 9
  radio.delay_s = 0.05;  // below one step: the next tick, as without delay
  Team quick = MakeTeam(2, 3.0, radio);
  for (int k = 0; k < 3; ++k) quick.episode->Step();
  for (const auto& r : quick.ports[0]->received) EXPECT_EQ(r.at_tick, r.sent_at_tick + 1);
}

TEST(EpisodeRadio, LosesCopiesIndependentlyAndReproduciblyPerSeed) {
  RadioParams radio;
  radio.loss = 0.3;
  const auto run = [&](uint64_t seed) {
    Team team = MakeTeam(3, 2.0, radio, "frontier", seed);
    for (int k = 0; k < 200; ++k) team.episode->Step();
    std::vector<int> pattern;
    for (const auto& port : team.ports)
      for (const auto& r : port->received) pattern.push_back(r.at_tick * 16 + r.from * 4 + static_cast<int>(r.kind));
    return std::make_pair(team.episode->radio_counters(), pattern);
  };
  const auto [a, pattern_a] = run(5);
  const auto [b, pattern_b] = run(5);
  const auto [c, pattern_c] = run(6);
  const int64_t copies = a.copies[0] + a.copies[1] + a.copies[2];
  EXPECT_EQ(copies, 200 * 3 * 2 * 2);  // every robot hears both others
  EXPECT_EQ(a.lost + a.delivered, copies);
  EXPECT_NEAR(static_cast<double>(a.lost) / static_cast<double>(copies), 0.3, 0.04);
  EXPECT_EQ(pattern_a, pattern_b);
  EXPECT_EQ(a.lost, b.lost);
  EXPECT_NE(pattern_a, pattern_c);
}

TEST(EpisodeRadio, GlobalKindsReachRobotsOutOfRange) {
  RadioParams radio;
  radio.range_m = 5.0;
  Team team = MakeTeam(2, 20.0, radio, "dmce-global");  // plans reach everyone, beacons only in range
  for (int k = 0; k < 4; ++k) team.episode->Step();
  const auto& got = team.ports[1]->received;
  ASSERT_EQ(got.size(), 3u);
  for (const auto& r : got) EXPECT_EQ(r.kind, RadioKind::kPlan);
  const RadioCounters c = team.episode->radio_counters();
  EXPECT_EQ(c.copies[static_cast<int>(RadioKind::kBeacon)], 0);
  EXPECT_EQ(c.transmissions[static_cast<int>(RadioKind::kBeacon)], 8);
}

TEST(EpisodeRadio, AStoppedAgentIsNeitherCalledNorReachedAndStandsStill) {
  Team team = MakeTeam(3, 3.0, RadioParams{});
  team.episode->Step();
  team.episode->StopAgent(2);
  for (int k = 0; k < 4; ++k) team.episode->Step();
  EXPECT_EQ(team.ports[2]->ticks, 1);
  for (const auto& r : team.ports[0]->received) EXPECT_TRUE(r.from != 2 || r.sent_at_tick == 0);
  EXPECT_TRUE(team.episode->Inbox(2).empty());
  EXPECT_FALSE(team.episode->robot(2).goal.active);
  EXPECT_TRUE(team.episode->agent_stopped(2));
}

}  // namespace
}  // namespace dexplore
