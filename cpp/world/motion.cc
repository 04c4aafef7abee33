#include "dexplore/world/motion.h"

#include <cmath>

namespace dexplore {

double FollowPath(const OccupancyGrid& truth, const std::vector<Eigen::Vector2d>& path, size_t* next,
                  Eigen::Vector2d* position, double* heading_rad, double budget_m) {
  const GridGeometry& g = truth.geometry();
  double moved = 0.0;
  while (budget_m > 1e-12 && *next < path.size()) {
    const Eigen::Vector2d target = path[*next];
    const Eigen::Vector2i c = g.WorldToCell(target);
    if (!g.InBounds(c.x(), c.y()) || truth.IsOccupied(g.Index(c.x(), c.y()))) break;
    const Eigen::Vector2d delta = target - *position;
    const double dist = delta.norm();
    if (dist > 1e-9) *heading_rad = std::atan2(delta.y(), delta.x());
    if (dist <= budget_m) {
      *position = target;
      budget_m -= dist;
      moved += dist;
      ++*next;
    } else {
      *position += delta * (budget_m / dist);
      moved += budget_m;
      budget_m = 0.0;
    }
  }
  return moved;
}

}  // namespace dexplore
