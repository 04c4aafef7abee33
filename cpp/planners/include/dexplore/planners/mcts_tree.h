#pragma once
/// @file mcts_tree.h
/// The search tree of the MCTS/DMCE planner and its discounted UCT statistics
/// (docs/design.md Appendix A): on every visit V <- gamma V + v, N <- gamma N + 1;
/// UCB = V/N + c sqrt(ln N_parent / N_child).

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "dexplore/planners/predicted_map.h"

namespace dexplore {

/// A candidate action of a node, not yet expanded.
struct MctsAction {
  Eigen::Vector2d end = Eigen::Vector2d::Zero();  ///< where the action ends, metres
  bool frontier = false;                           ///< a root frontier-cluster action
  double duration_s = 0.0;  ///< > 0: the action's duration, seconds (e.g. by path length); 0: straight line
};

/// One node: the state after an action. Owns its children; `parent` is a
/// non-owning back pointer (null at the root).
struct MctsNode {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< action end (root: start), metres
  double heading_rad = 0.0;   ///< direction of the action that led here (root: robot heading)
  double duration_s = 0.0;    ///< duration of that action, seconds
  bool frontier = false;      ///< reached by a frontier-cluster action
  MctsNode* parent = nullptr;
  std::vector<std::unique_ptr<MctsNode>> children;
  std::vector<MctsAction> untried;  ///< candidates not yet expanded (expanded from the back)
  bool candidates_ready = false;    ///< displacement candidates generated
  bool frontier_ready = false;      ///< root frontier actions added

  double value = 0.0;   ///< discounted value sum V
  double count = 0.0;   ///< discounted visit count N
  double gain = 0.0;    ///< discounted information-gain sum (the value without the PPI penalty)
  double penalty = 0.0; ///< discounted PPI-penalty sum (lambda_PPI C; 0 for failed iterations)
  int64_t visits = 0;   ///< undiscounted visits (the minimum-root-visits rule)
  /// What a rollout scan from `position` reaches that is unknown in the base
  /// (PredictedMap::Reach, as runs), kept for later descents through this node;
  /// valid as of the planner's occupancy generation `scan_generation` (-1: none).
  std::vector<PredictedMap::IdRun> scan_runs;
  int64_t scan_generation = -1;

  /// V / N (0 if never visited).
  double Mean() const { return count > 0.0 ? value / count : 0.0; }
  /// Mean information gain (0 if never visited).
  double MeanGain() const { return count > 0.0 ? gain / count : 0.0; }
  /// Mean PPI penalty (0 if never visited).
  double MeanPenalty() const { return count > 0.0 ? penalty / count : 0.0; }
  /// One visit with rollout value `v`, information gain `ig` and PPI penalty `pen`.
  void Update(double v, double ig, double gamma, double pen = 0.0) {
    value = gamma * value + v;
    count = gamma * count + 1.0;
    gain = gamma * gain + ig;
    penalty = gamma * penalty + pen;
    ++visits;
  }
  /// Appends a child reached by `action` and returns it.
  MctsNode* AddChild(const MctsAction& action, double heading_rad, double duration_s);
  int depth() const;
};

/// UCB score of `child` under `parent` with exploration constant c.
double UcbScore(const MctsNode& parent, const MctsNode& child, double c);

/// The child with the highest UCB score (first on ties); null without children.
MctsNode* SelectUcb(const MctsNode& node, double c);

/// Updates every node from `leaf` up to the root with (v, ig, penalty).
void Backup(MctsNode* leaf, double v, double ig, double gamma, double penalty = 0.0);

/// Greedy descent by mean value from `root`: the best child at each level,
/// among visited children, until a node without visited children (or
/// `max_depth` nodes). Excludes the root.
std::vector<const MctsNode*> GreedyBranch(const MctsNode& root, int max_depth = 1 << 20);

/// Makes `child` (a child of `root`) the new root, keeping its subtree and
/// statistics and discarding the rest. Returns it (parent = null).
std::unique_ptr<MctsNode> Reroot(std::unique_ptr<MctsNode> root, const MctsNode* child);

/// Nodes in the subtree of `node`, itself included.
int64_t SubtreeSize(const MctsNode& node);

}  // namespace dexplore
