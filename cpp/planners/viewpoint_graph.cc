#include "dexplore/planners/viewpoint_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "dexplore/navigation/frontiers.h"

namespace dexplore {

const std::array<const char*, kViewpointFeatures> kViewpointFeatureNames = {
    "gain", "path_distance", "frontier", "teammate_distance", "peer_plan_distance",
    "own_trajectory", "current_goal", "heading_alignment", "utility"};

namespace {
constexpr double kDistanceScale_m = 20.0;   // distances are divided by this
constexpr double kMaxPathFeature = 3.0;     // path_distance is clipped here (60 m)
constexpr double kUtilityDistance_m = 5.0;  // utility = gain / (1 + path / this)
// A node closer than this (path length) is where the robot already is: going
// there ends the decision at once, and a deterministic policy would repeat it.
constexpr double kMinNodeDistance_m = 1.0;

double Nearest(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& points) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& q : points) best = std::min(best, (p - q).squaredNorm());
  return std::sqrt(best);
}
}  // namespace

ViewpointGraphBuilder::ViewpointGraphBuilder(const MarvelParams& params, double sensor_range_m)
    : params_(params), sensor_range_m_(sensor_range_m) {
  params_.Validate();
  if (!(sensor_range_m > 0.0)) throw std::invalid_argument("ViewpointGraphBuilder: the sensor range must be > 0 m");
}

bool ViewpointGraphBuilder::TakeIfGainful(const GridGeometry& g, int cell) {
  predicted_->BeginRollout();
  const double gain_m2 = predicted_->Sense(g.CellCenter(cell)) * g.resolution * g.resolution;
  if (!(gain_m2 > 0.0)) return false;
  chosen_cells_.push_back(cell);
  chosen_gain_m2_.push_back(gain_m2);
  return true;
}

void ViewpointGraphBuilder::SelectFrontierViewpoints(const PlannerContext& ctx,
                                                     const std::vector<FrontierCluster>& clusters, double max_cost_m,
                                                     const ViewpointHistory& history) {
  const OccupancyGrid& belief = *ctx.belief;
  const GridGeometry& g = belief.geometry();
  PathOptions options;
  options.unknown_passable = false;
  options.max_cost_m = max_cost_m;
  paths_.DistanceField(belief, *ctx.inflated, ctx.position, options, &dist_);

  const auto reachable = [&](int c) {
    const float d = dist_[static_cast<size_t>(c)];
    return d < PathPlanner::kUnreachable && d >= kMinNodeDistance_m;
  };

  // Frontier viewpoints: first the nearest cell of every cluster, nearest
  // clusters first; then more frontier cells by path length, spaced apart.
  // A viewpoint must see something unknown: one that sees nothing is never
  // worth a decision (and a policy choosing between such nodes oscillates).
  const int budget = params_.max_nodes - params_.ring_nodes;
  chosen_cells_.clear();
  chosen_gain_m2_.clear();
  const double spacing2 = params_.node_spacing_m * params_.node_spacing_m;
  const auto far_enough = [&](int cell) {
    const Eigen::Vector2d p = g.CellCenter(cell);
    for (int c : chosen_cells_)
      if ((g.CellCenter(c) - p).squaredNorm() < spacing2) return false;
    return true;
  };
  std::vector<std::pair<float, int>> ranked;
  for (const FrontierCluster& cluster : clusters) {
    int best = -1;
    for (int c : cluster.cells)
      if (reachable(c) && (best < 0 || dist_[static_cast<size_t>(c)] < dist_[static_cast<size_t>(best)])) best = c;
    if (best >= 0) ranked.emplace_back(dist_[static_cast<size_t>(best)], best);
  }
  std::sort(ranked.begin(), ranked.end());
  for (const auto& [d, c] : ranked) {
    if (static_cast<int>(chosen_cells_.size()) >= budget) break;
    if (far_enough(c)) TakeIfGainful(g, c);
  }
  if (static_cast<int>(chosen_cells_.size()) < budget) {
    ranked.clear();
    for (const FrontierCluster& cluster : clusters)
      for (int c : cluster.cells)
        if (reachable(c)) ranked.emplace_back(dist_[static_cast<size_t>(c)], c);
    std::sort(ranked.begin(), ranked.end());
    for (const auto& [d, c] : ranked) {
      if (static_cast<int>(chosen_cells_.size()) >= budget) break;
      if (far_enough(c)) TakeIfGainful(g, c);
    }
  }
  // The current goal stays a choice while it still sees something: without
  // it, a goal beyond the local radius drops out of the next graph and the
  // robot flips between a near and a far viewpoint every decision.
  if (history.has_goal) {
    const Eigen::Vector2i gc = g.WorldToCell(history.goal);
    if (g.InBounds(gc.x(), gc.y())) {
      const int c = g.Index(gc.x(), gc.y());
      if (reachable(c) && far_enough(c)) {
        if (static_cast<int>(chosen_cells_.size()) >= budget && !chosen_cells_.empty()) {
          chosen_cells_.pop_back();
          chosen_gain_m2_.pop_back();
        }
        TakeIfGainful(g, c);
      }
    }
  }
}

