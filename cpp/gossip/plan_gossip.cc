#include "dexplore/gossip/plan_gossip.h"

#include <stdexcept>
#include <string>

namespace dexplore {

PlanGossip::PlanGossip(const GossipParams& params, StoreMode store, bool global_delivery, int num_robots,
                       std::shared_ptr<RelayPolicy> relay)
    : global_(global_delivery) {
  params.Validate();
  if (num_robots < 1) throw std::invalid_argument("PlanGossip: the team needs at least one robot");
  if (!relay) relay = std::make_shared<OneHopRelay>();
  for (int i = 0; i < num_robots; ++i) endpoints_.emplace_back(i, num_robots, params, store, relay, nullptr);
  outgoing_.resize(static_cast<size_t>(num_robots));
}

void PlanGossip::SetMapGeometry(const GridGeometry& map) {
  for (GossipEndpoint& e : endpoints_) e.SetMapGeometry(map);
}

void PlanGossip::SetRelayPolicy(std::shared_ptr<RelayPolicy> relay) {
  if (!relay) relay = std::make_shared<OneHopRelay>();
  for (GossipEndpoint& e : endpoints_) e.SetRelayPolicy(relay);
}

PlanReject PlanGossip::Receive(int receiver, int transmitter, const uint8_t* data, size_t size, double time_s) {
  return endpoints_.at(static_cast<size_t>(receiver)).Receive(transmitter, data, size, time_s);
}

void PlanGossip::Exchange(double time_s, const std::vector<std::vector<int>>& neighbors,
                          const std::vector<std::vector<Eigen::Vector2d>>& own_plans) {
  const int n = num_robots();
  if (static_cast<int>(neighbors.size()) != n || static_cast<int>(own_plans.size()) != n)
    throw std::invalid_argument("PlanGossip::Exchange: expected one neighbour list and one plan per robot (" +
                                std::to_string(n) + ")");
  if (time_s + 1e-9 < next_publish_s_) return;
  next_publish_s_ = time_s + params().publish_period_s;
  ++publishes_;
  const auto recipients = [&](int r) -> const std::vector<int>& {
    if (!global_) return neighbors[static_cast<size_t>(r)];
    recipients_.clear();
    for (int q = 0; q < n; ++q)
      if (q != r) recipients_.push_back(q);
    return recipients_;
  };
  for (int r = 0; r < n; ++r) {
    outgoing_[static_cast<size_t>(r)].clear();
    endpoints_[static_cast<size_t>(r)].Publish(time_s, own_plans[static_cast<size_t>(r)], recipients(r),
                                               &outgoing_[static_cast<size_t>(r)]);
  }
  for (int r = 0; r < n; ++r) {
    for (const std::vector<uint8_t>& bytes : outgoing_[static_cast<size_t>(r)]) {
      for (int q : recipients(r)) {
        if (q < 0 || q >= n || q == r) continue;
        ++messages_sent_;
        bytes_sent_ += static_cast<int64_t>(bytes.size());
        Receive(q, r, bytes.data(), bytes.size(), time_s);
      }
    }
  }
}

const std::vector<PeerPlan>& PlanGossip::PlansFor(int robot, double time_s) {
  return endpoints_.at(static_cast<size_t>(robot)).Plans(time_s);
}

CommsStats PlanGossip::stats() const {
  CommsStats s;
  s.messages_sent = messages_sent_;
  s.bytes_sent = bytes_sent_;
  for (const GossipEndpoint& e : endpoints_) {
    s.accepted_new += e.counters().accepted_new;
    s.accepted_relayed += e.counters().accepted_relayed;
    s.rejected += e.counters().rejects.total();
  }
  return s;
}

RejectCounts PlanGossip::reject_counts() const {
  RejectCounts sum;
  for (const GossipEndpoint& e : endpoints_)
    for (size_t i = 0; i < sum.by_reason.size(); ++i) sum.by_reason[i] += e.counters().rejects.by_reason[i];
  return sum;
}

}  // namespace dexplore
