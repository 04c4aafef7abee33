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
  double generation_time_s = 0.0;   ///< source's sim time at generation, seconds
  double received_time_s = 0.0;     ///< receiver's sim time at reception, seconds
  std::vector<Eigen::Vector2d> waypoints;  ///< metres, map frame; [0] = source position
};

}  // namespace dexplore
