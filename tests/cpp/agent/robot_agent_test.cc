#include "dexplore/agent/robot_agent.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "dexplore/planners/marvel_planner.h"
#include "dexplore/planners/mcts_planner.h"
#include "dexplore/planners/planner_factory.h"

namespace dexplore {
namespace {

GridGeometry Geometry(int w = 40, int h = 20) {
  GridGeometry g;
  g.width = w;
  g.height = h;
  g.resolution = 0.5;
  return g;
}

std::unique_ptr<RobotAgent> Agent(const std::string& method, int id = 0, int n = 3,
                                  const MethodParams& params = MethodParams{}, AgentParams agent = AgentParams{}) {
  RobotParams robot;
  return std::make_unique<RobotAgent>(id, n, method, params, robot, agent, Geometry(),
                                      MakePlanner(method, params, robot, id), 7);
}

/// Goes to the first of its candidate goals no OnGoalUnreachable report came
/// within 0.5 m of: a blacklist, exactly as told.
class CandidatePlanner final : public Planner {
 public:
  explicit CandidatePlanner(std::vector<Eigen::Vector2d> candidates) : candidates_(std::move(candidates)) {}
  std::string name() const override { return "candidates"; }
  Decision Decide(const PlannerContext& /*ctx*/) override {
    Decision d;
    for (const Eigen::Vector2d& c : candidates_) {
      bool blacklisted = false;
      for (const Eigen::Vector2d& u : unreachable) blacklisted = blacklisted || (c - u).norm() < 0.5;
      if (blacklisted) continue;
      d.has_goal = true;
      d.goal = c;
      return d;
    }
    return d;
  }
  void OnGoalUnreachable(const Eigen::Vector2d& goal) override { unreachable.push_back(goal); }

  std::vector<Eigen::Vector2d> unreachable;  ///< every report, in order

