#pragma once
/// @file plan_codec.h
/// Plans on the wire: the lcm-gen types dexplore_msgs::plan_t and
/// plan_intent_t (a plan with its goal intent; real LCM encoding, fingerprint
/// included), with a validating decoder that never throws on hostile input.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "dexplore/common/peer_plan.h"
#include "dexplore/map/occupancy_grid.h"

namespace dexplore {

/// Why a received plan message was dropped (kNone = accepted by the decoder).
enum class PlanReject : uint8_t {
  kNone = 0,
  kMalformed,    ///< truncated, trailing bytes, or wrong type fingerprint
  kBadCount,     ///< num_waypoints <= 0 or above the limit
  kNonFinite,    ///< a NaN or infinite waypoint coordinate
  kOutOfMap,     ///< a waypoint outside the map
  kBadHopCount,  ///< negative or absurd hop count
  kBadId,        ///< source or sender id outside the team, or sender not the transmitter
  kFromFuture,   ///< a negative age (claims to be from the future)
  kStale,        ///< older than the store's freshness limit (PPI/MH stores)
};
constexpr int kNumPlanRejects = 9;

/// Short name of a reason, e.g. "malformed", "from_future".
const char* PlanRejectName(PlanReject reason);

/// Counts of rejected messages per reason.
struct RejectCounts {
  std::array<int64_t, kNumPlanRejects> by_reason{};  ///< index = PlanReject value (kNone unused)
  void Add(PlanReject reason) { ++by_reason[static_cast<size_t>(reason)]; }
  int64_t total() const;
};

/// What the decoder checks a message against.
struct PlanLimits {
  int num_robots = 1;          ///< valid ids are [0, num_robots)
  int max_waypoints = 64;      ///< num_waypoints must be in [1, max_waypoints]
  int max_hop_count = 64;      ///< hop_count must be in [0, max_hop_count]
  bool check_map = false;      ///< also reject waypoints outside `map`
  GridGeometry map;            ///< the map extent, if check_map
  double max_abs_coordinate_m = 1e6;  ///< without a map: reject |x| or |y| above this, metres
  int max_claims = 64;                ///< plan_intent_t: num_claims must be in [0, max_claims]
  double max_claim_radius_m = 100.0;  ///< plan_intent_t: claim_radius_m must be in [0, this]
};

/// Encoded size of a plan with n waypoints, bytes (fingerprint included): 48 + 8 n.
constexpr int EncodedPlanSize(int num_waypoints) { return 8 + 8 + 4 + 4 + 4 + 8 + 8 + 4 + 8 * num_waypoints; }
/// Encoded size of a plan_intent_t with n waypoints and m claimed points, bytes:
/// the plan_t layout, then claim_radius_m, num_claims and the claims (56 + 8 n + 8 m).
constexpr int EncodedPlanIntentSize(int num_waypoints, int num_claims) {
  return EncodedPlanSize(num_waypoints) + 4 + 4 + 8 * num_claims;
}

/// Encoded size of `plan` as EncodePlan writes it (plan_t, or plan_intent_t if it has an intent), bytes.
inline int EncodedSizeOf(const PeerPlan& plan) {
  const int n = static_cast<int>(plan.waypoints.size());
  return plan.has_intent ? EncodedPlanIntentSize(n, static_cast<int>(plan.intent.points.size())) : EncodedPlanSize(n);
}

/// Whole microseconds of a clock reading in seconds (every plan time on the wire).
inline int64_t Micros(double seconds) { return static_cast<int64_t>(std::llround(seconds * 1e6)); }

/// Encodes `plan` as sent at `now_s` (this robot's clock, seconds): utime =
/// source_utime, age_us = now - generation_time_s (>= 0), coordinates as float
/// metres, into `out` (resized): a plan_intent_t if plan.has_intent, else a
/// plan_t. @throws std::invalid_argument if the plan has no waypoints or more
/// than 2^20, or an intent of more than 2^20 points.
void EncodePlan(const PeerPlan& plan, double now_s, std::vector<uint8_t>* out);
std::vector<uint8_t> EncodePlan(const PeerPlan& plan, double now_s);

/// Decodes and validates one plan_t or plan_intent_t received at `now_s`
/// (seconds, the receiver's clock). The header is checked before anything is
/// read into arrays, so hostile counts never allocate. An intent's radius must
/// be finite and in [0, max_claim_radius_m] (else kNonFinite / kBadCount), its
/// count in [0, max_claims] (kBadCount), its points finite and on the map. On success fills `out` (received_time_s
/// = now_s, generation_time_s = now_s - age) and returns kNone; otherwise
/// returns the reason and leaves `out` in an unspecified state. `transmitter`
/// >= 0 additionally requires sender_id == transmitter. Never throws.
PlanReject DecodePlan(const uint8_t* data, size_t size, const PlanLimits& limits, double now_s, PeerPlan* out,
                      int transmitter = -1) noexcept;

/// Byte offsets in an encoded plan_t (and plan_intent_t, which starts alike): fingerprint and utime (8 each), then the
/// int32 source_id, sender_id and hop_count and the int64 age_us (big-endian),
/// then the rest. [kSenderAt, kCopyEnd) is what differs between two copies of
/// one plan (who sent it, after how many hops, how old it was then).
namespace plan_layout {
constexpr size_t kSourceAt = 16, kSenderAt = 20, kHopAt = 24, kAgeAt = 28, kCopyEnd = 36;
}  // namespace plan_layout

/// The hop_count of an encoded plan_t or plan_intent_t, read in place without decoding or
/// validating anything; false if `size` is too short to hold it.
bool PeekPlanHop(const uint8_t* data, size_t size, int32_t* hop) noexcept;

/// A generation time on the receiver's clock (seconds) from its reading `now_s`
/// and a copy's age, in whole microseconds as EncodePlan wrote them.
double GenerationTime(double now_s, int64_t age_us);

/// The copy a robot relays: same source, sequence, generation times,
/// waypoints and intent; sender = `relayer`, hop_count + 1.
PeerPlan RelayCopy(const PeerPlan& plan, int relayer);

/// True iff the bytes start with the fingerprint of plan_t or plan_intent_t.
bool IsPlanMessage(const uint8_t* data, size_t size) noexcept;

}  // namespace dexplore
