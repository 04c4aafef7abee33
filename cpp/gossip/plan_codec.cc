#include "dexplore/gossip/plan_codec.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <dexplore_msgs/plan_t.hpp>
#include <stdexcept>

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

void EncodePlan(const PeerPlan& plan, double now_s, std::vector<uint8_t>* out) {
  const size_t n = plan.waypoints.size();
  if (n == 0 || n > (size_t{1} << 20))
    throw std::invalid_argument("EncodePlan: a plan needs 1 to 2^20 waypoints, got " + std::to_string(n));
  // Kept per thread: every robot encodes its relays each publish, and the arrays keep their storage.
  thread_local dexplore_msgs::plan_t msg;
  msg.utime = plan.source_utime;
  msg.source_id = plan.source_id;
  msg.sender_id = plan.sender_id;
  msg.hop_count = plan.hop_count;
  // In whole microseconds of both clock readings, so that a receiver at the sender's
  // instant recovers the generation time exactly (simulation: one clock, no transit).
  msg.age_us = Micros(now_s) - Micros(plan.generation_time_s);  // negative: a receiver rejects it
  msg.sequence = plan.sequence;
  msg.num_waypoints = static_cast<int32_t>(n);
  msg.x.resize(n);
  msg.y.resize(n);
  for (size_t i = 0; i < n; ++i) {
    msg.x[i] = static_cast<float>(plan.waypoints[i].x());
    msg.y[i] = static_cast<float>(plan.waypoints[i].y());
  }
  const int size = msg.getEncodedSize();
  out->resize(static_cast<size_t>(size));
  if (msg.encode(out->data(), 0, size) != size) throw std::runtime_error("EncodePlan: lcm encode failed");
}

std::vector<uint8_t> EncodePlan(const PeerPlan& plan, double now_s) {
  std::vector<uint8_t> out;
  EncodePlan(plan, now_s, &out);
  return out;
}

PlanReject DecodePlan(const uint8_t* data, size_t size, const PlanLimits& limits, double now_s, PeerPlan* out,
                      int transmitter) noexcept {
  constexpr size_t kHeader = static_cast<size_t>(EncodedPlanSize(0));
  if (data == nullptr || size < kHeader || size > (size_t{1} << 24)) return PlanReject::kMalformed;
  // A message of another type is malformed, whatever its bytes at the count's offset say.
  uint64_t fingerprint = 0;
  for (int i = 0; i < 8; ++i) fingerprint = (fingerprint << 8) | data[i];
  if (fingerprint != static_cast<uint64_t>(dexplore_msgs::plan_t::getHash())) return PlanReject::kMalformed;
  // lcm-gen resizes the arrays to num_waypoints before it checks the length:
  // read the count (big-endian int32 after hash, utime, 3 ids, age, sequence) first.
  const uint8_t* c = data + kHeader - 4;
  const int32_t n = static_cast<int32_t>((uint32_t{c[0]} << 24) | (uint32_t{c[1]} << 16) | (uint32_t{c[2]} << 8) |
                                         uint32_t{c[3]});
  if (n <= 0 || n > limits.max_waypoints) return PlanReject::kBadCount;
  if (size != kHeader + 8 * static_cast<size_t>(n)) return PlanReject::kMalformed;
  // Every field has a fixed place once the count and the total size agree, so the fields are
  // read in place (what LCM's decoder reads: big-endian, floats as IEEE 754 bits).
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
  static_assert(EncodedPlanSize(0) == 48, "plan_t's fixed fields end at byte 48");
  const int64_t utime = i64(data + 8);
  const int32_t source_id = static_cast<int32_t>(u32(data + plan_layout::kSourceAt));
  const int32_t sender_id = static_cast<int32_t>(u32(data + plan_layout::kSenderAt));
  const int32_t hop_count = static_cast<int32_t>(u32(data + plan_layout::kHopAt));
  const int64_t age_us = i64(data + plan_layout::kAgeAt);
  const int64_t sequence = i64(data + plan_layout::kCopyEnd);
  const uint8_t* xs = data + kHeader;
  const uint8_t* ys = xs + 4 * static_cast<size_t>(n);
  if (source_id < 0 || source_id >= limits.num_robots || sender_id < 0 || sender_id >= limits.num_robots ||
      (transmitter >= 0 && sender_id != transmitter))
    return PlanReject::kBadId;
  if (hop_count < 0 || hop_count > limits.max_hop_count) return PlanReject::kBadHopCount;
  if (hop_count == 0 && sender_id != source_id) return PlanReject::kBadHopCount;
  for (int32_t i = 0; i < n; ++i)
    if (!std::isfinite(f32(xs + 4 * i)) || !std::isfinite(f32(ys + 4 * i))) return PlanReject::kNonFinite;
  for (int32_t i = 0; i < n; ++i) {
    const double x = f32(xs + 4 * i), y = f32(ys + 4 * i);
    const bool inside = limits.check_map
                            ? limits.map.Contains({x, y})
                            : std::abs(x) <= limits.max_abs_coordinate_m && std::abs(y) <= limits.max_abs_coordinate_m;
    if (!inside) return PlanReject::kOutOfMap;
  }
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
