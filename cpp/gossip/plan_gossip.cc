#include "dexplore/gossip/plan_gossip.h"

#include <stdexcept>
#include <string>

namespace dexplore {

PlanGossip::PlanGossip(const GossipParams& params, StoreMode store, bool global_delivery, int num_robots,
                       std::shared_ptr<RelayPolicy> relay)
    : params_(params), global_(global_delivery) {
  params_.Validate();
  if (num_robots < 1) throw std::invalid_argument("PlanGossip: the team needs at least one robot");
  SetRelayPolicy(std::move(relay));
  limits_.num_robots = num_robots;
  limits_.max_waypoints = params_.max_waypoints;
  limits_.max_hop_count = params_.max_hop_count;
  limits_.future_tolerance_s = params_.future_tolerance_s;
  for (int i = 0; i < num_robots; ++i) stores_.emplace_back(i, num_robots, store, params_.buffer_per_peer, params_.fresh_s);
  sequence_.assign(static_cast<size_t>(num_robots), 0);
}

void PlanGossip::SetMapGeometry(const GridGeometry& map) {
  limits_.check_map = true;
  limits_.map = map;
}

void PlanGossip::SetRelayPolicy(std::shared_ptr<RelayPolicy> relay) {
  relay_ = relay ? std::move(relay) : std::make_shared<OneHopRelay>();
}

PlanReject PlanGossip::Receive(int receiver, int transmitter, const uint8_t* data, size_t size, double time_s) {
  PlanStore& store = stores_.at(static_cast<size_t>(receiver));
  PlanReject verdict = DecodePlan(data, size, limits_, time_s, &decoded_, transmitter);
  if (verdict == PlanReject::kNone) {
    switch (store.Offer(decoded_, time_s)) {
      case OfferResult::kNew:
        ++stats_.accepted_new;
        if (decoded_.hop_count >= 1) ++stats_.accepted_relayed;
        break;
      case OfferResult::kStale:
        verdict = PlanReject::kStale;
        break;
      case OfferResult::kDuplicate:
      case OfferResult::kOlder:
      case OfferResult::kOwn:
        break;
    }
  }
  if (verdict != PlanReject::kNone) {
    rejects_.Add(verdict);
    ++stats_.rejected;
  }
  return verdict;
}

void PlanGossip::Exchange(double time_s, const std::vector<std::vector<int>>& neighbors,
                          const std::vector<std::vector<Eigen::Vector2d>>& own_plans) {
  const int n = num_robots();
  if (static_cast<int>(neighbors.size()) != n || static_cast<int>(own_plans.size()) != n)
    throw std::invalid_argument("PlanGossip::Exchange: expected one neighbour list and one plan per robot (" +
                                std::to_string(n) + ")");
  if (time_s + 1e-9 < next_publish_s_) return;
  next_publish_s_ = time_s + params_.publish_period_s;
  ++publishes_;

  wire_.clear();
  outgoing_.clear();
  const auto emit = [&](int from, const PeerPlan& plan) {
    EncodePlan(plan, &scratch_);
    outgoing_.push_back({from, wire_.size(), scratch_.size()});
    wire_.insert(wire_.end(), scratch_.begin(), scratch_.end());
  };
  for (int r = 0; r < n; ++r) {
    const std::vector<Eigen::Vector2d>& plan = own_plans[static_cast<size_t>(r)];
    ctx_.robot_id = r;
    ctx_.time_s = time_s;
    ctx_.publish_period_s = params_.publish_period_s;
    ctx_.has_own_plan = !plan.empty();
    if (ctx_.has_own_plan) {
      PeerPlan& own = ctx_.own_plan;
      own.source_id = own.sender_id = r;
      own.hop_count = 0;
      own.sequence = ++sequence_[static_cast<size_t>(r)];
      own.generation_time_s = time_s;
      own.received_time_s = time_s;
      const size_t count = std::min(plan.size(), static_cast<size_t>(params_.max_waypoints));
      own.waypoints.assign(plan.begin(), plan.begin() + static_cast<std::ptrdiff_t>(count));
    }
    if (global_) {
      all_others_.clear();
      for (int q = 0; q < n; ++q)
        if (q != r) all_others_.push_back(q);
      ctx_.neighbors = all_others_;
    } else {
      ctx_.neighbors = neighbors[static_cast<size_t>(r)];
    }
    if (ctx_.neighbors.empty()) continue;
    ctx_.stored.clear();
    for (const PeerPlan* p : stores_[static_cast<size_t>(r)].Latest(time_s)) ctx_.stored.push_back(*p);
    const RelayChoice choice = relay_->Select(ctx_);
    if (choice.send_own && ctx_.has_own_plan) emit(r, ctx_.own_plan);
    for (int i : choice.relay) {
      if (i < 0 || i >= static_cast<int>(ctx_.stored.size()))
        throw std::runtime_error("relay policy '" + relay_->name() + "' chose plan " + std::to_string(i) +
                                 " but robot " + std::to_string(r) + " holds " +
                                 std::to_string(ctx_.stored.size()) + "; return indices into ctx.stored");
      emit(r, RelayCopy(ctx_.stored[static_cast<size_t>(i)], r));
    }
  }

  for (const Outgoing& m : outgoing_) {
    const std::vector<int>* receivers = &neighbors[static_cast<size_t>(m.from)];
    if (global_) {
      all_others_.clear();
      for (int q = 0; q < n; ++q)
        if (q != m.from) all_others_.push_back(q);
      receivers = &all_others_;
    }
    for (int q : *receivers) {
      if (q < 0 || q >= n || q == m.from) continue;
      ++stats_.messages_sent;
      stats_.bytes_sent += static_cast<int64_t>(m.size);
      Receive(q, m.from, wire_.data() + m.begin, m.size, time_s);
    }
  }
}

const std::vector<PeerPlan>& PlanGossip::PlansFor(int robot, double time_s) {
  return stores_.at(static_cast<size_t>(robot)).Plans(time_s);
}

}  // namespace dexplore
