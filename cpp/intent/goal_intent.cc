#include "dexplore/intent/goal_intent.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace dexplore {

double ClaimProbability(const GoalIntentParams& params, int hop_count) {
  const double base = params.mode == "soft" ? params.weight : 1.0;
  return hop_count >= 1 ? base * params.relayed_weight : base;
}

double DistanceToPlan(const std::vector<Eigen::Vector2d>& plan, const Eigen::Vector2d& p) {
  double best2 = std::numeric_limits<double>::infinity();
  for (size_t k = plan.size() > 1 ? 1 : 0; k < plan.size(); ++k) best2 = std::min(best2, (plan[k] - p).squaredNorm());
  return std::sqrt(best2);
}

GoalIntent MakeGoalIntent(const GridGeometry& geometry, const std::vector<int>& frontier_cells,
                          const std::vector<int>& cluster_of, const std::vector<Eigen::Vector2d>& plan,
                          double reach_m, double radius_m, double spacing_m, int max_points) {
  GoalIntent intent;
  intent.radius_m = radius_m;
  if (frontier_cells.empty() || plan.empty() || max_points <= 0) return intent;
  int clusters = 0;
  for (int c : cluster_of) clusters = std::max(clusters, c + 1);
  std::vector<uint8_t> claimed(static_cast<size_t>(clusters), 0);
  std::vector<std::pair<double, int>> by_distance;  // (distance to the plan, cell)
  by_distance.reserve(frontier_cells.size());
  for (size_t k = 0; k < frontier_cells.size(); ++k) {
    const double d = DistanceToPlan(plan, geometry.CellCenter(frontier_cells[k]));
    if (d <= reach_m && cluster_of[k] >= 0) claimed[static_cast<size_t>(cluster_of[k])] = 1;
    by_distance.emplace_back(d, static_cast<int>(k));
  }
  std::sort(by_distance.begin(), by_distance.end());  // ties by index: deterministic
  const double spacing2 = spacing_m * spacing_m;
  for (const auto& [d, k] : by_distance) {
    const int cluster = cluster_of[static_cast<size_t>(k)];
    if (cluster < 0 || !claimed[static_cast<size_t>(cluster)]) continue;
    const Eigen::Vector2d p = geometry.CellCenter(frontier_cells[static_cast<size_t>(k)]);
    bool apart = true;
    for (const Eigen::Vector2d& q : intent.points) apart = apart && (p - q).squaredNorm() >= spacing2;
    if (!apart) continue;
    intent.points.push_back(p);
    if (static_cast<int>(intent.points.size()) >= max_points) break;
  }
  return intent;
}

void ClaimedCells(const OccupancyGrid& belief, const GoalIntent& intent, std::vector<uint32_t>* scratch,
                  uint32_t stamp, std::vector<int32_t>* cells) {
  const GridGeometry& g = belief.geometry();
  if (scratch->size() != static_cast<size_t>(g.size())) scratch->assign(static_cast<size_t>(g.size()), 0u);
  uint32_t* seen = scratch->data();
  // Radius 0 claims the point's cell and its neighbours: the unknown cells its frontier borders.
  const double radius = intent.radius_m > 0.0 ? intent.radius_m : 1.5 * g.resolution;
  const int reach = static_cast<int>(std::ceil(radius / g.resolution));
  const double r2 = radius * radius;
  for (const Eigen::Vector2d& p : intent.points) {
    if (!g.Contains(p)) continue;
    const Eigen::Vector2i c = g.WorldToCell(p);
    for (int y = std::max(0, c.y() - reach); y <= std::min(g.height - 1, c.y() + reach); ++y) {
      for (int x = std::max(0, c.x() - reach); x <= std::min(g.width - 1, c.x() + reach); ++x) {
        const int i = g.Index(x, y);
        if (seen[i] == stamp || belief.IsKnown(i)) continue;
        if ((g.CellCenter(x, y) - p).squaredNorm() > r2) continue;
        seen[i] = stamp;
        cells->push_back(i);
      }
    }
  }
}

}  // namespace dexplore
