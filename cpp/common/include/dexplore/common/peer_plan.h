#pragma once
/// @file peer_plan.h
/// A peer's plan as a receiving robot holds it: what gossip stores and relays,
/// what planners replay and what the PPI field is built from.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace dexplore {

/// A peer's plan as a receiving robot holds it (decoded from a plan_t).
struct PeerPlan {
  int source_id = -1;               ///< robot that generated the plan
  int sender_id = -1;               ///< robot that transmitted this copy
  int hop_count = 0;                ///< relays so far (0 = direct from the source)
  int64_t sequence = 0;             ///< source's plan counter
  /// Generation time on THIS robot's clock, seconds: its own clock for its own
  /// plans; for a peer's, the reception time minus the age the copy carried
  /// (robots' clocks need not agree; docs/robots.md, "Time").
  double generation_time_s = 0.0;
  double received_time_s = 0.0;     ///< this robot's clock at reception, seconds
  /// Generation time on the SOURCE's clock, microseconds (plan_t utime): with
  /// source_id and sequence the plan's identity, kept by every relay.
  int64_t source_utime = 0;
  std::vector<Eigen::Vector2d> waypoints;  ///< metres, map frame; [0] = source position
};

}  // namespace dexplore
