#pragma once
/// @file peer_plan.h
/// A peer's plan as a receiving robot holds it: what gossip stores and relays,
/// what planners replay and what the PPI field is built from.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace dexplore {

/// A robot's goal-level intent: what it expects to explore after its plan ends
/// (docs/design.md, "Goal-level intent"): discs of `radius_m` around `points`
/// (frontier cells of the cluster(s) its plan ends at). Empty: no intent.
struct GoalIntent {
  std::vector<Eigen::Vector2d> points;  ///< metres, map frame
  double radius_m = 0.0;                ///< 0: the points' frontier cells only
  bool empty() const { return points.empty(); }
  bool operator==(const GoalIntent& o) const { return radius_m == o.radius_m && points == o.points; }
};

/// A peer's plan as a receiving robot holds it (decoded from a plan_t or plan_intent_t).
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
  /// Sent as a plan_intent_t (goal-intent methods; kept by relays), else a plan_t.
  bool has_intent = false;
  GoalIntent intent;  ///< the source's goal intent (has_intent; may be empty)
};

}  // namespace dexplore
