#pragma once
/// @file marvel_planner.h
/// The learned baseline `marvel`: a MARVEL-style policy (Chiun et al., ICRA
/// 2025) trained in dexplore. Every decision builds the candidate-viewpoint
/// graph and drives to the node the policy scores highest. Under external
/// control (the RL environment) the planner instead waits for the node to be
/// chosen from outside.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dexplore/planners/marvel_policy.h"
#include "dexplore/planners/planner.h"
#include "dexplore/planners/viewpoint_graph.h"

namespace dexplore {

class MarvelPlanner final : public Planner {
 public:
  /// Loads the policy unless `external` (then SetAction drives every decision).
  /// @throws std::invalid_argument for bad parameters or policy file.
  /// Robot `robot_id` re-decides every replan_period_s x (1 + 0.1 frac(0.618 robot_id)): teammates'
  /// decisions drift apart, so each decides seeing the others' latest intents.
  MarvelPlanner(const MarvelParams& params, const RobotParams& robot, int robot_id = 0, bool external = false);
  std::string name() const override { return "marvel"; }
  Decision Decide(const PlannerContext& ctx) override;
  std::vector<Eigen::Vector2d> CurrentPlan() const override { return plan_; }
  double replan_period_s() const override { return replan_period_s_; }
  const std::vector<DecisionRecord>& DecisionLog() const override { return log_; }
  std::map<std::string, double> Diagnostics() const override;

  // -- external control (the RL environment) ----------------------------------------------
  /// Switches to external control: Decide() then publishes its graph and
  /// defers until SetAction() names a node.
  void SetExternal(bool external);
  bool external() const { return external_; }
  /// True while a graph waits for an action.
  bool awaiting() const { return awaiting_; }
  /// The graph of the latest decision (the awaiting one under external control).
  const ViewpointGraph& graph() const { return graph_; }
  /// Chooses node `index` of the awaiting graph. @throws std::logic_error if
  /// nothing awaits, std::out_of_range for an index outside [0, num_nodes).
  void SetAction(int index);

 private:
  Decision Drive(const PlannerContext& ctx, int node);

  MarvelParams params_;
  RobotParams robot_;
  bool external_ = false;
  std::optional<MarvelPolicy> policy_;
  ViewpointGraphBuilder builder_;
  ViewpointGraph graph_;
  bool awaiting_ = false;
  int action_ = -1;
  std::vector<Eigen::Vector2d> trajectory_;  // decision points
  bool has_goal_ = false;
  Eigen::Vector2d goal_ = Eigen::Vector2d::Zero();
  double goal_path_m_ = 0.0;
  double replan_period_s_ = 1.0;
  std::vector<Eigen::Vector2d> plan_;
  std::vector<DecisionRecord> log_;
  double nodes_sum_ = 0.0;
};

}  // namespace dexplore
