#include "dexplore/gossip/gossip_endpoint.h"

#include <dexplore_msgs/plan_t.hpp>
#include <stdexcept>
#include <string>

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
  limits_.future_tolerance_s = params_.future_tolerance_s;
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
                             const std::vector<int>& recipients, std::vector<std::vector<uint8_t>>* out) {
  ctx_.robot_id = robot_id_;
  ctx_.time_s = time_s;
  ctx_.publish_period_s = params_.publish_period_s;
  ctx_.has_own_plan = !own_plan.empty();
  if (ctx_.has_own_plan) {
    PeerPlan& own = ctx_.own_plan;
    own.source_id = own.sender_id = robot_id_;
    own.hop_count = 0;
    own.sequence = ++sequence_;
    own.generation_time_s = time_s;
    own.received_time_s = time_s;
    const size_t count = std::min(own_plan.size(), static_cast<size_t>(params_.max_waypoints));
    own.waypoints.assign(own_plan.begin(), own_plan.begin() + static_cast<std::ptrdiff_t>(count));
  }
  if (recipients.empty()) return;  // nobody to hear it: the own plan's sequence still advances
  ctx_.neighbors = recipients;
  ctx_.stored.clear();
  for (const PeerPlan* p : store_.Latest(time_s)) ctx_.stored.push_back(*p);
  const RelayChoice choice = relay_->Select(ctx_);
  if (choice.send_own && ctx_.has_own_plan) {
    out->push_back(EncodePlan(ctx_.own_plan));
    ++counters_.own_sent;
  }
  for (int i : choice.relay) {
    if (i < 0 || i >= static_cast<int>(ctx_.stored.size()))
      throw std::runtime_error("relay policy '" + relay_->name() + "' chose plan " + std::to_string(i) +
                               " but robot " + std::to_string(robot_id_) + " holds " +
                               std::to_string(ctx_.stored.size()) + "; return indices into ctx.stored");
    out->push_back(EncodePlan(RelayCopy(ctx_.stored[static_cast<size_t>(i)], robot_id_)));
    ++counters_.relayed_sent;
  }
}

PlanReject GossipEndpoint::Receive(int transmitter, const uint8_t* data, size_t size, double time_s) {
  ++counters_.received;
  // A wrong type is "malformed" whatever its bytes would mean as a plan header.
  PlanReject verdict = FingerprintIs(data, size, dexplore_msgs::plan_t::getHash())
                           ? DecodePlan(data, size, limits_, time_s, &decoded_, transmitter)
                           : PlanReject::kMalformed;
  if (verdict == PlanReject::kNone) {
    switch (store_.Offer(decoded_, time_s)) {
      case OfferResult::kNew:
        ++counters_.accepted_new;
        if (decoded_.hop_count >= 1) ++counters_.accepted_relayed;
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
