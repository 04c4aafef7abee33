#pragma once
/// @file comms_factory.h
/// The comms layer of each method (how its plans travel and are stored).

#include <memory>
#include <string>

#include "dexplore/common/gossip_params.h"
#include "dexplore/gossip/comms.h"
#include "dexplore/gossip/relay_policy.h"
#include "dexplore/map/occupancy_grid.h"

namespace dexplore {

/// The comms layer for `method`, or null for methods that exchange no plans
/// (mcts and the baselines). DMCE family (a PlanGossip):
/// - dmce: one-hop, last gossip.buffer_per_peer plans per peer, no expiry;
/// - dmce-global: DMCE's unrestricted reference: as dmce, but every publish
///   reaches every robot (and the world merges every robot's map with every
///   other's, see MethodComms::global_maps);
/// - dmce-global-plans: plans as dmce-global, maps merged only in radio range;
/// - dmce+ppi: one-hop, freshest plan per source, older than gossip.fresh_s dropped;
/// - dmce+mh, dmce+ppi+mh: as dmce+ppi, relay policy flood-latest.
/// gossip.relay_policy, when non-empty, replaces the method's default policy.
/// `seed` is unused: the exchange is deterministic. @throws std::invalid_argument
/// on invalid gossip parameters.
std::unique_ptr<CommsLayer> MakeComms(const std::string& method, const GossipParams& gossip, int num_robots,
                                      uint64_t seed);

/// Extras for MakeComms.
struct CommsOptions {
  /// The world's extent: received waypoints outside it are rejected (null: only absurd coordinates are).
  const GridGeometry* map = nullptr;
  /// Replaces the relay policy (e.g. a Python dexplore.relay policy); null: from params.
  std::shared_ptr<RelayPolicy> relay;
};
std::unique_ptr<CommsLayer> MakeComms(const std::string& method, const GossipParams& gossip, int num_robots,
                                      uint64_t seed, const CommsOptions& options);

/// True iff `method` exchanges plans (MakeComms returns a layer).
bool MethodSharesPlans(const std::string& method);

/// How a method communicates: the one place that maps method names to these rules.
struct MethodComms {
  bool shares_plans = false;       ///< publishes and receives plans
  bool latest_per_source = false;  ///< keeps the freshest plan per source (else DMCE's buffer per peer)
  bool multihop = false;           ///< relays stored plans (default relay policy flood-latest, else one-hop)
  bool global_plans = false;       ///< every publish reaches every robot, in range or not
  bool global_maps = false;        ///< every robot's map merges with every other's, in range or not
};
/// @throws std::invalid_argument for an unknown method.
MethodComms CommsOf(const std::string& method);

}  // namespace dexplore
