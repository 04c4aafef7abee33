#pragma once
/// @file plan_gossip.h
/// The in-process comms layer of the DMCE family: every robot publishes its
/// plan as real LCM bytes (dexplore_msgs::plan_t) at a fixed rate, copies go
/// to its radio neighbours, receivers decode, validate and store them under
/// the method's rule, and relays follow a pluggable RelayPolicy.

#include <memory>
#include <vector>

#include "dexplore/common/gossip_params.h"
#include "dexplore/gossip/comms.h"
#include "dexplore/gossip/plan_codec.h"
#include "dexplore/gossip/plan_store.h"
#include "dexplore/gossip/relay_policy.h"

namespace dexplore {

class PlanGossip final : public CommsLayer {
 public:
  /// `global_delivery`: every publish reaches every other robot regardless of
  /// range (dmce-global). A null `relay` means one-hop.
  /// @throws std::invalid_argument on invalid params or num_robots < 1.
  PlanGossip(const GossipParams& params, StoreMode store, bool global_delivery, int num_robots,
             std::shared_ptr<RelayPolicy> relay);

  /// Enables the out-of-map check of received waypoints (the world's extent).
  void SetMapGeometry(const GridGeometry& map);
  /// Replaces the relay policy (null: one-hop).
  void SetRelayPolicy(std::shared_ptr<RelayPolicy> relay);

  /// Publishes when a publish period has elapsed (the first call publishes):
  /// first every robot chooses its messages from its store as it was before
  /// this publish, then all copies are delivered, so a plan advances at most
  /// one hop per publish. Robots with an empty plan send no own plan.
  /// @throws std::invalid_argument if the vectors do not have one entry per
  /// robot; std::runtime_error if the relay policy returns an invalid index.
  void Exchange(double time_s, const std::vector<std::vector<int>>& neighbors,
                const std::vector<std::vector<Eigen::Vector2d>>& own_plans) override;

  /// Robot `robot`'s plans (DMCE: last buffer_per_peer per peer; PPI/MH:
  /// freshest per source, stale dropped). @throws std::out_of_range.
  const std::vector<PeerPlan>& PlansFor(int robot, double time_s) override;
  CommsStats stats() const override { return stats_; }

  /// Hands raw bytes to `receiver` as if `transmitter` had sent them at
  /// `time_s` (also the path of every simulated copy): decode, validate,
  /// store, count. Returns kNone if the bytes were a valid plan (new or not).
  /// Never throws on bad bytes; @throws std::out_of_range for a bad receiver.
  PlanReject Receive(int receiver, int transmitter, const uint8_t* data, size_t size, double time_s);

  const RejectCounts& reject_counts() const { return rejects_; }
  const PlanStore& store(int robot) const { return stores_.at(static_cast<size_t>(robot)); }
  const RelayPolicy& relay_policy() const { return *relay_; }
  const GossipParams& params() const { return params_; }
  bool global_delivery() const { return global_; }
  int num_robots() const { return static_cast<int>(stores_.size()); }
  int64_t publishes() const { return publishes_; }

 private:
  GossipParams params_;
  bool global_;
  std::shared_ptr<RelayPolicy> relay_;
  PlanLimits limits_;
  std::vector<PlanStore> stores_;
  std::vector<int64_t> sequence_;
  CommsStats stats_;
  RejectCounts rejects_;
  double next_publish_s_ = -1e300;
  int64_t publishes_ = 0;
  // scratch, reused across publishes
  RelayContext ctx_;
  PeerPlan decoded_;
  std::vector<uint8_t> wire_;                  // all messages of one publish, concatenated
  struct Outgoing { int from; size_t begin, size; };
  std::vector<Outgoing> outgoing_;
  std::vector<uint8_t> scratch_;
  std::vector<int> all_others_;
};

}  // namespace dexplore
