#include "dexplore/planners/mcts_tree.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace dexplore {

MctsNode* MctsNode::AddChild(const MctsAction& action, double heading, double duration) {
  auto child = std::make_unique<MctsNode>();
  child->position = action.end;
  child->frontier = action.frontier;
  child->heading_rad = heading;
  child->duration_s = duration;
  child->parent = this;
  children.push_back(std::move(child));
  return children.back().get();
}

int MctsNode::depth() const {
  int d = 0;
  for (const MctsNode* n = parent; n != nullptr; n = n->parent) ++d;
  return d;
}

namespace {
double LogVisits(const MctsNode& parent) { return parent.count > 1.0 ? std::log(parent.count) : 0.0; }

double UcbScoreOf(double log_n, const MctsNode& child, double c) {
  if (child.count <= 0.0) return std::numeric_limits<double>::infinity();
  return child.Mean() + c * std::sqrt(log_n / child.count);
}
}  // namespace

double UcbScore(const MctsNode& parent, const MctsNode& child, double c) {
  return UcbScoreOf(LogVisits(parent), child, c);
}

MctsNode* SelectUcb(const MctsNode& node, double c) {
  MctsNode* best = nullptr;
  double best_score = -std::numeric_limits<double>::infinity();
  const double log_n = LogVisits(node);  // once per selection, not per child
  for (const auto& child : node.children) {
    const double s = UcbScoreOf(log_n, *child, c);
    if (best == nullptr || s > best_score) {
      best = child.get();
      best_score = s;
    }
  }
  return best;
}

void Backup(MctsNode* leaf, double v, double ig, double gamma, double penalty) {
  for (MctsNode* n = leaf; n != nullptr; n = n->parent) n->Update(v, ig, gamma, penalty);
}

std::vector<const MctsNode*> GreedyBranch(const MctsNode& root, int max_depth) {
  std::vector<const MctsNode*> branch;
  const MctsNode* node = &root;
  while (static_cast<int>(branch.size()) < max_depth) {
    const MctsNode* best = nullptr;
    for (const auto& child : node->children)
      if (child->visits > 0 && (best == nullptr || child->Mean() > best->Mean())) best = child.get();
    if (best == nullptr) break;
    branch.push_back(best);
    node = best;
  }
  return branch;
}

std::unique_ptr<MctsNode> Reroot(std::unique_ptr<MctsNode> root, const MctsNode* child) {
  if (!root) throw std::invalid_argument("Reroot: no tree");
  for (auto& c : root->children) {
    if (c.get() == child) {
      std::unique_ptr<MctsNode> kept = std::move(c);
      kept->parent = nullptr;
      return kept;  // `root` and the other subtrees are freed here
    }
  }
  throw std::invalid_argument("Reroot: the node is not a child of the root");
}

int64_t SubtreeSize(const MctsNode& node) {
  int64_t n = 1;
  std::vector<const MctsNode*> stack{&node};
  while (!stack.empty()) {
    const MctsNode* x = stack.back();
    stack.pop_back();
    for (const auto& c : x->children) {
      ++n;
      stack.push_back(c.get());
    }
  }
  return n;
}

}  // namespace dexplore
