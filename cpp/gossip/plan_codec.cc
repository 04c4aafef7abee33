#include "dexplore/gossip/plan_codec.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <dexplore_msgs/plan_intent_t.hpp>
#include <dexplore_msgs/plan_t.hpp>
#include <stdexcept>

#include "dexplore/gossip/messages.h"

namespace dexplore {

const char* PlanRejectName(PlanReject reason) {
  switch (reason) {
    case PlanReject::kNone: return "none";
    case PlanReject::kMalformed: return "malformed";
    case PlanReject::kBadCount: return "bad_count";
    case PlanReject::kNonFinite: return "non_finite";
    case PlanReject::kOutOfMap: return "out_of_map";
    case PlanReject::kBadHopCount: return "bad_hop_count";
    case PlanReject::kBadId: return "bad_id";
    case PlanReject::kFromFuture: return "from_future";
    case PlanReject::kStale: return "stale";
  }
  return "unknown";
}

int64_t RejectCounts::total() const {
  int64_t sum = 0;
  for (size_t i = 1; i < by_reason.size(); ++i) sum += by_reason[i];
  return sum;
}

namespace {
/// plan_t's fields (shared by plan_intent_t) of `plan` as sent at `now_s`.
template <typename Message>
void FillPlanFields(const PeerPlan& plan, double now_s, Message* msg) {
  const size_t n = plan.waypoints.size();
  msg->utime = plan.source_utime;
  msg->source_id = plan.source_id;
  msg->sender_id = plan.sender_id;
  msg->hop_count = plan.hop_count;
  // In whole microseconds of both clock readings, so that a receiver at the sender's
  // instant recovers the generation time exactly (simulation: one clock, no transit).
  msg->age_us = Micros(now_s) - Micros(plan.generation_time_s);  // negative: a receiver rejects it
  msg->sequence = plan.sequence;
  msg->num_waypoints = static_cast<int32_t>(n);
  msg->x.resize(n);
  msg->y.resize(n);
  for (size_t i = 0; i < n; ++i) {
    msg->x[i] = static_cast<float>(plan.waypoints[i].x());
    msg->y[i] = static_cast<float>(plan.waypoints[i].y());
  }
}

template <typename Message>
void EncodeInto(Message* msg, std::vector<uint8_t>* out) {
  const int size = msg->getEncodedSize();
  out->resize(static_cast<size_t>(size));
  if (msg->encode(out->data(), 0, size) != size) throw std::runtime_error("EncodePlan: lcm encode failed");
}
}  // namespace

void EncodePlan(const PeerPlan& plan, double now_s, std::vector<uint8_t>* out) {
  const size_t n = plan.waypoints.size();
  if (n == 0 || n > (size_t{1} << 20))
    throw std::invalid_argument("EncodePlan: a plan needs 1 to 2^20 waypoints, got " + std::to_string(n));
  // Kept per thread: every robot encodes its relays each publish, and the arrays keep their storage.
  if (!plan.has_intent) {
    thread_local dexplore_msgs::plan_t msg;
    FillPlanFields(plan, now_s, &msg);
    EncodeInto(&msg, out);
    return;
  }
  const size_t m = plan.intent.points.size();
  if (m > (size_t{1} << 20))
    throw std::invalid_argument("EncodePlan: an intent holds at most 2^20 points, got " + std::to_string(m));
  thread_local dexplore_msgs::plan_intent_t msg;
  FillPlanFields(plan, now_s, &msg);
  msg.claim_radius_m = static_cast<float>(plan.intent.radius_m);
  msg.num_claims = static_cast<int32_t>(m);
  msg.claim_x.resize(m);
  msg.claim_y.resize(m);
  for (size_t i = 0; i < m; ++i) {
    msg.claim_x[i] = static_cast<float>(plan.intent.points[i].x());
    msg.claim_y[i] = static_cast<float>(plan.intent.points[i].y());
  }
  EncodeInto(&msg, out);
}

std::vector<uint8_t> EncodePlan(const PeerPlan& plan, double now_s) {
  std::vector<uint8_t> out;
  EncodePlan(plan, now_s, &out);
  return out;
}

bool IsPlanMessage(const uint8_t* data, size_t size) noexcept {
  return FingerprintIs(data, size, dexplore_msgs::plan_t::getHash()) ||
         FingerprintIs(data, size, dexplore_msgs::plan_intent_t::getHash());
}

PlanReject DecodePlan(const uint8_t* data, size_t size, const PlanLimits& limits, double now_s, PeerPlan* out,
                      int transmitter) noexcept {
  constexpr size_t kHeader = static_cast<size_t>(EncodedPlanSize(0));
  if (data == nullptr || size < kHeader || size > (size_t{1} << 24)) return PlanReject::kMalformed;
  // A message of another type is malformed, whatever its bytes at the count's offset say.
  const bool with_intent = FingerprintIs(data, size, dexplore_msgs::plan_intent_t::getHash());
  if (!with_intent && !FingerprintIs(data, size, dexplore_msgs::plan_t::getHash())) return PlanReject::kMalformed;
  // Every field is read in place (what LCM's decoder reads: big-endian, floats as IEEE 754
  // bits), each count checked against the limits and the size before anything is allocated:
  // lcm-gen resizes its arrays to a count before it checks the length.
  const auto u32 = [](const uint8_t* b) {
    return (uint32_t{b[0]} << 24) | (uint32_t{b[1]} << 16) | (uint32_t{b[2]} << 8) | uint32_t{b[3]};
  };
  const auto i64 = [&](const uint8_t* b) { return static_cast<int64_t>((uint64_t{u32(b)} << 32) | u32(b + 4)); };
  const auto f32 = [&](const uint8_t* b) {
    const uint32_t bits = u32(b);
    float f;
    std::memcpy(&f, &bits, sizeof f);
    return f;
  };
  // The count is the int32 after hash, utime, 3 ids, age and sequence.
  const int32_t n = static_cast<int32_t>(u32(data + kHeader - 4));
  if (n <= 0 || n > limits.max_waypoints) return PlanReject::kBadCount;
  const size_t plan_end = kHeader + 8 * static_cast<size_t>(n);
  int32_t m = 0;  // claimed points
  float claim_radius = 0.0f;
  if (with_intent) {
    if (size < plan_end + 8) return PlanReject::kMalformed;
    claim_radius = f32(data + plan_end);
    m = static_cast<int32_t>(u32(data + plan_end + 4));
    if (m < 0 || m > limits.max_claims) return PlanReject::kBadCount;
    if (size != plan_end + 8 + 8 * static_cast<size_t>(m)) return PlanReject::kMalformed;
    if (!std::isfinite(claim_radius)) return PlanReject::kNonFinite;
    if (claim_radius < 0.0f || claim_radius > limits.max_claim_radius_m) return PlanReject::kBadCount;
  } else if (size != plan_end) {
    return PlanReject::kMalformed;
  }
  static_assert(EncodedPlanSize(0) == 48, "plan_t's fixed fields end at byte 48");
  const int64_t utime = i64(data + 8);
  const int32_t source_id = static_cast<int32_t>(u32(data + plan_layout::kSourceAt));
  const int32_t sender_id = static_cast<int32_t>(u32(data + plan_layout::kSenderAt));
  const int32_t hop_count = static_cast<int32_t>(u32(data + plan_layout::kHopAt));
  const int64_t age_us = i64(data + plan_layout::kAgeAt);
  const int64_t sequence = i64(data + plan_layout::kCopyEnd);
  const uint8_t* xs = data + kHeader;
  const uint8_t* ys = xs + 4 * static_cast<size_t>(n);
  const uint8_t* cxs = data + plan_end + 8;
  const uint8_t* cys = cxs + 4 * static_cast<size_t>(m);
  if (source_id < 0 || source_id >= limits.num_robots || sender_id < 0 || sender_id >= limits.num_robots ||
      (transmitter >= 0 && sender_id != transmitter))
    return PlanReject::kBadId;
  if (hop_count < 0 || hop_count > limits.max_hop_count) return PlanReject::kBadHopCount;
  if (hop_count == 0 && sender_id != source_id) return PlanReject::kBadHopCount;
  const auto points_ok = [&](const uint8_t* px, const uint8_t* py, int32_t count) {
    for (int32_t i = 0; i < count; ++i)
      if (!std::isfinite(f32(px + 4 * i)) || !std::isfinite(f32(py + 4 * i))) return PlanReject::kNonFinite;
    for (int32_t i = 0; i < count; ++i) {
      const double x = f32(px + 4 * i), y = f32(py + 4 * i);
      const bool inside = limits.check_map ? limits.map.Contains({x, y})
                                           : std::abs(x) <= limits.max_abs_coordinate_m &&
                                                 std::abs(y) <= limits.max_abs_coordinate_m;
      if (!inside) return PlanReject::kOutOfMap;
    }
    return PlanReject::kNone;
  };
  if (const PlanReject r = points_ok(xs, ys, n); r != PlanReject::kNone) return r;
  if (const PlanReject r = points_ok(cxs, cys, m); r != PlanReject::kNone) return r;
  // An age above 2^52 us (143 years) is as absurd as a negative one, and keeps the subtraction exact.
  if (age_us < 0 || age_us > (int64_t{1} << 52)) return PlanReject::kFromFuture;
  try {
    out->source_id = source_id;
    out->sender_id = sender_id;
    out->hop_count = hop_count;
    out->sequence = sequence;
    out->source_utime = utime;
    out->generation_time_s = GenerationTime(now_s, age_us);
    out->received_time_s = now_s;
    out->waypoints.resize(static_cast<size_t>(n));
    for (int32_t i = 0; i < n; ++i) out->waypoints[static_cast<size_t>(i)] = {f32(xs + 4 * i), f32(ys + 4 * i)};
    out->has_intent = with_intent;
    out->intent.radius_m = claim_radius;
    out->intent.points.resize(static_cast<size_t>(m));
    for (int32_t i = 0; i < m; ++i) out->intent.points[static_cast<size_t>(i)] = {f32(cxs + 4 * i), f32(cys + 4 * i)};
  } catch (...) {
    return PlanReject::kMalformed;
  }
  return PlanReject::kNone;
}

double GenerationTime(double now_s, int64_t age_us) {
  return static_cast<double>(Micros(now_s) - age_us) * 1e-6;
}

PeerPlan RelayCopy(const PeerPlan& plan, int relayer) {
  PeerPlan copy = plan;
  copy.sender_id = relayer;
  copy.hop_count = plan.hop_count + 1;
  return copy;
}

bool PeekPlanHop(const uint8_t* data, size_t size, int32_t* hop) noexcept {
  if (data == nullptr || size < plan_layout::kAgeAt) return false;
  const uint8_t* p = data + plan_layout::kHopAt;
  *hop = static_cast<int32_t>((uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]});
  return true;
}

}  // namespace dexplore
