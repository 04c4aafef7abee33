#pragma once
/// @file viewpoint_graph.h
/// The observation of the MARVEL-style learned policy (docs/design.md,
/// "The learned baseline"): a padded graph of up to K candidate viewpoints
/// the robot can reach through known free space, each with a fixed feature
/// vector. The same builder serves the planner onboard and the RL
/// environment (dexplore.rl), so the policy sees in training exactly what it
/// sees when it drives.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "dexplore/navigation/frontiers.h"
#include "dexplore/navigation/path_planner.h"
#include "dexplore/planners/marvel_params.h"
#include "dexplore/planners/planner.h"
#include "dexplore/planners/predicted_map.h"

namespace dexplore {

/// Features per node, in this order (the policy file records the count).
inline constexpr int kViewpointFeatures = 9;
/// Their names (dexplore.rl.FEATURE_NAMES mirrors them).
extern const std::array<const char*, kViewpointFeatures> kViewpointFeatureNames;

/// One observation. Features are row-major max_nodes x kViewpointFeatures,
/// zero beyond num_nodes; mask[k] = 1 for a real node.
struct ViewpointGraph {
  int max_nodes = 0;
  int num_nodes = 0;
  std::vector<Eigen::Vector2d> positions;  ///< num_nodes node positions, metres (cell centres)
  std::vector<float> features;             ///< max_nodes * kViewpointFeatures
  std::vector<uint8_t> mask;               ///< max_nodes
  std::vector<double> gain_m2;             ///< num_nodes: unknown area an optimistic scan there would see
  std::vector<double> path_m;              ///< num_nodes: path length from the robot through known free space
  float feature(int node, int f) const { return features[static_cast<size_t>(node * kViewpointFeatures + f)]; }
};

/// What the builder needs besides the planner context.
struct ViewpointHistory {
  const std::vector<Eigen::Vector2d>* own_trajectory = nullptr;  ///< the robot's past decision points
  bool has_goal = false;                                         ///< a current goal (for the "current_goal" feature)
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  double goal_path_m = 0.0;  ///< path length to the goal when it was chosen (the search reaches at least that far)
};

class ViewpointGraphBuilder {
 public:
  /// @throws std::invalid_argument if a parameter is out of range (ring_nodes must be < max_nodes).
  ViewpointGraphBuilder(const MarvelParams& params, double sensor_range_m);
  /// Fills `out` from the context (belief, inflated map, pose, peers). An
  /// empty graph (num_nodes 0) means no reachable viewpoint is left.
  void Build(const PlannerContext& ctx, const ViewpointHistory& history, ViewpointGraph* out);
  /// The path through known free space from the robot to node position
  /// `goal` of the last Build() (false if it was not reached).
  bool PathTo(const OccupancyGrid& belief, const Eigen::Vector2d& goal, std::vector<Eigen::Vector2d>* path) const {
    return paths_.PathInField(belief.geometry(), goal, path);
  }
  const MarvelParams& params() const { return params_; }

 private:
  /// The distance field within `max_cost_m` and the frontier viewpoints in it (chosen_cells_).
  void SelectFrontierViewpoints(const PlannerContext& ctx, const std::vector<FrontierCluster>& clusters,
                                double max_cost_m, const ViewpointHistory& history);
  /// Appends `cell` (and its gain) to the chosen nodes iff an optimistic scan there sees unknown space.
  bool TakeIfGainful(const GridGeometry& g, int cell);

  MarvelParams params_;
  double sensor_range_m_;
  PathPlanner paths_;
  std::vector<float> dist_;
  std::unique_ptr<PredictedMap> predicted_;
  std::vector<int> chosen_cells_;
  std::vector<double> chosen_gain_m2_;  // parallel to chosen_cells_
  std::vector<uint8_t> is_frontier_;
};

}  // namespace dexplore
