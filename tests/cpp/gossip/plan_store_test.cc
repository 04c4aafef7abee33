#include "dexplore/gossip/plan_store.h"

#include <gtest/gtest.h>

#include "dexplore/common/rng.h"
#include "dexplore/gossip/plan_codec.h"

namespace dexplore {
namespace {

PeerPlan Plan(int source, double t, int64_t seq, int hops = 0, int sender = -1) {
  PeerPlan p;
  p.source_id = source;
  p.sender_id = sender < 0 ? source : sender;
  p.hop_count = hops;
  p.sequence = seq;
  p.generation_time_s = t;
  p.waypoints = {{double(source), t}};
  return p;
}

TEST(PlanStore, LatestGenerationTimeWins) {
  PlanStore store(0, 4, StoreMode::kLatestPerSource, 10, 5.0);
  EXPECT_EQ(store.Offer(Plan(1, 10.0, 5), 10.0), OfferResult::kNew);
  EXPECT_EQ(store.Offer(Plan(1, 9.0, 4, 2, 3), 10.5), OfferResult::kOlder);  // an older copy via a relay
  EXPECT_EQ(store.Offer(Plan(1, 10.0, 5, 1, 2), 10.5), OfferResult::kDuplicate);
  EXPECT_EQ(store.Offer(Plan(1, 11.0, 6, 3, 2), 11.0), OfferResult::kNew);  // newer, even with more hops
  ASSERT_EQ(store.Plans(11.0).size(), 1u);
  EXPECT_EQ(store.Plans(11.0)[0].sequence, 6);
  EXPECT_EQ(store.Plans(11.0)[0].hop_count, 3);
  EXPECT_EQ(store.Offer(Plan(0, 11.0, 9), 11.0), OfferResult::kOwn);
  EXPECT_EQ(store.Offer(Plan(2, 11.0, 1), 11.0), OfferResult::kNew);
  const auto latest = store.Latest(11.0);
  ASSERT_EQ(latest.size(), 2u);
  EXPECT_EQ(latest[0]->source_id, 1);
  EXPECT_EQ(latest[1]->source_id, 2);
}

TEST(PlanStore, StalePlansAreDroppedInLatestMode) {
  PlanStore store(0, 3, StoreMode::kLatestPerSource, 10, 5.0);
  EXPECT_EQ(store.Offer(Plan(1, 1.0, 1), 6.5), OfferResult::kStale);
  EXPECT_EQ(store.Offer(Plan(1, 2.0, 2), 7.0), OfferResult::kNew);  // age 5.0: still fresh
  EXPECT_EQ(store.Offer(Plan(2, 6.0, 1), 7.0), OfferResult::kNew);
  EXPECT_EQ(store.Plans(7.0).size(), 2u);
  EXPECT_EQ(store.Plans(7.1).size(), 1u);  // robot 1's plan turned 5.1 s old
  EXPECT_EQ(store.Plans(7.1)[0].source_id, 2);
  EXPECT_EQ(store.NewestFrom(1), nullptr);
  EXPECT_EQ(store.Plans(11.5).size(), 0u);
}

TEST(PlanStore, DmceBufferKeepsLastTenPerPeerWithoutExpiry) {
  PlanStore store(2, 3, StoreMode::kBufferPerSource, 10, 5.0);
  for (int i = 0; i < 15; ++i) EXPECT_EQ(store.Offer(Plan(0, 0.5 * i, i), 0.5 * i), OfferResult::kNew);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(store.Offer(Plan(1, 0.5 * i, i), 0.5 * i), OfferResult::kNew);
  EXPECT_EQ(store.Offer(Plan(0, 7.0, 14), 8.0), OfferResult::kDuplicate);
  const auto& plans = store.Plans(1000.0);  // no expiry
  ASSERT_EQ(plans.size(), 13u);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(plans[static_cast<size_t>(i)].source_id, 0);
    EXPECT_EQ(plans[static_cast<size_t>(i)].sequence, 5 + i);  // oldest first, the first five evicted
  }
  EXPECT_EQ(plans[10].source_id, 1);
}

// Property: under any arrival order, the latest store holds, per source, the
// newest fresh plan offered so far, with its source id and generation time untouched.
TEST(PlanStore, RandomArrivalsKeepTheNewestPerSource) {
  Rng rng(5);
  PlanStore store(0, 6, StoreMode::kLatestPerSource, 10, 5.0);
  std::vector<double> newest(6, -1e300);
  double now = 0.0;
  for (int i = 0; i < 5000; ++i) {
    now += rng.Uniform(0.0, 0.2);
    const int source = 1 + static_cast<int>(rng.UniformInt(5));
    const double t = now - rng.Uniform(0.0, 7.0);
    const int64_t seq = static_cast<int64_t>(std::llround(t * 1000));
    PeerPlan relayed = RelayCopy(RelayCopy(Plan(source, t, seq), 3), 4);
    const OfferResult r = store.Offer(relayed, now);
    const bool fresh = now - t <= 5.0 + 1e-9;
    if (fresh && t > newest[static_cast<size_t>(source)]) {
      EXPECT_EQ(r, OfferResult::kNew);
      newest[static_cast<size_t>(source)] = t;
    } else {
      EXPECT_NE(r, OfferResult::kNew);
    }
    for (const PeerPlan& p : store.Plans(now)) {
      EXPECT_EQ(p.generation_time_s, newest[static_cast<size_t>(p.source_id)]);
      EXPECT_EQ(p.waypoints[0].x(), p.source_id);
      EXPECT_EQ(p.hop_count, 2);
      EXPECT_EQ(p.sender_id, 4);
      EXPECT_LE(now - p.generation_time_s, 5.0 + 1e-9);
    }
  }
}

TEST(PlanStore, RejectsBadConstruction) {
  EXPECT_THROW(PlanStore(3, 3, StoreMode::kLatestPerSource), std::invalid_argument);
  EXPECT_THROW(PlanStore(0, 3, StoreMode::kBufferPerSource, 0), std::invalid_argument);
  EXPECT_THROW(PlanStore(0, 0, StoreMode::kBufferPerSource), std::invalid_argument);
}

}  // namespace
}  // namespace dexplore
