#pragma once
/// @file comms_factory.h
/// The comms layer of each method (how its plans travel and are stored).

#include <cstdint>
#include <memory>
#include <string>

#include "dexplore/common/gossip_params.h"
#include "dexplore/gossip/comms.h"
#include "dexplore/gossip/relay_policy.h"
#include "dexplore/map/occupancy_grid.h"

namespace dexplore {

/// Extras for MakeComms.
struct CommsOptions {
  /// The world's extent: received waypoints outside it are rejected (null: only absurd coordinates are).
  const GridGeometry* map = nullptr;
  /// Replaces the relay policy (e.g. a Python dexplore.relay policy); null: from params.
  std::shared_ptr<RelayPolicy> relay;
};

/// The comms layer for `method` (a PlanGossip), or null for methods that
/// exchange no plans (mcts and the baselines). Its rules come from
/// TraitsOf(method) (common/method_traits.h):
/// - dmce: one-hop, last gossip.buffer_per_peer plans per peer, no expiry;
/// - dmce-global: DMCE's unrestricted reference: as dmce, but every publish
///   reaches every robot (and the world merges every robot's map with every
///   other's, see MethodTraits::global_maps);
/// - dmce-global-plans: plans as dmce-global, maps merged only in radio range;
/// - dmce+ppi: one-hop, freshest plan per source, older than gossip.fresh_s dropped;
/// - dmce+mh, dmce+ppi+mh: as dmce+ppi, relay policy flood-latest.
/// gossip.relay_policy, when non-empty, replaces the method's default policy.
/// `seed` is unused: the exchange is deterministic. @throws std::invalid_argument
/// for an unknown method or invalid gossip parameters.
std::unique_ptr<CommsLayer> MakeComms(const std::string& method, const GossipParams& gossip, int num_robots,
                                      uint64_t seed, const CommsOptions& options = {});

}  // namespace dexplore
