#pragma once
/// @file comms.h
/// How plans travel between robots inside the in-process world. A method that
/// exchanges plans provides a CommsLayer (PlanGossip, built by MakeComms in
/// comms_factory.h) which the world drives; methods that share none have no
/// comms layer.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "dexplore/common/peer_plan.h"

namespace dexplore {

/// Totals since the start of the episode.
struct CommsStats {
  int64_t messages_sent = 0;   ///< plan messages transmitted (one per sender per neighbour)
  int64_t bytes_sent = 0;      ///< LCM-encoded bytes of those messages
  int64_t accepted_new = 0;    ///< source plans accepted as new by a receiver
  int64_t accepted_relayed = 0;///< ... of which arrived through a relay (hop_count >= 1)
  int64_t rejected = 0;        ///< malformed / stale / hostile messages dropped
};

class CommsLayer {
 public:
  virtual ~CommsLayer() = default;
  /// Called once per world step, after motion and sensing. `neighbors[i]`
  /// lists the robots robot i can talk to now (symmetric, sorted);
  /// `own_plans[i]` is robot i's current plan (Planner::CurrentPlan()).
  virtual void Exchange(double time_s, const std::vector<std::vector<int>>& neighbors,
                        const std::vector<std::vector<Eigen::Vector2d>>& own_plans) = 0;
  /// The plans robot `robot` holds at `time_s` (its storage rule applied).
  virtual const std::vector<PeerPlan>& PlansFor(int robot, double time_s) = 0;
  virtual CommsStats stats() const = 0;
};

}  // namespace dexplore
