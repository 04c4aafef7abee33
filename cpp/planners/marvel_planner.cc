#include "dexplore/planners/marvel_planner.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dexplore {

MarvelPlanner::MarvelPlanner(const MarvelParams& params, const RobotParams& robot, int robot_id, bool external)
    : params_(params), robot_(robot), external_(external), builder_(params, robot.lidar.range_m) {
  const double spread = 0.6180339887498949 * std::max(robot_id, 0);
  replan_period_s_ = params.replan_period_s * (1.0 + 0.1 * (spread - std::floor(spread)));
  if (!params.weights.empty()) policy_ = MarvelPolicy::Load(params.weights);
}

void MarvelPlanner::SetExternal(bool external) {
  external_ = external;
  awaiting_ = false;
  action_ = -1;
}

void MarvelPlanner::SetAction(int index) {
  if (!awaiting_) throw std::logic_error("MarvelPlanner::SetAction: no decision is waiting for an action");
  if (index < 0 || index >= graph_.num_nodes)
    throw std::out_of_range("MarvelPlanner::SetAction: node " + std::to_string(index) + " is not in [0, " +
                            std::to_string(graph_.num_nodes) + ")");
  action_ = index;
}

Decision MarvelPlanner::Decide(const PlannerContext& ctx) {
  if (external_ && awaiting_) {
    if (action_ < 0) {
      Decision wait;
      wait.deferred = true;
      return wait;
    }
    const int node = action_;
    awaiting_ = false;
    action_ = -1;
    return Drive(ctx, node);
  }
  if (!external_ && !policy_)
    throw std::logic_error("marvel: no policy loaded (marvel.weights is empty); set it to a policy file");
  ViewpointHistory history;
  history.own_trajectory = &trajectory_;
  history.has_goal = has_goal_;
  history.goal = goal_;
  history.goal_path_m = goal_path_m_;
  builder_.Build(ctx, history, &graph_);
  trajectory_.push_back(ctx.position);
  nodes_sum_ += graph_.num_nodes;
  if (graph_.num_nodes == 0) {
    has_goal_ = false;
    plan_.clear();
    DecisionRecord none;
    none.time_s = ctx.time_s;
    none.kind = "none";
    log_.push_back(none);
    return Decision{};
  }
  if (external_) {
    awaiting_ = true;
    action_ = -1;
    Decision wait;
    wait.deferred = true;
    return wait;
  }
  return Drive(ctx, policy_->Choose(graph_));
}

Decision MarvelPlanner::Drive(const PlannerContext& ctx, int node) {
  const Eigen::Vector2d goal = graph_.positions.at(static_cast<size_t>(node));
  has_goal_ = true;
  goal_ = goal;
  goal_path_m_ = graph_.path_m[static_cast<size_t>(node)];
  plan_ = {ctx.position, goal};
  DecisionRecord record;
  record.time_s = ctx.time_s;
  record.kind = "viewpoint";
  record.gain_m2 = graph_.gain_m2[static_cast<size_t>(node)];
  record.goal = goal;
  record.goal_distance_m = (goal - ctx.position).norm();
  log_.push_back(record);
  Decision decision;
  decision.has_goal = true;
  decision.goal = goal;
  decision.plan = plan_;
  // The graph's distance field already holds the way there (saves an A*).
  if (ctx.belief != nullptr && !builder_.PathTo(*ctx.belief, goal, &decision.path)) decision.path.clear();
  return decision;
}

std::map<std::string, double> MarvelPlanner::Diagnostics() const {
  // Sums (the episode adds every robot's): nodes / graphs is the mean graph size.
  return {{"marvel_graphs", static_cast<double>(trajectory_.size())}, {"marvel_nodes", nodes_sum_}};
}

}  // namespace dexplore
