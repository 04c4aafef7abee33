#include "dexplore/gossip/plan_codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <dexplore_msgs/plan_intent_t.hpp>
#include <dexplore_msgs/plan_t.hpp>
#include <limits>

#include "dexplore/common/rng.h"
#include "dexplore/gossip/plan_gossip.h"

namespace dexplore {
namespace {

PeerPlan Sample(int source = 2, int sender = 2, int hops = 0, double t = 12.3) {
  PeerPlan p;
  p.source_id = source;
  p.sender_id = sender;
  p.hop_count = hops;
  p.sequence = 41;
  p.generation_time_s = t;
  p.source_utime = Micros(t);
  p.waypoints = {{1.5, 2.25}, {7.5, 2.25}, {7.5, 8.0}};
  return p;
}

PlanLimits Limits(int robots = 5) {
  PlanLimits l;
  l.num_robots = robots;
  l.check_map = true;
  l.map.width = 100;
  l.map.height = 100;
  l.map.resolution = 0.5;  // [0, 50) m square
  return l;
}

// Re-encodes a real plan_t (or plan_intent_t) with one field changed (bypassing EncodePlan's checks).
template <typename Message>
std::vector<uint8_t> Raw(const Message& msg) {
  std::vector<uint8_t> out(static_cast<size_t>(msg.getEncodedSize()));
  msg.encode(out.data(), 0, static_cast<int>(out.size()));
  return out;
}
dexplore_msgs::plan_t Msg() {
  dexplore_msgs::plan_t m;
  m.utime = 12300000;
  m.source_id = 2;
  m.sender_id = 2;
  m.hop_count = 0;
  m.age_us = 0;
  m.sequence = 41;
  m.num_waypoints = 2;
  m.x = {1.0f, 2.0f};
  m.y = {3.0f, 4.0f};
  return m;
}

PlanReject Decode(const std::vector<uint8_t>& b, double now = 20.0, int transmitter = -1) {
  PeerPlan out;
  return DecodePlan(b.data(), b.size(), Limits(), now, &out, transmitter);
}

TEST(PlanCodec, RoundTripIsRealLcm) {
  const PeerPlan p = Sample();
  const std::vector<uint8_t> bytes = EncodePlan(p, 12.8);  // sent 0.5 s after its generation
  EXPECT_EQ(bytes.size(), static_cast<size_t>(EncodedPlanSize(3)));
  EXPECT_EQ(EncodedPlanSize(3), 72);
  dexplore_msgs::plan_t msg;  // the generated type reads our bytes
  ASSERT_EQ(msg.decode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
  EXPECT_EQ(msg.utime, 12300000);
  EXPECT_EQ(msg.age_us, 500000);
  EXPECT_EQ(msg.num_waypoints, 3);
  EXPECT_FLOAT_EQ(msg.y[2], 8.0f);

  PeerPlan out;
  // On a receiver whose clock reads 1000 s more: the age, not the stamp, places the generation.
  ASSERT_EQ(DecodePlan(bytes.data(), bytes.size(), Limits(), 1013.0, &out), PlanReject::kNone);
  EXPECT_EQ(out.source_id, 2);
  EXPECT_EQ(out.sender_id, 2);
  EXPECT_EQ(out.hop_count, 0);
  EXPECT_EQ(out.sequence, 41);
  EXPECT_NEAR(out.generation_time_s, 1012.5, 1e-9);
  EXPECT_EQ(out.source_utime, 12300000);
  EXPECT_EQ(out.received_time_s, 1013.0);
  ASSERT_EQ(out.waypoints.size(), 3u);
  EXPECT_EQ(out.waypoints[1], Eigen::Vector2d(7.5, 2.25));
  EXPECT_THROW(EncodePlan(PeerPlan{}, 0.0), std::invalid_argument);
}

// DecodePlan reads the fields in place: what LCM's decoder reads, for random
// plans (odd floats included: negative zero, tiny, huge within the map).
TEST(PlanCodec, FieldsAreWhatLcmDecodes) {
  Rng rng(77);
  const PlanLimits limits = Limits();
  int accepted = 0;
  for (int trial = 0; trial < 500; ++trial) {
    dexplore_msgs::plan_t m;
    m.utime = static_cast<int64_t>(rng.UniformInt(20000000)) * (trial % 3 == 0 ? -1 : 1);
    m.source_id = static_cast<int32_t>(rng.UniformInt(5));
    m.sender_id = static_cast<int32_t>(rng.UniformInt(5));
    m.hop_count = m.sender_id == m.source_id ? static_cast<int32_t>(rng.UniformInt(3)) : 1 + static_cast<int32_t>(rng.UniformInt(2));
    m.sequence = static_cast<int64_t>(rng.NextU64());
    m.age_us = static_cast<int64_t>(rng.UniformInt(20000000));
    m.num_waypoints = 1 + static_cast<int32_t>(rng.UniformInt(12));
    for (int k = 0; k < m.num_waypoints; ++k) {
      const double r = rng.Uniform();
      m.x.push_back(r < 0.1 ? -0.0f : r < 0.2 ? 1e-30f : static_cast<float>(rng.Uniform(0.0, 50.0)));
      m.y.push_back(static_cast<float>(rng.Uniform(0.0, 50.0)));
    }
    const std::vector<uint8_t> bytes = Raw(m);
    dexplore_msgs::plan_t lcm;
    ASSERT_EQ(lcm.decode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
    PeerPlan out;
    if (DecodePlan(bytes.data(), bytes.size(), limits, 25.0, &out) != PlanReject::kNone) continue;
    ++accepted;
    EXPECT_EQ(out.source_id, lcm.source_id);
    EXPECT_EQ(out.sender_id, lcm.sender_id);
    EXPECT_EQ(out.hop_count, lcm.hop_count);
    EXPECT_EQ(out.sequence, lcm.sequence);
    EXPECT_EQ(out.source_utime, lcm.utime);
    EXPECT_EQ(out.generation_time_s, static_cast<double>(25000000 - lcm.age_us) * 1e-6);
    ASSERT_EQ(out.waypoints.size(), static_cast<size_t>(lcm.num_waypoints));
    for (int k = 0; k < lcm.num_waypoints; ++k) {
      EXPECT_EQ(out.waypoints[static_cast<size_t>(k)].x(), static_cast<double>(lcm.x[static_cast<size_t>(k)]));
      EXPECT_EQ(out.waypoints[static_cast<size_t>(k)].y(), static_cast<double>(lcm.y[static_cast<size_t>(k)]));
      EXPECT_EQ(std::signbit(out.waypoints[static_cast<size_t>(k)].x()), std::signbit(lcm.x[static_cast<size_t>(k)]));
    }
  }
  EXPECT_GT(accepted, 100);
}

TEST(PlanCodec, RelayCopyKeepsSourceAndTime) {
  const PeerPlan p = Sample(3, 1, 1, 4.5);
  const PeerPlan r = RelayCopy(p, 4);
  EXPECT_EQ(r.source_id, 3);
  EXPECT_EQ(r.sender_id, 4);
  EXPECT_EQ(r.hop_count, 2);
  EXPECT_EQ(r.sequence, p.sequence);
  EXPECT_EQ(r.generation_time_s, 4.5);
  EXPECT_EQ(r.waypoints, p.waypoints);
}

// The in-place reads agree with what lcm decodes (the offsets are plan_t's layout).
TEST(PlanCodec, PeekedHopAndHeaderOffsetsMatchTheDecodedMessage) {
  for (const int hops : {0, 1, 7, 123456}) {
    const std::vector<uint8_t> bytes = EncodePlan(Sample(3, 1, hops), 13.0);
    int32_t hop = -1;
    ASSERT_TRUE(PeekPlanHop(bytes.data(), bytes.size(), &hop));
    dexplore_msgs::plan_t msg;
    ASSERT_GT(msg.decode(bytes.data(), 0, static_cast<int>(bytes.size())), 0);
    EXPECT_EQ(hop, msg.hop_count);
    EXPECT_EQ(hop, hops);
    uint8_t edited[plan_layout::kAgeAt];
    std::memcpy(edited, bytes.data(), sizeof edited);
    edited[plan_layout::kSourceAt + 3] ^= 1;  // the low bytes of source_id and sender_id
    edited[plan_layout::kSenderAt + 3] ^= 2;
    EXPECT_TRUE(PeekPlanHop(edited, sizeof edited, &hop));  // header only is enough
    EXPECT_EQ(hop, hops);
  }
  int32_t hop = 99;
  const std::vector<uint8_t> bytes = EncodePlan(Sample(), 13.0);
  EXPECT_FALSE(PeekPlanHop(bytes.data(), plan_layout::kAgeAt - 1, &hop));
  EXPECT_FALSE(PeekPlanHop(nullptr, 0, &hop));
  EXPECT_EQ(hop, 99);
}

TEST(PlanCodec, RejectsEachKindOfBadMessage) {
  auto m = Msg();
  EXPECT_EQ(Decode(Raw(m)), PlanReject::kNone);

  auto bytes = Raw(m);
  bytes[0] ^= 0x40;  // fingerprint
  EXPECT_EQ(Decode(bytes), PlanReject::kMalformed);
  // Another type's bytes are malformed even where the count would be absurd.
  bytes[static_cast<size_t>(EncodedPlanSize(0)) - 4] = 0x7f;
  EXPECT_EQ(Decode(bytes), PlanReject::kMalformed);
  bytes = Raw(m);
  bytes.pop_back();
  EXPECT_EQ(Decode(bytes), PlanReject::kMalformed);
  bytes = Raw(m);
  bytes.push_back(0);
  EXPECT_EQ(Decode(bytes), PlanReject::kMalformed);
  EXPECT_EQ(Decode({}), PlanReject::kMalformed);

  for (int32_t n : {0, -1, -2147483647 - 1, 65, 2147483647}) {
    bytes = Raw(m);
    const uint32_t u = static_cast<uint32_t>(n);  // patch num_waypoints (big-endian at byte 44)
    bytes[44] = uint8_t(u >> 24), bytes[45] = uint8_t(u >> 16), bytes[46] = uint8_t(u >> 8), bytes[47] = uint8_t(u);
    EXPECT_EQ(Decode(bytes), PlanReject::kBadCount) << n;
  }
  auto big = m;  // a consistent message with too many waypoints
  big.num_waypoints = 65;
  big.x.assign(65, 1.0f);
  big.y.assign(65, 1.0f);
  EXPECT_EQ(Decode(Raw(big)), PlanReject::kBadCount);

  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                    -std::numeric_limits<float>::infinity()}) {
    auto n = m;
    n.y[1] = bad;
    EXPECT_EQ(Decode(Raw(n)), PlanReject::kNonFinite);
  }
  for (float out : {-0.01f, 50.0f, 1e30f}) {
    auto o = m;
    o.x[0] = out;
    EXPECT_EQ(Decode(Raw(o)), PlanReject::kOutOfMap) << out;
  }
  auto h = m;
  h.hop_count = -1;
  EXPECT_EQ(Decode(Raw(h)), PlanReject::kBadHopCount);
  h.hop_count = 65;
  h.sender_id = 3;
  EXPECT_EQ(Decode(Raw(h)), PlanReject::kBadHopCount);
  h.hop_count = 0;  // a first-hop copy must come from its source
  EXPECT_EQ(Decode(Raw(h)), PlanReject::kBadHopCount);
  h.hop_count = 1;
  EXPECT_EQ(Decode(Raw(h)), PlanReject::kNone);
  EXPECT_EQ(Decode(Raw(h), 20.0, 3), PlanReject::kNone);
  EXPECT_EQ(Decode(Raw(h), 20.0, 4), PlanReject::kBadId);  // sender is not the transmitter

  for (int id : {-1, 5, 1000}) {
    auto s = m;
    s.source_id = s.sender_id = id;
    EXPECT_EQ(Decode(Raw(s)), PlanReject::kBadId) << id;
  }
  auto f = m;
  f.age_us = -1;  // a negative age claims the future
  EXPECT_EQ(Decode(Raw(f)), PlanReject::kFromFuture);
  f.age_us = std::numeric_limits<int64_t>::max();
  EXPECT_EQ(Decode(Raw(f)), PlanReject::kFromFuture);
  f.age_us = 0;
  f.utime = std::numeric_limits<int64_t>::max();  // the source's clock is its own: any stamp identifies
  EXPECT_EQ(Decode(Raw(f)), PlanReject::kNone);
}

TEST(PlanCodec, WithoutMapOnlyAbsurdCoordinatesAreOutOfMap) {
  PlanLimits l = Limits();
  l.check_map = false;
  auto m = Msg();
  m.x[0] = -500.0f;
  PeerPlan out;
  auto b = Raw(m);
  EXPECT_EQ(DecodePlan(b.data(), b.size(), l, 20.0, &out), PlanReject::kNone);
  m.x[0] = 3e7f;
  b = Raw(m);
  EXPECT_EQ(DecodePlan(b.data(), b.size(), l, 20.0, &out), PlanReject::kOutOfMap);
}

// Property: whatever the bytes, decoding never crashes or throws, every
// accepted plan satisfies the invariants, and every rejection is counted.
TEST(PlanCodecFuzz, RandomAndMutatedMessagesAreRejectedAndCounted) {
  Rng rng(2024);
  GossipParams params;
  PlanGossip gossip(params, StoreMode::kLatestPerSource, false, 5, nullptr);
  const PlanLimits limits = Limits();
  gossip.SetMapGeometry(limits.map);
  int64_t rejected = 0, accepted = 0;
  std::vector<uint8_t> bytes;
  for (int i = 0; i < 30000; ++i) {
    const double now = 20.0 + 0.01 * i;
    const int kind = static_cast<int>(rng.UniformInt(4));
    if (kind == 0) {  // pure noise, sometimes with the right fingerprint
      bytes.resize(rng.UniformInt(200));
      for (auto& b : bytes) b = static_cast<uint8_t>(rng.UniformInt(256));
      if (bytes.size() >= 8 && rng.Uniform() < 0.5) {
        const auto good = Raw(Msg());
        std::memcpy(bytes.data(), good.data(), 8);
      }
    } else {  // a valid message, then mutated
      dexplore_msgs::plan_t m;
      m.utime = static_cast<int64_t>((now - rng.Uniform(-1.0, 10.0)) * 1e6);
      m.age_us = static_cast<int64_t>(rng.Uniform(-1.0, 10.0) * 1e6);
      m.source_id = static_cast<int32_t>(rng.UniformInt(7)) - 1;
      m.sender_id = rng.Uniform() < 0.7 ? m.source_id : static_cast<int32_t>(rng.UniformInt(7)) - 1;
      m.hop_count = static_cast<int32_t>(rng.UniformInt(5)) - 1;
      m.sequence = static_cast<int64_t>(rng.NextU64());
      m.num_waypoints = static_cast<int32_t>(rng.Uniform() < 0.05 ? 65 + rng.UniformInt(10) : rng.UniformInt(12));
      for (int k = 0; k < m.num_waypoints; ++k) {
        const double r = rng.Uniform();
        m.x.push_back(r < 0.005 ? std::nanf("") : static_cast<float>(rng.Uniform(0.0, 50.0)));
        m.y.push_back(r > 0.995 ? INFINITY : static_cast<float>(rng.Uniform(r < 0.01 ? 50.0 : 0.0, 50.0 + r)));
      }
      bytes = Raw(m);
      if (kind == 2) {  // bit flips
        for (int f = 0; f < 1 + static_cast<int>(rng.UniformInt(4)); ++f)
          bytes[rng.UniformInt(bytes.size())] ^= static_cast<uint8_t>(1u << rng.UniformInt(8));
      } else if (kind == 3) {  // truncation or extension
        if (rng.Uniform() < 0.5) bytes.resize(rng.UniformInt(bytes.size()));
        else bytes.resize(bytes.size() + 1 + rng.UniformInt(16), 0xAB);
      }
    }
    PeerPlan out;
    const PlanReject verdict = DecodePlan(bytes.data(), bytes.size(), limits, now, &out);
    if (verdict == PlanReject::kNone) {
      ++accepted;
      EXPECT_GE(out.source_id, 0);
      EXPECT_LT(out.source_id, 5);
      EXPECT_GE(out.sender_id, 0);
      EXPECT_LT(out.sender_id, 5);
      EXPECT_GE(out.hop_count, 0);
      EXPECT_LE(out.generation_time_s, now + 1e-6);
      ASSERT_GE(out.waypoints.size(), 1u);
      EXPECT_LE(out.waypoints.size(), 64u);
      for (const auto& w : out.waypoints) EXPECT_TRUE(limits.map.Contains(w));
    } else {
      ++rejected;
    }
    const int receiver = static_cast<int>(rng.UniformInt(5));
    const PlanReject g = gossip.Receive(receiver, -1, bytes.data(), bytes.size(), now);
    if (verdict != PlanReject::kNone) {
      EXPECT_EQ(g, verdict);
    }
  }
  EXPECT_GT(accepted, 1000);
  EXPECT_GT(rejected, 10000);
  // The layer counted every rejection (decoder verdicts plus stale plans) by reason.
  EXPECT_EQ(gossip.reject_counts().total(), gossip.stats().rejected);
  EXPECT_GE(gossip.stats().rejected, rejected);
  for (int r = 1; r < kNumPlanRejects; ++r)
    EXPECT_GT(gossip.reject_counts().by_reason[static_cast<size_t>(r)], 0) << PlanRejectName(PlanReject(r));
  // Nothing invalid got into any store.
  for (int r = 0; r < 5; ++r)
    for (const PeerPlan& p : gossip.PlansFor(r, 20.0 + 0.01 * 30000))
      for (const auto& w : p.waypoints) EXPECT_TRUE(limits.map.Contains(w));
}

// ---------------------------------------------------------------- plan_intent_t

PeerPlan WithIntent(PeerPlan p) {
  p.has_intent = true;
  p.intent.radius_m = 6.0;
  p.intent.points = {{9.0, 8.5}, {12.0, 8.5}};
  return p;
}

// Msg()'s plan with two claimed points (plan_t's fields, then the intent).
dexplore_msgs::plan_intent_t IntentMsg() {
  const dexplore_msgs::plan_t p = Msg();
  dexplore_msgs::plan_intent_t m;
  m.utime = p.utime;
  m.source_id = p.source_id;
  m.sender_id = p.sender_id;
  m.hop_count = p.hop_count;
  m.age_us = p.age_us;
  m.sequence = p.sequence;
  m.num_waypoints = p.num_waypoints;
  m.x = p.x;
  m.y = p.y;
  m.claim_radius_m = 4.0f;
  m.num_claims = 2;
  m.claim_x = {5.0f, 6.0f};
  m.claim_y = {7.0f, 8.0f};
  return m;
}

// A plan with an intent goes as a plan_intent_t that the generated type reads, and
// decodes back whole; its size is what EncodedSizeOf (the byte-budget relay) says.
TEST(PlanIntentCodec, RoundTripIsRealLcm) {
  const PeerPlan p = WithIntent(Sample());
  const std::vector<uint8_t> bytes = EncodePlan(p, 12.8);
  EXPECT_EQ(bytes.size(), static_cast<size_t>(EncodedPlanIntentSize(3, 2)));
  EXPECT_EQ(EncodedPlanIntentSize(3, 2), 72 + 8 + 16);
  EXPECT_EQ(EncodedSizeOf(p), EncodedPlanIntentSize(3, 2));
  EXPECT_EQ(EncodedSizeOf(Sample()), EncodedPlanSize(3));
  EXPECT_TRUE(IsPlanMessage(bytes.data(), bytes.size()));
  dexplore_msgs::plan_intent_t msg;
  ASSERT_EQ(msg.decode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
  EXPECT_EQ(msg.age_us, 500000);
  EXPECT_EQ(msg.num_claims, 2);
  EXPECT_FLOAT_EQ(msg.claim_radius_m, 6.0f);
  EXPECT_FLOAT_EQ(msg.claim_x[1], 12.0f);
  PeerPlan out;
  ASSERT_EQ(DecodePlan(bytes.data(), bytes.size(), Limits(), 13.0, &out), PlanReject::kNone);
  EXPECT_TRUE(out.has_intent);
  EXPECT_EQ(out.intent, p.intent);
  EXPECT_EQ(out.waypoints, p.waypoints);
  EXPECT_EQ(out.sequence, 41);
  // The same header layout as plan_t: offsets and the hop peek hold for both types.
  int32_t hop = -1;
  ASSERT_TRUE(PeekPlanHop(bytes.data(), bytes.size(), &hop));
  EXPECT_EQ(hop, 0);
  // An empty intent is still a plan_intent_t ("no claim now"), and a plan_t has none.
  PeerPlan none = Sample();
  none.has_intent = true;
  const std::vector<uint8_t> empty = EncodePlan(none, 12.8);
  EXPECT_EQ(empty.size(), static_cast<size_t>(EncodedPlanIntentSize(3, 0)));
  ASSERT_EQ(DecodePlan(empty.data(), empty.size(), Limits(), 13.0, &out), PlanReject::kNone);
  EXPECT_TRUE(out.has_intent);
  EXPECT_TRUE(out.intent.empty());
  const std::vector<uint8_t> old = EncodePlan(Sample(), 12.8);
  ASSERT_EQ(DecodePlan(old.data(), old.size(), Limits(), 13.0, &out), PlanReject::kNone);
  EXPECT_FALSE(out.has_intent);
  EXPECT_TRUE(out.intent.empty()) << "a plan_t after a plan_intent_t leaves no intent behind";
}

TEST(PlanIntentCodec, ARelayedCopyKeepsTheIntentAndItsType) {
  GossipParams params;
  PlanGossip gossip(params, StoreMode::kLatestPerSource, false, 3, std::make_shared<FloodLatestRelay>());
  gossip.SetMapGeometry(Limits().map);
  const PeerPlan p = WithIntent(Sample(0, 0, 0, 20.0));
  const std::vector<uint8_t> bytes = EncodePlan(p, 20.0);
  ASSERT_EQ(gossip.Receive(1, 0, bytes.data(), bytes.size(), 20.0), PlanReject::kNone);
  // Robot 1 relays what it holds to robot 2: a plan_intent_t with hop 1 and the same claims.
  gossip.Exchange(20.5, {{}, {2}, {1}}, {{}, {}, {}});
  const std::vector<PeerPlan>& held = gossip.PlansFor(2, 20.5);
  ASSERT_EQ(held.size(), 1u);
  EXPECT_EQ(held[0].source_id, 0);
  EXPECT_EQ(held[0].hop_count, 1);
  EXPECT_TRUE(held[0].has_intent);
  EXPECT_EQ(held[0].intent, p.intent);
}

TEST(PlanIntentCodec, RejectsEachKindOfBadIntent) {
  const auto decode = [](const dexplore_msgs::plan_intent_t& m) {
    const std::vector<uint8_t> b = Raw(m);
    PeerPlan out;
    return DecodePlan(b.data(), b.size(), Limits(), 20.0, &out);
  };
  EXPECT_EQ(decode(IntentMsg()), PlanReject::kNone);
  auto m = IntentMsg();
  m.claim_radius_m = -1.0f;
  EXPECT_EQ(decode(m), PlanReject::kBadCount);
  m = IntentMsg();
  m.claim_radius_m = 1000.0f;
  EXPECT_EQ(decode(m), PlanReject::kBadCount);
  m = IntentMsg();
  m.claim_radius_m = std::nanf("");
  EXPECT_EQ(decode(m), PlanReject::kNonFinite);
  m = IntentMsg();
  m.claim_y[1] = INFINITY;
  EXPECT_EQ(decode(m), PlanReject::kNonFinite);
  m = IntentMsg();
  m.claim_x[0] = 75.0f;  // the map is [0, 50) m
  EXPECT_EQ(decode(m), PlanReject::kOutOfMap);
  m = IntentMsg();
  m.num_claims = 65;
  m.claim_x.assign(65, 1.0f);
  m.claim_y.assign(65, 1.0f);
  EXPECT_EQ(decode(m), PlanReject::kBadCount);
  // A hostile count never allocates: a huge or negative num_claims in short bytes.
  std::vector<uint8_t> b = Raw(IntentMsg());
  const size_t count_at = static_cast<size_t>(EncodedPlanSize(2)) + 4;
  for (const uint32_t hostile : {0x7FFFFFFFu, 0xFFFFFFFFu, 3u}) {
    std::vector<uint8_t> h = b;
    for (int k = 0; k < 4; ++k) h[count_at + static_cast<size_t>(k)] = static_cast<uint8_t>(hostile >> (24 - 8 * k));
    PeerPlan out;
    const PlanReject r = DecodePlan(h.data(), h.size(), Limits(), 20.0, &out);
    EXPECT_TRUE(r == PlanReject::kBadCount || r == PlanReject::kMalformed) << PlanRejectName(r);
  }
  // Truncated anywhere, or with trailing bytes: malformed.
  for (size_t cut = 0; cut < b.size(); ++cut) {
    PeerPlan out;
    EXPECT_NE(DecodePlan(b.data(), cut, Limits(), 20.0, &out), PlanReject::kNone) << cut;
  }
  b.push_back(0);
  PeerPlan out;
  EXPECT_EQ(DecodePlan(b.data(), b.size(), Limits(), 20.0, &out), PlanReject::kMalformed);
}

TEST(PlanIntentCodecFuzz, MutatedIntentMessagesNeverGetAnythingInvalidIn) {
  Rng rng(404);
  const PlanLimits limits = Limits();
  int accepted = 0, rejected = 0;
  for (int i = 0; i < 20000; ++i) {
    dexplore_msgs::plan_intent_t m = IntentMsg();
    m.num_claims = static_cast<int32_t>(rng.UniformInt(70));
    m.claim_x.clear();
    m.claim_y.clear();
    for (int k = 0; k < m.num_claims; ++k) {
      m.claim_x.push_back(static_cast<float>(rng.Uniform(-1.0, 51.0)));
      m.claim_y.push_back(static_cast<float>(rng.Uniform(0.0, 50.0)));
    }
    m.claim_radius_m = static_cast<float>(rng.Uniform(-2.0, 120.0));
    std::vector<uint8_t> bytes = Raw(m);
    for (int f = 0; f < static_cast<int>(rng.UniformInt(3)); ++f)
      bytes[rng.UniformInt(bytes.size())] ^= static_cast<uint8_t>(1u << rng.UniformInt(8));
    if (rng.Uniform() < 0.2) bytes.resize(rng.UniformInt(bytes.size()));
    PeerPlan out;
    if (DecodePlan(bytes.data(), bytes.size(), limits, 20.0, &out) != PlanReject::kNone) {
      ++rejected;
      continue;
    }
    ++accepted;
    ASSERT_TRUE(out.has_intent);
    EXPECT_LE(out.intent.points.size(), 64u);
    EXPECT_GE(out.intent.radius_m, 0.0);
    EXPECT_LE(out.intent.radius_m, limits.max_claim_radius_m);
    for (const auto& q : out.intent.points) EXPECT_TRUE(limits.map.Contains(q));
  }
  EXPECT_GT(accepted, 1000);
  EXPECT_GT(rejected, 1000);
}

}  // namespace
}  // namespace dexplore
