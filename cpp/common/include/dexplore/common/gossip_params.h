#pragma once
/// @file gossip_params.h
/// Parameters of plan exchange between robots (DMCE family).

#include <string>

namespace dexplore {

/// How plans are published, validated, stored and relayed.
struct GossipParams {
  double publish_period_s = 0.5;  ///< every robot publishes its plan this often (2 Hz), seconds
  int buffer_per_peer = 10;       ///< DMCE: plans kept per peer (last N received, no expiry)
  double fresh_s = 5.0;           ///< PPI/MH stores: plans older than this (T_c) are dropped, seconds
  /// Relay policy: "" = the method's default (one-hop; flood-latest for the
  /// +mh methods), or "one-hop", "flood-latest", "hop-limited", "byte-budget".
  std::string relay_policy;
  int hop_limit = 2;              ///< hop-limited: relay plans that have made fewer than this many hops
  double bytes_per_s = 2000.0;    ///< byte-budget: bytes each robot may broadcast per second
  int max_waypoints = 64;         ///< decoder: more waypoints than this is rejected
  int max_hop_count = 64;         ///< decoder: a larger hop count is rejected
  double future_tolerance_s = 1e-3;  ///< decoder: generation times later than now + this are rejected, seconds
  /// @throws std::invalid_argument naming the first out-of-range field.
  void Validate() const;
};

}  // namespace dexplore
