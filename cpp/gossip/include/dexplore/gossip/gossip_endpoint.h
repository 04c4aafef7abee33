#pragma once
/// @file gossip_endpoint.h
/// One robot's end of the plan gossip: its plan store, its relay policy and
/// the codec. It decides what the robot broadcasts at a publish (its own plan
/// and the relays its policy chooses, as encoded plan_t or plan_intent_t bytes) and validates
/// and stores what it receives. The robot agent owns one; PlanGossip wires N
/// of them to a fixed neighbour graph for relay-policy studies.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "dexplore/common/gossip_params.h"
#include "dexplore/gossip/plan_codec.h"
#include "dexplore/gossip/plan_store.h"
#include "dexplore/gossip/relay_policy.h"

namespace dexplore {

/// What one endpoint sent and received since it was made.
struct GossipCounters {
  int64_t own_sent = 0;          ///< own plans broadcast
  int64_t relayed_sent = 0;      ///< stored plans forwarded
  int64_t received = 0;          ///< plan messages handed to Receive()
  int64_t accepted_new = 0;      ///< stored as the newest plan of their source
  int64_t accepted_relayed = 0;  ///< ... of which arrived through a relay (hop_count >= 1)
  RejectCounts rejects;          ///< dropped messages by reason (stale included)
};

class GossipEndpoint {
 public:
  /// `relay` null means one-hop. `map`, if given, is the world's extent:
  /// received waypoints outside it are rejected.
  /// @throws std::invalid_argument on invalid params or ids.
  GossipEndpoint(int robot_id, int num_robots, const GossipParams& params, StoreMode store,
                 std::shared_ptr<RelayPolicy> relay, const GridGeometry* map);

  /// One publish at `time_s`: the own plan (if `own_plan` is non-empty; cut
  /// to gossip.max_waypoints, a new sequence number) and the relays the
  /// policy chooses from the store as it is now, for `recipients` (nothing
  /// is sent if there are none). Appends one encoded message per plan: with
  /// `own_intent` (goal-intent methods; its points cut to the decoder's
  /// max_claims) the own plan goes as a plan_intent_t, else as a plan_t;
  /// relays keep the type they received.
  /// @throws std::runtime_error if the relay policy returns an invalid index.
  void Publish(double time_s, const std::vector<Eigen::Vector2d>& own_plan, const std::vector<int>& recipients,
               std::vector<std::vector<uint8_t>>* out, const GoalIntent* own_intent = nullptr);

  /// Decodes, validates and stores bytes `transmitter` sent, received at
  /// `time_s`. Returns kNone for a valid plan (new or already known). Never
  /// throws on bad bytes (a wrong type fingerprint is kMalformed).
  PlanReject Receive(int transmitter, const uint8_t* data, size_t size, double time_s);

  /// The plans held at `time_s` under the store rule.
  const std::vector<PeerPlan>& Plans(double time_s) { return store_.Plans(time_s); }
  PlanStore& store() { return store_; }
  const PlanStore& store() const { return store_; }
  void SetRelayPolicy(std::shared_ptr<RelayPolicy> relay);
  /// Enables the out-of-map check of received waypoints.
  void SetMapGeometry(const GridGeometry& map);
  const RelayPolicy& relay_policy() const { return *relay_; }
  const GossipCounters& counters() const { return counters_; }
  const GossipParams& params() const { return params_; }

 private:
  int robot_id_;
  GossipParams params_;
  PlanStore store_;
  std::shared_ptr<RelayPolicy> relay_;
  PlanLimits limits_;
  int64_t sequence_ = 0;
  GossipCounters counters_;
  RelayContext ctx_;  // scratch
  PeerPlan decoded_;  // scratch
  PeerPlan relayed_;  // scratch: the copy a relay sends
  // Per source: the last kKnownCopies plan messages that decoded, with sender, hop count and
  // age zeroed, and their decodings. A relayed copy of one (the same bytes but for those
  // fields) needs only its header checked: MH delivers each plan once per relaying neighbour,
  // and a source's newer plan arrives among copies of its older ones that relays still hold.
  static constexpr size_t kKnownCopies = 4;
  struct KnownCopy {
    std::vector<uint8_t> raw;
    PeerPlan plan;
  };
  struct KnownCopies {
    std::array<KnownCopy, kKnownCopies> copies;
    size_t next = 0;  // the slot the next decoded message replaces (the oldest)
  };
  std::vector<KnownCopies> known_;
  // The known plan with this copy's sender, hop and receive time (in place,
  // no copy of its waypoints), or null if the bytes are not a known copy.
  const PeerPlan* DecodeKnownCopy(int transmitter, const uint8_t* data, size_t size, double time_s);
};

}  // namespace dexplore