void ViewpointGraphBuilder::Build(const PlannerContext& ctx, const ViewpointHistory& history, ViewpointGraph* out) {
  if (ctx.belief == nullptr || ctx.inflated == nullptr)
    throw std::invalid_argument("ViewpointGraphBuilder: the context needs a belief and its inflated map");
  const OccupancyGrid& belief = *ctx.belief;
  const GridGeometry& g = belief.geometry();
  if (!predicted_ || !(predicted_->geometry() == g))
    predicted_ = std::make_unique<PredictedMap>(g, params_.gain_beams, sensor_range_m_);
  predicted_->Reset(belief);
  const std::vector<int> open = OpenFrontierCells(belief, FindFrontierCells(belief));
  const std::vector<FrontierCluster> clusters = ClusterFrontiers(belief, open, params_.min_cluster_cells);
  is_frontier_.assign(static_cast<size_t>(g.size()), 0);
  for (int c : open) is_frontier_[static_cast<size_t>(c)] = 1;
  // A local graph first; the whole map only if no frontier is that close.
  // (reaching at least as far as the current goal was when it was chosen).
  const double local = history.has_goal ? std::max(params_.local_radius_m, history.goal_path_m + params_.node_spacing_m)
                                        : params_.local_radius_m;
  SelectFrontierViewpoints(ctx, clusters, local, history);
  if (chosen_cells_.empty())
    SelectFrontierViewpoints(ctx, clusters, std::numeric_limits<double>::infinity(), history);
  const auto reachable = [&](int c) {
    const float d = dist_[static_cast<size_t>(c)];
    return d < PathPlanner::kUnreachable && d >= kMinNodeDistance_m;
  };
  // Local nodes on a circle (half the radius where the circle is not reachable or sees nothing new).
  for (int k = 0; k < params_.ring_nodes; ++k) {
    const double angle = 2.0 * M_PI * k / params_.ring_nodes;
    const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
    for (double r : {params_.ring_radius_m, 0.5 * params_.ring_radius_m}) {
      const Eigen::Vector2i cell = g.WorldToCell(ctx.position + r * dir);
      if (!g.InBounds(cell.x(), cell.y())) continue;
      const int c = g.Index(cell.x(), cell.y());
      if (!reachable(c) || std::find(chosen_cells_.begin(), chosen_cells_.end(), c) != chosen_cells_.end()) continue;
      if (TakeIfGainful(g, c)) break;
    }
  }

  // Features.
  std::vector<Eigen::Vector2d> teammates;
  if (ctx.neighbor_positions != nullptr) teammates = *ctx.neighbor_positions;
  std::vector<Eigen::Vector2d> plan_points;
  if (ctx.peer_plans != nullptr) {
    for (const PeerPlan& plan : *ctx.peer_plans) {
      if (plan.waypoints.empty()) continue;
      teammates.push_back(plan.waypoints.front());
      plan_points.insert(plan_points.end(), plan.waypoints.begin(), plan.waypoints.end());
    }
  }
  const int n = static_cast<int>(chosen_cells_.size());
  const double disk_m2 = M_PI * sensor_range_m_ * sensor_range_m_;
  out->max_nodes = params_.max_nodes;
  out->num_nodes = n;
  out->positions.resize(static_cast<size_t>(n));
  out->gain_m2.resize(static_cast<size_t>(n));
  out->path_m.resize(static_cast<size_t>(n));
  out->features.assign(static_cast<size_t>(params_.max_nodes * kViewpointFeatures), 0.0f);
  out->mask.assign(static_cast<size_t>(params_.max_nodes), 0);
  for (int k = 0; k < n; ++k) {
    const int c = chosen_cells_[static_cast<size_t>(k)];
    const Eigen::Vector2d p = g.CellCenter(c);
    const double gain_m2 = chosen_gain_m2_[static_cast<size_t>(k)];
    const double path_m = dist_[static_cast<size_t>(c)];
    const double gain = std::min(1.0, gain_m2 / disk_m2);
    const Eigen::Vector2d d = p - ctx.position;
    float* f = out->features.data() + static_cast<size_t>(k * kViewpointFeatures);
    f[0] = static_cast<float>(gain);
    f[1] = static_cast<float>(std::min(kMaxPathFeature, path_m / kDistanceScale_m));
    f[2] = is_frontier_[static_cast<size_t>(c)] ? 1.0f : 0.0f;
    f[3] = teammates.empty() ? 1.0f : static_cast<float>(std::min(1.0, Nearest(p, teammates) / kDistanceScale_m));
    f[4] = plan_points.empty() ? 1.0f : static_cast<float>(std::min(1.0, Nearest(p, plan_points) / kDistanceScale_m));
    const bool has_trajectory = history.own_trajectory != nullptr && !history.own_trajectory->empty();
    f[5] = has_trajectory ? static_cast<float>(std::exp(-Nearest(p, *history.own_trajectory) / sensor_range_m_)) : 0.0f;
    f[6] = history.has_goal && (p - history.goal).norm() <= params_.node_spacing_m ? 1.0f : 0.0f;
    f[7] = d.norm() > 0.5 ? static_cast<float>(std::cos(std::atan2(d.y(), d.x()) - ctx.heading_rad)) : 0.0f;
    f[8] = static_cast<float>(gain / (1.0 + path_m / kUtilityDistance_m));
    out->positions[static_cast<size_t>(k)] = p;
    out->gain_m2[static_cast<size_t>(k)] = gain_m2;
    out->path_m[static_cast<size_t>(k)] = path_m;
    out->mask[static_cast<size_t>(k)] = 1;
  }
}

}  // namespace dexplore
