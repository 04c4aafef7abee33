#pragma once
/// @file plan_gossip.h
/// N gossip endpoints wired to a given neighbour graph: the plan exchange of
/// the DMCE family without robots, for studying relay policies (tests,
/// dexplore.relay). Every robot publishes its plan as real LCM bytes at a
/// fixed rate; copies go to its neighbours, who validate and store them.
/// Episodes do not use it: there each robot agent owns its endpoint and the
/// world carries the bytes.

#include <memory>
#include <vector>

#include "dexplore/gossip/gossip_endpoint.h"

namespace dexplore {

/// Totals since the start.
struct CommsStats {
  int64_t messages_sent = 0;   ///< plan messages transmitted (one per sender per receiver)
  int64_t bytes_sent = 0;      ///< LCM-encoded bytes of those messages
  int64_t accepted_new = 0;    ///< source plans accepted as new by a receiver
  int64_t accepted_relayed = 0;///< ... of which arrived through a relay (hop_count >= 1)
  int64_t rejected = 0;        ///< malformed / stale / hostile messages dropped
};

class PlanGossip final {
 public:
  /// `global_delivery`: every publish reaches every other robot regardless of
  /// the graph (dmce-global). A null `relay` means one-hop.
  /// @throws std::invalid_argument on invalid params or num_robots < 1.
  PlanGossip(const GossipParams& params, StoreMode store, bool global_delivery, int num_robots,
             std::shared_ptr<RelayPolicy> relay);

  /// Enables the out-of-map check of received waypoints.
  void SetMapGeometry(const GridGeometry& map);
  /// Replaces the relay policy of every robot (null: one-hop).
  void SetRelayPolicy(std::shared_ptr<RelayPolicy> relay);

  /// Publishes when a publish period has elapsed (the first call publishes):
  /// every robot chooses its messages from its store as it was before this
  /// publish, then all copies are delivered, so a plan advances at most one
  /// hop per publish. Robots with an empty plan send no own plan.
  /// @throws std::invalid_argument if the vectors do not have one entry per
  /// robot; std::runtime_error if the relay policy returns an invalid index.
  void Exchange(double time_s, const std::vector<std::vector<int>>& neighbors,
                const std::vector<std::vector<Eigen::Vector2d>>& own_plans);

  /// Robot `robot`'s plans under its store rule. @throws std::out_of_range.
  const std::vector<PeerPlan>& PlansFor(int robot, double time_s);
  CommsStats stats() const;

  /// Hands raw bytes to `receiver` as if `transmitter` had sent them at
  /// `time_s`. Returns kNone if the bytes were a valid plan (new or not).
  /// Never throws on bad bytes; @throws std::out_of_range for a bad receiver.
  PlanReject Receive(int receiver, int transmitter, const uint8_t* data, size_t size, double time_s);

  /// Rejected messages by reason, summed over the robots.
  RejectCounts reject_counts() const;
  const PlanStore& store(int robot) const { return endpoints_.at(static_cast<size_t>(robot)).store(); }
  const RelayPolicy& relay_policy() const { return endpoints_.front().relay_policy(); }
  const GossipParams& params() const { return endpoints_.front().params(); }
  bool global_delivery() const { return global_; }
  int num_robots() const { return static_cast<int>(endpoints_.size()); }
  int64_t publishes() const { return publishes_; }

 private:
  bool global_;
  std::vector<GossipEndpoint> endpoints_;
  int64_t messages_sent_ = 0, bytes_sent_ = 0;
  double next_publish_s_ = -1e300;
  int64_t publishes_ = 0;
  std::vector<std::vector<std::vector<uint8_t>>> outgoing_;  // per robot, this publish
  std::vector<int> recipients_;
};

}  // namespace dexplore
