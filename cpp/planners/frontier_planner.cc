#include "dexplore/planners/frontier_planner.h"

#include <stdexcept>

#include "dexplore/navigation/frontiers.h"

namespace dexplore {

FrontierPlanner::FrontierPlanner(const FrontierParams& params, const RobotParams& /*robot*/) : params_(params) {
  if (params.min_cluster_cells < 1) throw std::invalid_argument("frontier.min_cluster_cells must be >= 1");
  if (params.replan_period_s < 0) throw std::invalid_argument("frontier.replan_period_s must be >= 0");
}

Decision FrontierPlanner::Decide(const PlannerContext& ctx) {
  const OccupancyGrid& belief = *ctx.belief;
  const GridGeometry& g = belief.geometry();
  if (exhausted_.size() != static_cast<size_t>(g.size())) exhausted_.assign(static_cast<size_t>(g.size()), 0);
  const Eigen::Vector2i here = g.WorldToCell(ctx.position);
  if (g.InBounds(here.x(), here.y())) exhausted_[g.Index(here.x(), here.y())] = 1;
  const std::vector<int> cells = OpenFrontierCells(belief, FindFrontierCells(belief));
  const std::vector<FrontierCluster> clusters = ClusterFrontiers(belief, cells, params_.min_cluster_cells);
  Decision decision;
  if (clusters.empty()) return decision;
  PathOptions options;
  options.unknown_passable = false;
  paths_.DistanceField(belief, *ctx.inflated, ctx.position, options, &dist_);
  int best = -1;
  float best_dist = PathPlanner::kUnreachable;
  for (const FrontierCluster& cluster : clusters) {
    for (int c : cluster.cells) {
      if (!exhausted_[c] && dist_[c] < best_dist) {  // strict: ties keep the smallest index, deterministic
        best_dist = dist_[c];
        best = c;
      }
    }
  }
  if (best < 0) return decision;
  decision.has_goal = true;
  decision.goal = belief.geometry().CellCenter(best);
  return decision;
}

}  // namespace dexplore
