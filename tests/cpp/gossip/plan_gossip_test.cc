#include "dexplore/gossip/plan_gossip.h"

#include <gtest/gtest.h>

#include "dexplore/gossip/gossip_endpoint.h"

#include <algorithm>
#include <limits>
#include <stdexcept>


namespace dexplore {
namespace {

using Neighbors = std::vector<std::vector<int>>;
using Plans = std::vector<std::vector<Eigen::Vector2d>>;

// A line 0 - 1 - 2 - ... - (n-1): each robot hears only its direct neighbours.
Neighbors Line(int n) {
  Neighbors nb(static_cast<size_t>(n));
  for (int i = 0; i + 1 < n; ++i) {
    nb[static_cast<size_t>(i)].push_back(i + 1);
    nb[static_cast<size_t>(i) + 1].push_back(i);
  }
  for (auto& l : nb) std::sort(l.begin(), l.end());
  return nb;
}
Plans SomePlans(int n, int waypoints = 6) {
  Plans p(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < waypoints; ++k) p[static_cast<size_t>(i)].push_back({1.0 + i, 1.0 + k});
  return p;
}
std::unique_ptr<PlanGossip> Make(StoreMode mode, std::shared_ptr<RelayPolicy> relay, int n, bool global = false) {
  return std::make_unique<PlanGossip>(GossipParams{}, mode, global, n, std::move(relay));
}
// Steps the layer at 10 Hz for `seconds` from `t0` and returns the end time.
double Steps(PlanGossip& g, const Neighbors& nb, const Plans& plans, double seconds, double t0 = 0.0) {
  int steps = static_cast<int>(std::lround(seconds / 0.1));
  double t = t0;
  for (int s = 0; s < steps; ++s) {
    t = t0 + 0.1 * s;
    g.Exchange(t, nb, plans);
  }
  return t;
}
const PeerPlan* From(PlanGossip& g, int robot, int source, double t) {
  const PeerPlan* best = nullptr;
  for (const PeerPlan& p : g.PlansFor(robot, t))
    if (p.source_id == source && (!best || p.generation_time_s > best->generation_time_s)) best = &p;
  return best;
}

TEST(PlanGossip, PublishesAtTheConfiguredRateAndCountsRealBytes) {
  auto g = Make(StoreMode::kBufferPerSource, nullptr, 3);
  const double end = Steps(*g, Line(3), SomePlans(3), 3.0);  // t = 0.0 .. 2.9: publishes at 0, 0.5, ..., 2.5
  EXPECT_EQ(g->publishes(), 6);
  // Per publish, 4 directed links (0-1, 1-0, 1-2, 2-1), one own plan each.
  EXPECT_EQ(g->stats().messages_sent, 6 * 4);
  EXPECT_EQ(g->stats().bytes_sent, 6 * 4 * EncodedPlanSize(6));
  EXPECT_EQ(g->stats().accepted_new, 6 * 4);
  EXPECT_EQ(g->stats().accepted_relayed, 0);
  EXPECT_EQ(g->stats().rejected, 0);
  EXPECT_EQ(g->PlansFor(1, end).size(), 12u);  // 6 plans from each of 2 peers
  EXPECT_EQ(From(*g, 0, 2, end), nullptr);     // one hop only
}

TEST(PlanGossip, EmptyPlansAreNotSent) {
  auto g = Make(StoreMode::kBufferPerSource, nullptr, 2);
  Plans plans(2);
  Steps(*g, Line(2), plans, 2.0);
  EXPECT_EQ(g->stats().messages_sent, 0);
}

TEST(PlanGossip, DmceBufferHoldsTheLastTenPlansPerPeer) {
  auto g = Make(StoreMode::kBufferPerSource, nullptr, 2);
  const double end = Steps(*g, Line(2), SomePlans(2), 10.0);  // 20 publishes
  const auto& held = g->PlansFor(0, end);
  ASSERT_EQ(held.size(), 10u);
  EXPECT_EQ(held.front().sequence, 11);
  EXPECT_EQ(held.back().sequence, 20);
  // No expiry: once out of range the buffer is still there 100 s later.
  Neighbors apart(2);
  Steps(*g, apart, SomePlans(2), 1.0, end + 0.1);
  EXPECT_EQ(g->PlansFor(0, end + 100.0).size(), 10u);
}

TEST(PlanGossip, FloodRelaysKeepSourceAndTimeAndCountHops) {
  auto g = Make(StoreMode::kLatestPerSource, std::make_shared<FloodLatestRelay>(), 4);
  const Neighbors line = Line(4);
  const Plans plans = SomePlans(4);
  // Publishes at t = 0, 0.5, 1.0, 1.5: robot 0's plan of t = 0 reaches robot 3 at t = 1.0.
  Steps(*g, line, plans, 1.1);
  const PeerPlan* p = From(*g, 3, 0, 1.0);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->source_id, 0);
  EXPECT_EQ(p->sender_id, 2);
  EXPECT_EQ(p->hop_count, 2);
  EXPECT_NEAR(p->generation_time_s, 0.0, 1e-9);
  EXPECT_EQ(p->sequence, 1);
  EXPECT_EQ(p->waypoints, plans[0]);
  EXPECT_GT(g->stats().accepted_relayed, 0);
  EXPECT_LT(g->stats().accepted_relayed, g->stats().accepted_new);
  // Later publishes replace it by newer generations, still two hops old.
  Steps(*g, line, plans, 2.0, 1.1);
  p = From(*g, 3, 0, 3.0);
  ASSERT_NE(p, nullptr);
  EXPECT_NEAR(p->generation_time_s, 2.0, 1e-9);
  EXPECT_EQ(p->hop_count, 2);
}

// MH with DMCE's buffer (mcts.peer_replay = "buffer"): robots keep the last plans per
// peer for the replay, but relay only each source's newest, and never one older than T_c.
TEST(PlanGossip, ABufferingStoreRelaysOnlyFreshPlans) {
  auto g = Make(StoreMode::kBufferPerSource, std::make_shared<FloodLatestRelay>(), 3);
  const Plans plans = SomePlans(3);
  Steps(*g, Line(3), plans, 1.1);  // robot 0's plans reach robot 2 through robot 1
  ASSERT_NE(From(*g, 2, 0, 1.0), nullptr);
  EXPECT_EQ(From(*g, 2, 0, 1.0)->hop_count, 1);
  // Robot 0 leaves; robot 1 keeps its buffered plans but stops relaying them after T_c = 5 s.
  const Neighbors only_1_2 = {{}, {2}, {1}};
  Steps(*g, only_1_2, plans, 4.0, 1.1);
  const PeerPlan* relayed = From(*g, 2, 0, 5.1);
  ASSERT_NE(relayed, nullptr);
  const double last = relayed->generation_time_s;
  Steps(*g, only_1_2, plans, 6.0, 5.1);
  EXPECT_DOUBLE_EQ(From(*g, 2, 0, 11.1)->generation_time_s, last);  // nothing newer arrived
  // Per publish now: robots 1 and 2 each send their own plan and relay the other's (4
  // copies); robot 0's buffered plans, older than T_c, would add one copy each.
  const int64_t sent_before = g->stats().messages_sent;
  Steps(*g, only_1_2, plans, 2.0, 11.1);  // publishes at 11.5, 12.0, 12.5, 13.0
  EXPECT_EQ(g->stats().messages_sent - sent_before, 4 * 4) << "stale plans were relayed";
  EXPECT_GE(g->PlansFor(1, 13.0).size(), 10u);  // the buffer itself never expires
}

TEST(PlanGossip, OneHopNeverRelaysAndMhPaysMoreBytes) {
  auto one = Make(StoreMode::kLatestPerSource, nullptr, 5);
  auto mh = Make(StoreMode::kLatestPerSource, std::make_shared<FloodLatestRelay>(), 5);
  Steps(*one, Line(5), SomePlans(5), 5.0);
  Steps(*mh, Line(5), SomePlans(5), 5.0);
  EXPECT_EQ(one->stats().accepted_relayed, 0);
  EXPECT_EQ(From(*one, 4, 0, 4.9), nullptr);
  EXPECT_NE(From(*mh, 4, 0, 4.9), nullptr);
  EXPECT_GT(mh->stats().bytes_sent, one->stats().bytes_sent);
  EXPECT_EQ(one->relay_policy().name(), "one-hop");
}

TEST(PlanGossip, HopLimitedStopsAfterKRelays) {
  auto g = Make(StoreMode::kLatestPerSource, std::make_shared<HopLimitedRelay>(1), 4);
  Steps(*g, Line(4), SomePlans(4), 5.0);
  EXPECT_NE(From(*g, 2, 0, 4.9), nullptr);  // one relay
  EXPECT_EQ(From(*g, 3, 0, 4.9), nullptr);  // would need two
}

TEST(PlanGossip, ByteBudgetCapsWhatEachRobotBroadcasts) {
  const double budget = 300.0;  // bytes/s: 150 per publish, two 6-waypoint plans (88 B) do not fit
  auto g = Make(StoreMode::kLatestPerSource, std::make_shared<ByteBudgetRelay>(budget), 5);
  Steps(*g, Line(5), SomePlans(5), 20.0);
  // Each robot broadcasts at most 150 B per publish (40 publishes), each
  // broadcast reaching its neighbours: 8 directed links on a 5-line.
  EXPECT_LE(g->stats().bytes_sent, static_cast<int64_t>(budget * 0.5 * 40 * 8));
  EXPECT_GT(g->stats().accepted_relayed, 0);
  auto flood = Make(StoreMode::kLatestPerSource, std::make_shared<FloodLatestRelay>(), 5);
  Steps(*flood, Line(5), SomePlans(5), 20.0);
  EXPECT_LT(g->stats().bytes_sent, flood->stats().bytes_sent);
}

// Everyone hears everyone: a dense cluster of n robots.
Neighbors Full(int n) {
  Neighbors nb(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j) nb[static_cast<size_t>(i)].push_back(j);
  return nb;
}

TEST(PlanGossip, AdaptiveGossipFloodsWhereRobotsHaveFewNeighbours) {
  // On a line every robot has at most two neighbours, fewer than the four relayers: it floods.
  auto gossip = Make(StoreMode::kLatestPerSource, std::make_shared<AdaptiveGossipRelay>(4.0), 6);
  auto flood = Make(StoreMode::kLatestPerSource, std::make_shared<FloodLatestRelay>(), 6);
  Steps(*gossip, Line(6), SomePlans(6), 5.0);
  Steps(*flood, Line(6), SomePlans(6), 5.0);
  EXPECT_EQ(gossip->stats().messages_sent, flood->stats().messages_sent);
  EXPECT_EQ(gossip->stats().bytes_sent, flood->stats().bytes_sent);
  EXPECT_EQ(gossip->stats().accepted_relayed, flood->stats().accepted_relayed);
  EXPECT_EQ(gossip->relay_policy().name(), "adaptive-gossip");
}

TEST(PlanGossip, AdaptiveGossipRelaysEachPlanAboutRelayersTimesInACluster) {
  const int n = 40;
  const double relayers = 4.0;
  auto gossip = Make(StoreMode::kLatestPerSource, std::make_shared<AdaptiveGossipRelay>(relayers), n);
  auto flood = Make(StoreMode::kLatestPerSource, std::make_shared<FloodLatestRelay>(), n);
  const double end = Steps(*gossip, Full(n), SomePlans(n), 20.0);
  Steps(*flood, Full(n), SomePlans(n), 20.0);
  // Per publish after the first, each of the n plans held is relayed by each robot with
  // p = 4 / 39: about 4 relays of each plan, each heard by 39 robots.
  const double publishes = 39.0, heard_by = n - 1.0;
  const double relays = static_cast<double>(gossip->stats().messages_sent) / heard_by - n * (publishes + 1.0);
  const double per_plan = relays / (publishes * n);
  EXPECT_GT(per_plan, 0.8 * relayers);
  EXPECT_LT(per_plan, 1.2 * relayers);
  EXPECT_LT(gossip->stats().bytes_sent * 5, flood->stats().bytes_sent);
  // Everyone heard every source directly: nothing is lost.
  for (int r = 0; r < n; ++r) EXPECT_EQ(gossip->PlansFor(r, end).size(), static_cast<size_t>(n - 1));
}

TEST(PlanGossip, AdaptiveGossipCarriesPlansAcrossABridge) {
  // Two clusters of 10 joined by robot 20, which hears all 20 others: it relays each plan
  // with p = 4 / 20, so a plan crosses in a few publishes, drawn afresh for each sequence.
  Neighbors nb(21);
  for (int side = 0; side < 2; ++side)
    for (int i = 0; i < 10; ++i) {
      for (int j = 0; j < 10; ++j)
        if (i != j) nb[static_cast<size_t>(10 * side + i)].push_back(10 * side + j);
      nb[static_cast<size_t>(10 * side + i)].push_back(20);
      nb[20].push_back(10 * side + i);
    }
  for (auto& l : nb) std::sort(l.begin(), l.end());
  auto g = Make(StoreMode::kLatestPerSource, std::make_shared<AdaptiveGossipRelay>(4.0), 21);
  const Plans plans = SomePlans(21);
  std::vector<int> crossed(10 * 10, 0);  // (robot in the second cluster, source in the first)
  for (int step = 0; step < 100; ++step) {  // 10 s
    const double t = 0.1 * step;
    g->Exchange(t, nb, plans);
    for (int r = 10; r < 20; ++r)
      for (int source = 0; source < 10; ++source)
        if (const PeerPlan* p = From(*g, r, source, t)) {
          EXPECT_EQ(p->hop_count, 1);  // through the bridge, which heard the source itself
          crossed[static_cast<size_t>(10 * (r - 10) + source)] = 1;
        }
  }
  for (int k = 0; k < 100; ++k) EXPECT_TRUE(crossed[static_cast<size_t>(k)]) << "pair " << k;
  EXPECT_GT(g->stats().accepted_relayed, 0);
}

TEST(RelayPolicy, AdaptiveGossipDrawsAreDeterministicAndUniform) {
  EXPECT_EQ(AdaptiveGossipRelay::Draw(3, 7, 11), AdaptiveGossipRelay::Draw(3, 7, 11));
  double sum = 0.0;
  int below = 0, count = 0;
  for (int robot = 0; robot < 20; ++robot)
    for (int source = 0; source < 20; ++source)
      for (int64_t seq = 1; seq <= 25; ++seq) {
        const double u = AdaptiveGossipRelay::Draw(robot, source, seq);
        ASSERT_GE(u, 0.0);
        ASSERT_LT(u, 1.0);
        sum += u;
        below += u < 0.1;
        ++count;
      }
  EXPECT_NEAR(sum / count, 0.5, 0.02);
  EXPECT_NEAR(static_cast<double>(below) / count, 0.1, 0.015);
  EXPECT_NE(AdaptiveGossipRelay::Draw(3, 7, 11), AdaptiveGossipRelay::Draw(7, 3, 11));
  EXPECT_THROW(AdaptiveGossipRelay(0.0), std::invalid_argument);
  EXPECT_THROW((void)AdaptiveGossipRelay(std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_EQ(MakeRelayPolicy("adaptive-gossip", 2, 2000.0, 6.0)->name(), "adaptive-gossip");
}

TEST(PlanGossip, GlobalDeliveryIgnoresRange) {
  auto g = Make(StoreMode::kBufferPerSource, nullptr, 4, /*global=*/true);
  const double end = Steps(*g, Neighbors(4), SomePlans(4), 1.0);
  for (int r = 0; r < 4; ++r)
    for (int s = 0; s < 4; ++s)
      if (s != r) {
        EXPECT_NE(From(*g, r, s, end), nullptr);
      }
  EXPECT_EQ(g->stats().accepted_relayed, 0);
}

TEST(PlanGossip, PolicyIndexErrorsAreLoud) {
  struct Bad : RelayPolicy {
    std::string name() const override { return "bad"; }
    RelayChoice Select(const RelayContext&) override { return {true, {7}}; }
  };
  auto g = Make(StoreMode::kLatestPerSource, std::make_shared<Bad>(), 2);
  EXPECT_THROW(g->Exchange(0.0, Line(2), SomePlans(2)), std::runtime_error);
  EXPECT_THROW(g->Exchange(0.0, Line(3), SomePlans(2)), std::invalid_argument);
}

TEST(PlanGossip, SpoofedAndOutOfMapCopiesAreRejected) {
  auto g = Make(StoreMode::kLatestPerSource, nullptr, 3);
  GridGeometry map;
  map.width = map.height = 10;
  map.resolution = 1.0;
  g->SetMapGeometry(map);
  PeerPlan p;
  p.source_id = p.sender_id = 1;
  p.sequence = 1;
  p.generation_time_s = 1.0;
  p.waypoints = {{2, 2}};
  auto bytes = EncodePlan(p, 1.0);
  EXPECT_EQ(g->Receive(0, 2, bytes.data(), bytes.size(), 1.0), PlanReject::kBadId);  // transmitter 2 claims to be 1
  EXPECT_EQ(g->Receive(0, 1, bytes.data(), bytes.size(), 1.0), PlanReject::kNone);
  p.waypoints = {{2, 20}};
  p.sequence = 2;
  bytes = EncodePlan(p, 1.0);
  EXPECT_EQ(g->Receive(0, 1, bytes.data(), bytes.size(), 1.0), PlanReject::kOutOfMap);
  EXPECT_EQ(g->stats().rejected, 2);
  EXPECT_EQ(g->reject_counts().by_reason[static_cast<size_t>(PlanReject::kOutOfMap)], 1);
}

// A relayed copy of a plan decoded before is checked by its header only (GossipEndpoint keeps
// the last few decodings per source): a copy of an older plan, arriving after newer ones of the
// same source, must still give that older plan with the copy's sender, hop and age.
TEST(GossipEndpoint, ACopyOfAnOlderPlanDecodesAsThatPlanWithTheCopysHeader) {
  const auto plan_of = [](int64_t sequence) {
    PeerPlan p;
    p.source_id = p.sender_id = 1;
    p.sequence = sequence;
    p.source_utime = 1000000 * sequence;
    p.generation_time_s = static_cast<double>(sequence);
    p.waypoints = {{1.0 * static_cast<double>(sequence), 2.0}, {3.0, 4.0 + static_cast<double>(sequence)}};
    return p;
  };
  GossipEndpoint seen(0, 4, GossipParams{}, StoreMode::kLatestPerSource, nullptr, nullptr);
  for (int64_t k = 1; k <= 3; ++k) {
    const auto bytes = EncodePlan(plan_of(k), static_cast<double>(k));
    ASSERT_EQ(seen.Receive(1, bytes.data(), bytes.size(), static_cast<double>(k)), PlanReject::kNone);
  }
  const double now = 100.0;
  ASSERT_TRUE(seen.Plans(now).empty()) << "all stale by now";
  PeerPlan copy = plan_of(1);  // robot 2 relays plan 1, 50 ms old
  copy.sender_id = 2;
  copy.hop_count = 1;
  copy.generation_time_s = now - 0.05;
  const auto bytes = EncodePlan(copy, now);
  ASSERT_EQ(seen.Receive(2, bytes.data(), bytes.size(), now), PlanReject::kNone);
  GossipEndpoint fresh(0, 4, GossipParams{}, StoreMode::kLatestPerSource, nullptr, nullptr);
  ASSERT_EQ(fresh.Receive(2, bytes.data(), bytes.size(), now), PlanReject::kNone);
  ASSERT_EQ(seen.Plans(now).size(), 1u);
  ASSERT_EQ(fresh.Plans(now).size(), 1u);
  const PeerPlan& a = seen.Plans(now).front();
  const PeerPlan& b = fresh.Plans(now).front();
  EXPECT_EQ(a.waypoints, plan_of(1).waypoints);
  EXPECT_EQ(a.waypoints, b.waypoints);
  EXPECT_EQ(a.sequence, 1);
  EXPECT_EQ(a.source_utime, b.source_utime);
  EXPECT_EQ(a.sender_id, 2);
  EXPECT_EQ(a.hop_count, 1);
  EXPECT_EQ(a.generation_time_s, b.generation_time_s);
  EXPECT_EQ(a.received_time_s, b.received_time_s);
  // The same copy with a corrupted waypoint is no known copy: decoded, and rejected.
  auto bad = bytes;
  bad[bad.size() - 1] ^= 0xFF;
  bad[bad.size() - 2] = 0xFF;
  bad[bad.size() - 3] = 0xFF;
  bad[bad.size() - 4] = 0x7F;  // the last float becomes a NaN
  EXPECT_EQ(seen.Receive(2, bad.data(), bad.size(), now), PlanReject::kNonFinite);
}

}  // namespace
}  // namespace dexplore
