#include "dexplore/common/method_traits.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace dexplore {
namespace {

// The rules every method had before the table (planner registry + CommsOf), written out independently.
TEST(MethodTraits, EveryMethodAndItsRules) {
  using P = PlannerKind;
  using U = PeerPlanUse;
  struct Want {
    const char* name;
    P planner;
    U peers;
    bool ppi, shares, latest;
    const char* relay;
    bool global_plans, global_maps;
    bool goal_intent = false;
  };
  const Want want[] = {
      {"dmce", P::kMcts, U::kSampleBuffer, false, true, false, "one-hop", false, false},
      {"dmce+gi", P::kMcts, U::kSampleBuffer, false, true, false, "one-hop", false, false, true},
      {"dmce+gi+mh", P::kMcts, U::kFreshest, false, true, true, "adaptive-gossip", false, false, true},
      {"dmce+mh", P::kMcts, U::kFreshest, false, true, true, "adaptive-gossip", false, false},
      {"dmce+ppi", P::kMcts, U::kSampleBuffer, true, true, false, "one-hop", false, false},
      {"dmce+ppi+mh", P::kMcts, U::kFreshest, true, true, true, "adaptive-gossip", false, false},
      {"dmce-global", P::kMcts, U::kSampleBuffer, false, true, false, "one-hop", true, true},
      {"dmce-global-plans", P::kMcts, U::kSampleBuffer, false, true, false, "one-hop", true, false},
      {"frontier", P::kFrontier, U::kNone, false, false, false, "", false, false},
      {"marvel", P::kMarvel, U::kNone, false, true, true, "one-hop", false, false},
      {"mcts", P::kMcts, U::kNone, false, false, false, "", false, false},
      {"mmpf", P::kMmpf, U::kNone, false, false, false, "", false, false},
      {"rrt", P::kRrt, U::kNone, false, false, false, "", false, false},
  };
  std::vector<std::string> names;
  for (const Want& w : want) {
    names.push_back(w.name);
    const MethodTraits& t = TraitsOf(w.name);
    EXPECT_EQ(t.name, w.name);
    EXPECT_EQ(t.planner, w.planner) << w.name;
    EXPECT_EQ(t.peer_plans, w.peers) << w.name;
    EXPECT_EQ(t.ppi, w.ppi) << w.name;
    EXPECT_EQ(t.shares_plans, w.shares) << w.name;
    EXPECT_EQ(t.latest_per_source, w.latest) << w.name;
    EXPECT_EQ(t.default_relay, w.relay) << w.name;
    EXPECT_EQ(t.global_plans, w.global_plans) << w.name;
    EXPECT_EQ(t.global_maps, w.global_maps) << w.name;
    EXPECT_EQ(t.goal_intent, w.goal_intent) << w.name;
    // An MCTS method replays peer plans iff it exchanges them (marvel reads them as node features).
    if (t.planner == PlannerKind::kMcts) {
      EXPECT_EQ(t.shares_plans, t.peer_plans != PeerPlanUse::kNone) << w.name;
    }
    if (t.goal_intent) {
      EXPECT_EQ(t.planner, PlannerKind::kMcts) << w.name << ": goal intent is an MCTS planner's";
    }
  }
  EXPECT_EQ(MethodNames(), names);  // every method, sorted
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
}

// mcts.peer_replay: "" keeps the method's replay, "buffer" / "freshest" override it for the
// DMCE family only, and the store follows the replay (a buffered replay needs a buffer).
TEST(MethodTraits, PeerReplayOverrideAndStoreRule) {
  using U = PeerPlanUse;
  EXPECT_EQ(PeerReplayOf(TraitsOf("dmce"), ""), U::kSampleBuffer);
  EXPECT_EQ(PeerReplayOf(TraitsOf("dmce+ppi"), ""), U::kSampleBuffer);
  EXPECT_EQ(PeerReplayOf(TraitsOf("dmce+mh"), ""), U::kFreshest);
  EXPECT_EQ(PeerReplayOf(TraitsOf("dmce+ppi"), "freshest"), U::kFreshest);
  EXPECT_EQ(PeerReplayOf(TraitsOf("dmce+ppi+mh"), "buffer"), U::kSampleBuffer);
  EXPECT_EQ(PeerReplayOf(TraitsOf("mcts"), "buffer"), U::kNone);  // no peer plans to replay
  EXPECT_FALSE(StoresLatestPerSource(TraitsOf("dmce+ppi"), ""));
  EXPECT_TRUE(StoresLatestPerSource(TraitsOf("dmce+ppi"), "freshest"));
  EXPECT_TRUE(StoresLatestPerSource(TraitsOf("dmce+mh"), ""));
  EXPECT_FALSE(StoresLatestPerSource(TraitsOf("dmce+mh"), "buffer"));
  EXPECT_TRUE(StoresLatestPerSource(TraitsOf("marvel"), "buffer"));  // not MCTS: its own rule
  EXPECT_THROW(PeerReplayOf(TraitsOf("dmce"), "newest"), std::invalid_argument);
}

TEST(MethodTraits, UnknownMethodListsTheKnownOnes) {
  try {
    TraitsOf("dmce+magic");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "unknown method 'dmce+magic'; choose one of: dmce, dmce+gi, dmce+gi+mh, dmce+mh, dmce+ppi, dmce+ppi+mh, dmce-global, "
              "dmce-global-plans, frontier, marvel, mcts, mmpf, rrt");
  }
  EXPECT_THROW(TraitsOf(""), std::invalid_argument);
}

}  // namespace
}  // namespace dexplore
