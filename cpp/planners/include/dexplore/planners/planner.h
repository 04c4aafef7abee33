#pragma once
/// @file planner.h
/// The interface every exploration method implements, and what it sees.

#include <Eigen/Core>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dexplore/common/peer_plan.h"
#include "dexplore/common/rng.h"
#include "dexplore/common/robot_params.h"
#include "dexplore/map/occupancy_grid.h"

namespace dexplore {

/// Everything a planner may read when it thinks or decides. Pointers are
/// non-owning and valid for the duration of the call.
struct PlannerContext {
  int robot_id = 0;
  int num_robots = 1;
  double time_s = 0.0;                          ///< sim time, seconds
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< metres, map frame
  double heading_rad = 0.0;                     ///< direction of last motion, rad
  const OccupancyGrid* belief = nullptr;        ///< the robot's belief map
  /// InflateObstacles(belief, inflation radius). Valid in Decide(); may be
  /// null in Think() (recomputing it every step would dominate run time).
  const std::vector<uint8_t>* inflated = nullptr;
  const RobotParams* robot = nullptr;
  /// Positions of teammates this robot can talk to right now (radio range).
  const std::vector<Eigen::Vector2d>* neighbor_positions = nullptr;
  /// Peer plans this robot holds (already filtered by the method's storage
  /// rule: e.g. DMCE's last 10 per peer, or the freshest per source).
  const std::vector<PeerPlan>* peer_plans = nullptr;
  Rng* rng = nullptr;                           ///< the robot's own seeded stream
};

/// A decision: where to drive next and what the robot intends overall.
struct Decision {
  bool has_goal = false;
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();  ///< next waypoint, metres
  /// The intended trajectory to share with peers, [0] = current position,
  /// then the goal and any later waypoints. Empty for methods that share none.
  std::vector<Eigen::Vector2d> plan;
  /// No decision yet: keep the current goal and ask again at the next tick
  /// (a planner under external control waiting for its action, e.g. the RL
  /// environment's MarvelPlanner).
  bool deferred = false;
  /// Optional: the path to `goal` (cell centres after the robot's cell, as
  /// PathPlanner::Plan gives) when the planner already has one; empty: the
  /// agent plans it. Replans after a blockage are the agent's either way.
  std::vector<Eigen::Vector2d> path;
};

/// One decision as the planner explains it (docs/planner-investigation.md).
struct DecisionRecord {
  double time_s = 0.0;            ///< sim time of the decision, seconds
  std::string kind;               ///< "displacement", "frontier" (a tree action), "fallback", "viewpoint" (marvel), or "none" (no goal)
  std::string reason;             ///< for fallbacks: "low_gain" or "no_branch"; else empty
  double gain_m2 = 0.0;           ///< expected newly known area of the chosen plan, m^2 (tree actions)
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();  ///< metres (unset for "none")
  double goal_distance_m = 0.0;   ///< straight line from the robot to the goal, metres
  // MCTS: the root branches behind the decision (0 without a tree). Penalties are
  // lambda_PPI * C in the same m^2 units as gains (0 without PPI).
  double penalty_m2 = 0.0;        ///< mean PPI penalty of the branch chosen by value
  double best_gain_m2 = 0.0;      ///< the highest mean gain of any root branch
  double best_penalty_m2 = 0.0;   ///< the mean PPI penalty of that branch
  bool ppi_changed = false;       ///< PPI on, and the branch chosen by value is not the best-gain one
  /// MCTS: every visited root branch at the decision (a candidate action).
  struct Branch {
    Eigen::Vector2d end = Eigen::Vector2d::Zero();  ///< where its action ends, metres
    double gain_m2 = 0.0, penalty_m2 = 0.0;          ///< mean gain and mean PPI penalty, m^2
    int64_t visits = 0;
  };
  std::vector<Branch> branches;
};

/// One MCTS rollout's information gain and PPI exposure (MctsParams::rollout_log_limit).
struct RolloutRecord {
  double time_s = 0.0;    ///< sim time, seconds
  double gain_m2 = 0.0;   ///< IG of the rollout, m^2 (value units times the value area)
  double penalty_m2 = 0.0;  ///< lambda_PPI * C, m^2
  double exposure = 0.0;  ///< C, the sum of P over the steps
};

/// An exploration method for one robot. The world calls Think() every step
/// (or every think_period_s()) with the iterations granted since, and Decide() when the robot needs a goal
/// (none yet, goal reached, goal unreachable, or replan_period_s() elapsed).
class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string name() const = 0;
  /// Anytime work between decisions (e.g. MCTS iterations). Default: none.
  virtual void Think(const PlannerContext& /*ctx*/, int /*iterations*/) {}
  /// Think() this often, seconds of the robot's clock, with the iterations granted
  /// since the last call (the same budget in larger batches). Default 0: every step.
  virtual double think_period_s() const { return 0.0; }
  virtual Decision Decide(const PlannerContext& ctx) = 0;
  /// The plan to publish now (may change between decisions). Default: none.
  virtual std::vector<Eigen::Vector2d> CurrentPlan() const { return {}; }
  /// Whether plans go out with a goal intent (CurrentIntent(); plan_intent_t). Default: no.
  virtual bool SharesIntent() const { return false; }
  /// The goal intent to publish with CurrentPlan() (may be empty). Default: none.
  virtual GoalIntent CurrentIntent() const { return {}; }
  /// `goal` cannot be reached: the world found no path to the goal of the
  /// last decision, or the robot's navigation stack gave up on a goal, maybe
  /// an earlier one the robot has moved on from. Decide() will be called
  /// again on a later step. Default: nothing.
  virtual void OnGoalUnreachable(const Eigen::Vector2d& /*goal*/) {}
  /// True if the goal of the last decision is no longer worth reaching (e.g.
  /// nothing unknown is left in sensor range of it): the world then asks for a
  /// new decision before the robot gets there. Called every step while the
  /// robot has a goal. Default: never.
  virtual bool GoalExhausted(const PlannerContext& /*ctx*/) { return false; }
  /// > 0: also decide again after this many seconds even if the goal is not
  /// reached (e.g. potential fields at 1 Hz). 0: only when needed.
  virtual double replan_period_s() const { return 0.0; }
  /// Every decision so far with its reasons (empty for methods that keep none).
  virtual const std::vector<DecisionRecord>& DecisionLog() const {
    static const std::vector<DecisionRecord> kNone;
    return kNone;
  }
  /// Rollouts' IG and PPI exposure, if the planner keeps them (MCTS with mcts.rollout_log_limit > 0).
  virtual const std::vector<RolloutRecord>& RolloutLog() const {
    static const std::vector<RolloutRecord> kNone;
    return kNone;
  }
  /// Method-specific diagnostics accumulated so far (name -> value).
  virtual std::map<std::string, double> Diagnostics() const { return {}; }
};

}  // namespace dexplore
