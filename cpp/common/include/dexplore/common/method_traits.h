#pragma once
/// @file method_traits.h
/// Every exploration method by name and what it is made of (docs/design.md
/// section 2, "Methods"): the one table that maps method names to a planner,
/// its use of peer plans, and how its plans and maps travel. The planner
/// factory, the comms factory, the episode and the daemon read it; nothing
/// else compares method names.

#include <string>
#include <string_view>
#include <vector>

namespace dexplore {

/// The planner a method runs (planners/planner_factory.h builds it).
enum class PlannerKind {
  kFrontier,  ///< nearest frontier by path (FrontierPlanner)
  kRrt,       ///< RRT frontier detection (RrtPlanner)
  kMmpf,      ///< multi-robot potential field (MmpfPlanner)
  kMcts,      ///< MCTS / DMCE (MctsPlanner)
  kMarvel,    ///< learned viewpoint policy (MarvelPlanner)
};

/// How a planner uses the peer plans of PlannerContext::peer_plans.
enum class PeerPlanUse {
  kNone,          ///< mcts: ignore them
  kSampleBuffer,  ///< dmce: each iteration, one plan per peer uniformly from its buffer
  kFreshest,      ///< PPI/MH variants: each iteration, the freshest plan per source if fresh
};

struct MethodTraits {
  std::string_view name;
  PlannerKind planner = PlannerKind::kFrontier;
  PeerPlanUse peer_plans = PeerPlanUse::kNone;  ///< MCTS only: how peer plans are replayed
  bool ppi = false;                ///< MCTS only: the PPI penalty is enabled (PpiParams::enabled)
  bool shares_plans = false;       ///< publishes and receives plans (the method has a comms layer)
  /// Store mode: keep the freshest plan per source, dropping plans older than
  /// gossip.fresh_s (else DMCE's last gossip.buffer_per_peer plans per peer).
  bool latest_per_source = false;
  /// Relay policy when gossip.relay_policy is "" ("" for methods sharing no plans).
  std::string_view default_relay;
  bool global_plans = false;       ///< every publish reaches every robot, in range or not
  bool global_maps = false;        ///< every robot's map merges with every other's, in range or not
  /// MCTS only: shares goal-level intent with its plans and discounts peers' claims
  /// (GoalIntentParams::enabled; plans travel as plan_intent_t).
  bool goal_intent = false;
};

/// The traits of `method`. @throws std::invalid_argument for an unknown
/// method (the message lists the known ones).
const MethodTraits& TraitsOf(const std::string& method);

/// The peer replay of a method's MCTS planner: its own (`replay` ""), DMCE's buffer
/// ("buffer") or the freshest plan per source ("freshest"); methods without peer
/// plans keep kNone. @throws std::invalid_argument for another `replay`.
PeerPlanUse PeerReplayOf(const MethodTraits& method, const std::string& replay);

/// Whether a method's plan store keeps only the freshest plan per source (dropped
/// after T_c): for the DMCE family it follows the replay (PeerReplayOf), so a
/// replayed buffer always exists; otherwise MethodTraits::latest_per_source.
bool StoresLatestPerSource(const MethodTraits& method, const std::string& replay);

/// Every method name, sorted.
std::vector<std::string> MethodNames();

}  // namespace dexplore