 private:
  std::vector<Eigen::Vector2d> candidates_;
};

/// A 90-beam scan from (2.25, 5.25) with every reading `range` (8 m = no return).
RangeScan Scan(std::vector<float>* ranges, float range) {
  ranges->assign(90, range);
  RangeScan scan;
  scan.origin = {2.25, 5.25};
  scan.angle_increment = 2.0 * M_PI / 90;
  scan.range_max = 8.0;
  scan.ranges = ranges->data();
  scan.num_ranges = ranges->size();
  return scan;
}

// A repeated scan is skipped (the belief only grows): the scans that differ
// from the last one, in their ranges (even in the same buffer) or in their
// origin, are still inserted, exactly as InsertScan would insert them.
TEST(RobotAgent, RepeatedScansAreSkippedButChangedOnesInserted) {
  auto a = Agent("frontier");
  std::vector<float> ranges;
  OccupancyGrid want(Geometry());
  RangeScan scan = Scan(&ranges, 1.0f);
  a->InsertScan(scan);
  a->InsertScan(scan);
  InsertScan(scan, &want);
  ranges.assign(ranges.size(), 3.0f);  // the same buffer, other readings
  a->InsertScan(scan);
  InsertScan(scan, &want);
  scan.origin = {12.25, 5.25};  // the same readings elsewhere
  a->InsertScan(scan);
  InsertScan(scan, &want);
  EXPECT_EQ(a->belief().cells(), want.cells());
  OccupancyGrid first_only(Geometry());
  InsertScan(Scan(&ranges, 1.0f), &first_only);
  EXPECT_NE(a->belief().cells(), first_only.cells());
}

TEST(RobotAgent, GossipFollowsTheMethod) {
  EXPECT_EQ(Agent("mcts")->gossip(), nullptr);
  EXPECT_EQ(Agent("frontier")->gossip(), nullptr);
  struct Want {
    const char* method;
    StoreMode mode;
    const char* relay;
  };
  for (const Want& w : {Want{"dmce", StoreMode::kBufferPerSource, "one-hop"},
                        Want{"dmce-global", StoreMode::kBufferPerSource, "one-hop"},
                        Want{"dmce+ppi", StoreMode::kBufferPerSource, "one-hop"},  // DMCE's replay (the seed)
                        Want{"dmce+mh", StoreMode::kLatestPerSource, "adaptive-gossip"},
                        Want{"dmce+ppi+mh", StoreMode::kLatestPerSource, "adaptive-gossip"}}) {
    auto agent = Agent(w.method);
    ASSERT_NE(agent->gossip(), nullptr) << w.method;
    EXPECT_EQ(agent->gossip()->store().mode(), w.mode) << w.method;
    EXPECT_EQ(agent->gossip()->relay_policy().name(), w.relay) << w.method;
  }
  MethodParams params;
  params.gossip.relay_policy = "hop-limited";
  EXPECT_EQ(Agent("dmce+mh", 0, 3, params)->gossip()->relay_policy().name(), "hop-limited");
  params.gossip.relay_policy = "gossip-everything";
  EXPECT_THROW(Agent("dmce+mh", 0, 3, params), std::invalid_argument);
  params.gossip.relay_policy = "";
  // The store follows the replay: MH with DMCE's buffer keeps the buffer; PPI with the freshest plan keeps one.
  params.mcts.peer_replay = "buffer";
  EXPECT_EQ(Agent("dmce+mh", 0, 3, params)->gossip()->store().mode(), StoreMode::kBufferPerSource);
  params.mcts.peer_replay = "freshest";
  EXPECT_EQ(Agent("dmce+ppi", 0, 3, params)->gossip()->store().mode(), StoreMode::kLatestPerSource);
  params.mcts.peer_replay = "";
  params.gossip.publish_period_s = 0.0;
  EXPECT_THROW(Agent("dmce", 0, 3, params), std::invalid_argument);
  EXPECT_THROW(Agent("no-such-method"), std::invalid_argument);
}

TEST(RobotAgent, RejectsBadParameters) {
  AgentParams bad;
  bad.stuck_timeout_s = 0.0;
  EXPECT_THROW(Agent("frontier", 0, 3, MethodParams{}, bad), std::invalid_argument);
  EXPECT_THROW(Agent("frontier", 3, 3), std::invalid_argument);  // id outside the team
}

/// Two agents wired directly: beacons make them neighbours, map tiles make
/// their maps equal, and the goal output changes sequence with the path.
TEST(RobotAgent, BeaconsMapsAndGoals) {
  auto a = Agent("dmce+ppi", 0, 2), b = Agent("dmce+ppi", 1, 2);
  // a knows a walled disc; b knows nothing.
  std::vector<float> ranges;
  a->InsertScan(Scan(&ranges, 6.0f));
  const auto exchange = [&](int64_t utime) {
    a->Tick(utime, {2.25, 5.25}, 0.0);
    b->Tick(utime, {3.25, 5.25}, 0.0);
    for (const RadioMessage& m : a->TakeOutbox())
      EXPECT_EQ(b->ReceiveRadio(0, m.kind, m.bytes.data(), m.bytes.size()), Reject::kNone);
    for (const RadioMessage& m : b->TakeOutbox())
      EXPECT_EQ(a->ReceiveRadio(1, m.kind, m.bytes.data(), m.bytes.size()), Reject::kNone);
  };
  exchange(0);
  EXPECT_EQ(b->Neighbors(), std::vector<int>{0});
  EXPECT_EQ(a->Neighbors(), std::vector<int>{1});
  for (int64_t t = 1; t <= 12; ++t) exchange(t * 100000);
  for (int i = 0; i < Geometry().size(); ++i)
    ASSERT_EQ(a->belief().at(i), b->belief().at(i)) << "cell " << i;
  EXPECT_GT(b->counters().patches_merged, 0);
  EXPECT_GT(a->counters().decisions, 0);
  // A forged beacon from an id outside the team is rejected and counted.
  const std::vector<uint8_t> beacon = EncodePose(0, 5, {1.0, 1.0}, 0.0);
  EXPECT_EQ(a->ReceiveRadio(5, RadioKind::kBeacon, beacon.data(), beacon.size()), Reject::kBadId);
  EXPECT_EQ(a->counters().rejects[static_cast<size_t>(Reject::kBadId)], 1);
  EXPECT_THROW(a->Tick(0, {2.25, 5.25}, 0.0), std::invalid_argument);  // the clock never goes back
}

// A tile whose cells repeat the last ones merged for it is not unpacked or merged
// again, but its header is still checked like any other patch; other cells for the
// same tile are merged as always.
TEST(RobotAgent, RepeatedMapTilesAreCheckedButNotMergedAgain) {
  auto a = Agent("frontier", 0, 3);
  std::vector<float> ranges;
  OccupancyGrid seen(Geometry()), more(Geometry());
  InsertScan(Scan(&ranges, 2.0f), &seen);
  more = seen;
  RangeScan far = Scan(&ranges, 6.0f);
  far.origin = {8.25, 5.25};
  InsertScan(far, &more);
  // Tile 0 of the 40 x 20 grid (32-cell tiles): x in [0, 32), y in [0, 20).
  const auto patch = [&](const OccupancyGrid& g, int robot, int64_t utime) {
    std::vector<uint8_t> bytes;
    EncodePatch(g, 0, 0, 32, 20, robot, 1, utime, &bytes);
    return bytes;
  };
  const auto receive = [&](int from, const std::vector<uint8_t>& bytes) {
    return a->ReceiveRadio(from, RadioKind::kMap, bytes.data(), bytes.size());
  };
  ASSERT_EQ(receive(1, patch(seen, 1, 0)), Reject::kNone);
  const std::vector<uint8_t> after_first = a->belief().cells();
  EXPECT_EQ(receive(2, patch(seen, 2, 0)), Reject::kNone);  // the same cells from another robot
  EXPECT_EQ(a->belief().cells(), after_first);
  EXPECT_EQ(receive(2, patch(seen, 1, 0)), Reject::kBadId);  // a repeat's header is checked
  // A tile's stamp is its sender's clock, which need not agree with ours: not judged (a repeat, merged once).
  EXPECT_EQ(receive(1, patch(seen, 1, int64_t{60} * 1000000)), Reject::kNone);
  EXPECT_EQ(a->belief().cells(), after_first);
  EXPECT_EQ(a->counters().patches_merged, 3);
  ASSERT_EQ(receive(1, patch(more, 1, 0)), Reject::kNone);  // new cells for the same tile
  OccupancyGrid want(Geometry());
  for (const OccupancyGrid* g : {&seen, &more}) {
    PatchInput in;
    const std::vector<uint8_t> bytes = patch(*g, 1, 0);
    ASSERT_EQ(DecodePatch(bytes.data(), bytes.size(), Geometry(), 4096, &in), Reject::kNone);
    MergePatch(in, &want);
  }
  EXPECT_EQ(a->belief().cells(), want.cells());
  EXPECT_NE(a->belief().cells(), after_first);
  EXPECT_EQ(a->counters().patches_merged, 4);
}

TEST(RobotAgent, AuthenticatedTeamsTalkAndRejectWhatIsNotAuthentic) {
  MethodParams sealed;
  sealed.gossip.authenticate = true;
  auto a = Agent("dmce+mh", 0, 2, sealed), b = Agent("dmce+mh", 1, 2, sealed);
  auto plain = Agent("dmce+mh", 0, 2);  // no key: a rogue transmitting as robot 0
  std::vector<float> ranges;
  a->InsertScan(Scan(&ranges, 6.0f));
  std::vector<RadioMessage> captured;
  for (int64_t t = 0; t <= 12; ++t) {
    a->Tick(t * 100000, {2.25, 5.25}, 0.0);
    b->Tick(t * 100000, {3.25, 5.25}, 0.0);
    for (RadioMessage& m : a->TakeOutbox()) {
      ASSERT_GT(m.bytes.size(), kSealOverhead);
      EXPECT_EQ(b->ReceiveRadio(0, m.kind, m.bytes.data(), m.bytes.size()), Reject::kNone);
      captured.push_back(std::move(m));
    }
    for (const RadioMessage& m : b->TakeOutbox())
      EXPECT_EQ(a->ReceiveRadio(1, m.kind, m.bytes.data(), m.bytes.size()), Reject::kNone);
  }
  EXPECT_GT(b->counters().patches_merged, 0);
  EXPECT_GT(b->gossip()->counters().accepted_new, 0);
  // Replays of what b already accepted, and unsealed messages, change nothing and are counted apart.
  const auto before = b->belief().known_count();
  for (const RadioMessage& m : captured)
    EXPECT_EQ(b->ReceiveRadio(0, m.kind, m.bytes.data(), m.bytes.size()), Reject::kReplayed);
  plain->Tick(0, {2.25, 5.25}, 0.0);
  const std::vector<RadioMessage> rogue = plain->TakeOutbox();
  ASSERT_FALSE(rogue.empty());
  for (const RadioMessage& m : rogue)
    EXPECT_EQ(b->ReceiveRadio(0, m.kind, m.bytes.data(), m.bytes.size()), Reject::kUnauthenticated);
  EXPECT_EQ(b->belief().known_count(), before);
  const auto& rejects = b->counters().rejects;
  EXPECT_EQ(rejects[static_cast<size_t>(Reject::kReplayed)], static_cast<int64_t>(captured.size()));
  EXPECT_EQ(rejects[static_cast<size_t>(Reject::kUnauthenticated)], static_cast<int64_t>(rogue.size()));
  // A key file that does not exist is a clear error.
  sealed.gossip.key_file = "/nonexistent/team.key";
  EXPECT_THROW(Agent("dmce+mh", 0, 2, sealed), std::invalid_argument);
}

TEST(RobotAgent, GoalOutputChangesWithThePath) {
  auto a = Agent("frontier", 0, 1);
  std::vector<float> ranges;
  a->InsertScan(Scan(&ranges, 8.0f));  // no returns: free up to the range
  EXPECT_EQ(a->goal().sequence, 0);
  a->Tick(0, {2.25, 5.25}, 0.0);
  ASSERT_TRUE(a->goal().active);
  EXPECT_EQ(a->goal().sequence, 1);
  ASSERT_GE(a->goal().path.size(), 2u);
  for (const Eigen::Vector2d& p : a->goal().path)  // float-exact, as goal_t carries them
    EXPECT_EQ(p, p.cast<float>().cast<double>());
  a->Tick(100000, {2.25, 5.25}, 0.0);  // nothing changed: the same goal output
  EXPECT_EQ(a->goal().sequence, 1);
  // The robot at the end of its path: reached, so it decides again and the output changes.
  a->Tick(200000, a->goal().path.back(), 0.0);
  EXPECT_GT(a->goal().sequence, 1);
}

// The episode runs the ticks it expects to cost most first; the guess follows Tick()'s own
// conditions: no goal, arriving, the replan period, the think period.
TEST(RobotAgent, ExpectedTickWorkGuessesWhatTheNextTickDoes) {
  auto a = Agent("dmce", 0, 1);
  std::vector<float> ranges;
  a->InsertScan(Scan(&ranges, 8.0f));
  const Eigen::Vector2d start(2.25, 5.25);
  EXPECT_EQ(a->ExpectedTickWork(0, start), 2) << "no goal yet: it decides";
  a->Tick(0, start, 0.0);
  ASSERT_TRUE(a->goal().active);
  ASSERT_EQ(a->counters().decisions, 1);
  // The first tick granted no iterations (no time had passed); the second thinks with them.
  EXPECT_EQ(a->ExpectedTickWork(100000, start), 1) << "on its way, iterations granted: it thinks";
  a->Tick(100000, start, 0.0);
  EXPECT_EQ(a->counters().decisions, 1);
  const int64_t think_us = static_cast<int64_t>(a->planner().think_period_s() * 1e6);
  ASSERT_GT(think_us, 100000);
  EXPECT_EQ(a->ExpectedTickWork(200000, start), 0) << "on its way, within the think period";
  EXPECT_EQ(a->ExpectedTickWork(100000 + think_us, start), 1) << "the think period has passed";
  const int64_t stuck = static_cast<int64_t>(a->params().stuck_timeout_s * 1e6) + 1;
  EXPECT_EQ(a->ExpectedTickWork(stuck, start), 2) << "no progress for stuck_timeout_s: it decides";
  const Eigen::Vector2d end = a->goal().path.back();
  EXPECT_EQ(a->ExpectedTickWork(200000, end), 2) << "at its path's end: it decides";
  a->Tick(200000, end, 0.0);
  EXPECT_EQ(a->counters().decisions, 2) << "and it did";
}

TEST(RobotAgent, ADeferredDecisionKeepsTheGoalAndAsksAgainNextTick) {
  auto a = Agent("marvel", 0, 1);  // no weights: the planner only works under external control
  auto& planner = dynamic_cast<MarvelPlanner&>(a->mutable_planner());
  planner.SetExternal(true);
  std::vector<float> ranges;
  a->InsertScan(Scan(&ranges, 8.0f));
  a->Tick(0, {2.25, 5.25}, 0.0);
  ASSERT_TRUE(planner.awaiting());
  EXPECT_FALSE(a->goal().active);
  EXPECT_EQ(a->counters().decisions, 0) << "a deferral is not a decision";
  a->Tick(100000, {2.25, 5.25}, 0.0);  // no action yet: still waiting, not idling for idle_retry_s
  ASSERT_TRUE(planner.awaiting());
  planner.SetAction(0);
  a->Tick(200000, {2.25, 5.25}, 0.0);  // the next tick takes the action
  ASSERT_TRUE(a->goal().active);
  EXPECT_EQ(a->goal().goal, planner.graph().positions[0]);
  EXPECT_EQ(a->counters().decisions, 1);
  // The replan period comes due while driving: the agent keeps its goal while the planner waits.
  const AgentGoal before = a->goal();
  a->Tick(1300000, {2.5, 5.25}, 0.0);
  ASSERT_TRUE(planner.awaiting());
  EXPECT_TRUE(a->goal().active);
  EXPECT_EQ(a->goal().sequence, before.sequence) << "waiting changes nothing the controller sees";
  // The robot moved on before the action arrived: it drives to the chosen node all the same.
  const Eigen::Vector2d chosen = planner.graph().positions[0];
  planner.SetAction(0);
  a->Tick(1400000, {2.75, 5.25}, 0.0);
  ASSERT_TRUE(a->goal().active);
  EXPECT_EQ(a->goal().goal, chosen);
  EXPECT_EQ(a->counters().decisions, 2);
}

/// An agent driving to `first` (then `second`, if that is not blacklisted), at (2.25, 5.25) in free space.
struct CandidateAgent {
  CandidateAgent(const Eigen::Vector2d& first, const Eigen::Vector2d& second) {
    auto owned = std::make_unique<CandidatePlanner>(std::vector<Eigen::Vector2d>{first, second});
    planner = owned.get();
    agent = std::make_unique<RobotAgent>(0, 1, "frontier", MethodParams{}, RobotParams{}, AgentParams{}, Geometry(),
                                         std::move(owned), 7);
    agent->InsertScan(Scan(&ranges, 8.0f));
  }
  std::vector<float> ranges;
  CandidatePlanner* planner = nullptr;
  std::unique_ptr<RobotAgent> agent;
};

TEST(RobotAgent, AnUnreachableReportDropsTheCurrentGoalAndTheNextDecisionGoesElsewhere) {
  const Eigen::Vector2d first(6.25, 5.25), second(2.25, 8.25);
  CandidateAgent c(first, second);
  RobotAgent& a = *c.agent;
  const double tolerance = a.params().goal_tolerance_m, retry = a.params().idle_retry_s;
  a.Tick(0, {2.25, 5.25}, 0.0);
  ASSERT_TRUE(a.goal().active);
  ASSERT_EQ(a.goal().goal, first);
  const int64_t sequence = a.goal().sequence;
  const int64_t decisions = a.counters().decisions;
  // Reported as the controller's goal point, a little off (goal_t carries floats; Nav2 may round).
  const Eigen::Vector2d reported = first + Eigen::Vector2d(0.1, -0.1);
  EXPECT_TRUE(a.ReportGoalUnreachable(reported));
  ASSERT_EQ(c.planner->unreachable.size(), 1u);
  EXPECT_EQ(c.planner->unreachable[0], reported) << "the planner is told the reported point";
  EXPECT_EQ(a.goal().sequence, sequence) << "the output changes at the next tick";
  EXPECT_FALSE(a.ReportGoalUnreachable(reported)) << "a repeat finds no current goal to drop";
  // The next tick outputs the drop: a new sequence, no goal, and no decision before idle_retry_s.
  a.Tick(100000, {2.3, 5.25}, 0.0);
  EXPECT_EQ(a.goal().sequence, sequence + 1);
  EXPECT_FALSE(a.goal().active);
  EXPECT_TRUE(a.goal().path.empty());
  EXPECT_EQ(a.counters().decisions, decisions);
  a.Tick(static_cast<int64_t>((retry - 0.05) * 1e6), {2.3, 5.25}, 0.0);
  EXPECT_EQ(a.goal().sequence, sequence + 1) << "nothing new while waiting";
  EXPECT_FALSE(a.goal().active);
  // Then the planner decides again, and not for the blacklisted goal.
  a.Tick(static_cast<int64_t>((retry + 0.1) * 1e6), {2.3, 5.25}, 0.0);
  EXPECT_EQ(a.counters().decisions, decisions + 1);
  ASSERT_TRUE(a.goal().active);
  EXPECT_EQ(a.goal().sequence, sequence + 2);
  EXPECT_EQ(a.goal().goal, second);
  EXPECT_GE((a.goal().goal - first).norm(), tolerance);
}

TEST(RobotAgent, AnUnreachableReportFarFromTheCurrentGoalBlacklistsButKeepsTheGoal) {
  const Eigen::Vector2d first(6.25, 5.25), second(2.25, 8.25);
  CandidateAgent c(first, second);
  RobotAgent& a = *c.agent;
  a.Tick(0, {2.25, 5.25}, 0.0);
  ASSERT_EQ(a.goal().goal, first);
  const AgentGoal before = a.goal();
  // An earlier goal's late report: just beyond the tolerance of the current one.
  const Eigen::Vector2d elsewhere = first + Eigen::Vector2d(0.0, a.params().goal_tolerance_m + 0.05);
  EXPECT_FALSE(a.ReportGoalUnreachable(elsewhere));
  ASSERT_EQ(c.planner->unreachable.size(), 1u);
  EXPECT_EQ(c.planner->unreachable[0], elsewhere) << "blacklisted all the same";
  a.Tick(100000, {2.3, 5.25}, 0.0);
  EXPECT_TRUE(a.goal().active);
  EXPECT_EQ(a.goal().sequence, before.sequence);
  EXPECT_EQ(a.goal().goal, first);
  // A point that is not one is ignored.
  EXPECT_FALSE(a.ReportGoalUnreachable({std::nan(""), 5.25}));
  EXPECT_EQ(c.planner->unreachable.size(), 1u);
  a.Tick(200000, {2.35, 5.25}, 0.0);
  EXPECT_TRUE(a.goal().active);
  EXPECT_EQ(a.goal().sequence, before.sequence);
}

TEST(RobotAgent, AnUnreachableReportReachesARealPlannersBlacklist) {
  auto a = Agent("mcts", 0, 1);
  std::vector<float> ranges;
  a->InsertScan(Scan(&ranges, 8.0f));
  a->Tick(0, {2.25, 5.25}, 0.0);
  ASSERT_TRUE(a->goal().active);
  const auto* mcts = dynamic_cast<const MctsPlanner*>(&a->planner());
  ASSERT_NE(mcts, nullptr);
  const MctsNode* tree = mcts->root();
  ASSERT_NE(tree, nullptr) << "rooted at the goal by the decision";
  const auto unreachable = [&] { return a->planner().Diagnostics().at("goals_unreachable"); };
  const double before = unreachable();
  // A late report about an earlier goal: blacklisted, but agent and planner keep the current goal.
  const AgentGoal goal = a->goal();
  EXPECT_FALSE(a->ReportGoalUnreachable(goal.goal + Eigen::Vector2d(3.0, 0.0)));
  EXPECT_EQ(unreachable(), before + 1);
  EXPECT_EQ(mcts->root(), tree) << "the planner keeps its goal's tree";
  a->Tick(100000, {2.3, 5.25}, 0.0);
  EXPECT_TRUE(a->goal().active);
  EXPECT_EQ(a->goal().sequence, goal.sequence);
  EXPECT_EQ(a->goal().goal, goal.goal);
  // A report about the current goal: both give it up.
  EXPECT_TRUE(a->ReportGoalUnreachable(a->goal().goal));
  EXPECT_EQ(unreachable(), before + 2);
  EXPECT_EQ(mcts->root(), nullptr);
}

// A pose estimate that drifted past the map's edge (realistic robots near a border) is
// held on the edge: every planner still decides, from a cell of its map, instead of
// failing its path search (PathPlanner, mmpf) on a start outside the grid.
TEST(RobotAgent, APoseOffTheMapIsHeldOnItsEdge) {
  const struct {
    Eigen::Vector2d pose, held;
  } cases[] = {{{-0.02, 5.25}, {0.25, 5.25}},   // 2 cm past x = 0
               {{30.0, -4.0}, {19.75, 0.25}},   // far past a corner of the 20 x 10 m map
               {{2.25, 5.25}, {2.25, 5.25}}};   // on the map: kept as it is
  for (const char* method : {"frontier", "rrt", "mmpf", "dmce", "dmce+ppi+mh"}) {
    for (const auto& c : cases) {
      SCOPED_TRACE(std::string(method) + " at " + std::to_string(c.pose.x()) + ", " + std::to_string(c.pose.y()));
      auto a = Agent(method, 0, 1);
      std::vector<float> ranges;
      a->InsertScan(Scan(&ranges, 8.0f));
      ASSERT_NO_THROW(a->Tick(0, c.pose, 0.0));  // the first tick decides
      EXPECT_EQ(a->position(), c.held);
      EXPECT_EQ(a->counters().decisions, 1);
    }
  }
}

}  // namespace
}  // namespace dexplore
