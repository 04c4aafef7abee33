#include "dexplore/gossip/gossip_endpoint.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "big_endian.h"
#include "dexplore/gossip/messages.h"

namespace dexplore {

GossipEndpoint::GossipEndpoint(int robot_id, int num_robots, const GossipParams& params, StoreMode store,
                               std::shared_ptr<RelayPolicy> relay, const GridGeometry* map)
    : robot_id_(robot_id),
      params_((params.Validate(), params)),
      store_(robot_id, num_robots, store, params.buffer_per_peer, params.fresh_s) {
  SetRelayPolicy(std::move(relay));
  limits_.num_robots = num_robots;
  limits_.max_waypoints = params_.max_waypoints;
  limits_.max_hop_count = params_.max_hop_count;
  if (map != nullptr) SetMapGeometry(*map);
}

void GossipEndpoint::SetMapGeometry(const GridGeometry& map) {
  limits_.check_map = true;
  limits_.map = map;
}

void GossipEndpoint::SetRelayPolicy(std::shared_ptr<RelayPolicy> relay) {
  relay_ = relay ? std::move(relay) : std::make_shared<OneHopRelay>();
}

void GossipEndpoint::Publish(double time_s, const std::vector<Eigen::Vector2d>& own_plan,
                             const std::vector<int>& recipients, std::vector<std::vector<uint8_t>>* out,
                             const GoalIntent* own_intent) {
  ctx_.robot_id = robot_id_;
  ctx_.time_s = time_s;
  ctx_.publish_period_s = params_.publish_period_s;
  ctx_.has_own_plan = !own_plan.empty();
  if (ctx_.has_own_plan) {
    PeerPlan& own = ctx_.own_plan;
    own.source_id = own.sender_id = robot_id_;
    own.hop_count = 0;
    own.sequence = ++sequence_;
    own.source_utime = Micros(time_s);
    own.generation_time_s = time_s;
    own.received_time_s = time_s;
    const size_t count = std::min(own_plan.size(), static_cast<size_t>(params_.max_waypoints));
    own.waypoints.assign(own_plan.begin(), own_plan.begin() + static_cast<std::ptrdiff_t>(count));
    own.has_intent = own_intent != nullptr;
    own.intent.points.clear();
    own.intent.radius_m = 0.0;
    if (own_intent != nullptr) {
      const size_t claims = std::min(own_intent->points.size(), static_cast<size_t>(limits_.max_claims));
      own.intent.points.assign(own_intent->points.begin(),
                               own_intent->points.begin() + static_cast<std::ptrdiff_t>(claims));
      own.intent.radius_m = own_intent->radius_m;
    }
  }
  if (recipients.empty()) return;  // nobody to hear it: the own plan's sequence still advances
  ctx_.neighbors = recipients;
  // Element by element, so that the copies reuse the last publish's storage.
  const std::vector<const PeerPlan*> latest = store_.Latest(time_s);  // never older than T_c
  ctx_.stored.resize(latest.size());
  for (size_t i = 0; i < latest.size(); ++i) ctx_.stored[i] = *latest[i];
  const RelayChoice choice = relay_->Select(ctx_);
  if (choice.send_own && ctx_.has_own_plan) {
    out->push_back(EncodePlan(ctx_.own_plan, time_s));
    ++counters_.own_sent;
  }
  for (int i : choice.relay) {
    if (i < 0 || i >= static_cast<int>(ctx_.stored.size()))
      throw std::runtime_error("relay policy '" + relay_->name() + "' chose plan " + std::to_string(i) +
                               " but robot " + std::to_string(robot_id_) + " holds " +
                               std::to_string(ctx_.stored.size()) + "; return indices into ctx.stored");
    relayed_ = ctx_.stored[static_cast<size_t>(i)];  // RelayCopy, in storage kept across publishes
    relayed_.sender_id = robot_id_;
    relayed_.hop_count += 1;
    out->push_back(EncodePlan(relayed_, time_s));  // age: now minus its generation, so held time counts
    ++counters_.relayed_sent;
  }
}

namespace {
using plan_layout::kAgeAt, plan_layout::kCopyEnd, plan_layout::kHopAt, plan_layout::kSenderAt, plan_layout::kSourceAt;
using big_endian::ReadI32, big_endian::ReadI64;
}  // namespace

const PeerPlan* GossipEndpoint::DecodeKnownCopy(int transmitter, const uint8_t* data, size_t size, double time_s) {
  if (size < kCopyEnd) return nullptr;
  const int32_t source = ReadI32(data + kSourceAt);
  if (source < 0 || static_cast<size_t>(source) >= known_.size()) return nullptr;
  KnownCopy* match = nullptr;
  for (KnownCopy& copy : known_[static_cast<size_t>(source)].copies) {
    const std::vector<uint8_t>& raw = copy.raw;
    if (raw.size() == size && std::memcmp(raw.data(), data, kSenderAt) == 0 &&
        std::memcmp(raw.data() + kCopyEnd, data + kCopyEnd, size - kCopyEnd) == 0) {
      match = &copy;
      break;
    }
  }
  if (match == nullptr) return nullptr;
  // The rest decoded before (and the clock only moved on): only the header fields differ,
  // so check them as DecodePlan does, or leave the verdict to it.
  const int32_t sender = ReadI32(data + kSenderAt), hop = ReadI32(data + kHopAt);
  const int64_t age_us = ReadI64(data + kAgeAt);
  if (sender < 0 || sender >= limits_.num_robots || (transmitter >= 0 && sender != transmitter)) return nullptr;
  if (hop < 0 || hop > limits_.max_hop_count || (hop == 0 && sender != source)) return nullptr;
  if (age_us < 0 || age_us > (int64_t{1} << 52)) return nullptr;
  PeerPlan& known = match->plan;
  known.generation_time_s = GenerationTime(time_s, age_us);
  known.sender_id = sender;
  known.hop_count = hop;
  known.received_time_s = time_s;
  return &known;
}

PlanReject GossipEndpoint::Receive(int transmitter, const uint8_t* data, size_t size, double time_s) {
  ++counters_.received;
  // A wrong type is "malformed" whatever its bytes would mean as a plan header.
  PlanReject verdict = PlanReject::kMalformed;
  const PeerPlan* plan = &decoded_;
  if (IsPlanMessage(data, size)) {
    if (const PeerPlan* known = DecodeKnownCopy(transmitter, data, size, time_s)) {
      verdict = PlanReject::kNone;
      plan = known;
    } else {
      verdict = DecodePlan(data, size, limits_, time_s, &decoded_, transmitter);
      if (verdict == PlanReject::kNone) {
        const size_t s = static_cast<size_t>(decoded_.source_id);
        if (known_.size() <= s) known_.resize(s + 1);
        KnownCopies& known = known_[s];
        KnownCopy& slot = known.copies[known.next];
        known.next = (known.next + 1) % kKnownCopies;
        slot.raw.assign(data, data + size);
        std::fill(slot.raw.begin() + kSenderAt, slot.raw.begin() + kCopyEnd, uint8_t{0});
        slot.plan = decoded_;
      }
    }
  }
  if (verdict == PlanReject::kNone) {
    switch (store_.Offer(*plan, time_s)) {
      case OfferResult::kNew:
        ++counters_.accepted_new;
        if (plan->hop_count >= 1) ++counters_.accepted_relayed;
        break;
      case OfferResult::kStale: verdict = PlanReject::kStale; break;
      case OfferResult::kDuplicate:
      case OfferResult::kOlder:
      case OfferResult::kOwn: break;
    }
  }
  if (verdict != PlanReject::kNone) counters_.rejects.Add(verdict);
  return verdict;
}

}  // namespace dexplore
