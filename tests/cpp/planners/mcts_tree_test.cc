#include "dexplore/planners/mcts_tree.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dexplore {
namespace {

MctsNode* Child(MctsNode* parent, double x) { return parent->AddChild({{x, 0.0}, false}, 0.0, 1.0); }

TEST(MctsTree, DiscountedStatistics) {
  MctsNode n;
  n.Update(1.0, 0.5, 0.8);
  n.Update(1.0, 0.5, 0.8);
  n.Update(2.0, 0.0, 0.8);
  EXPECT_DOUBLE_EQ(n.value, 0.8 * (0.8 * 1.0 + 1.0) + 2.0);
  EXPECT_DOUBLE_EQ(n.count, 0.8 * (0.8 + 1.0) + 1.0);
  EXPECT_DOUBLE_EQ(n.gain, 0.8 * (0.8 * 0.5 + 0.5));
  EXPECT_EQ(n.visits, 3);
  EXPECT_DOUBLE_EQ(n.Mean(), n.value / n.count);
  // N converges to 1 / (1 - gamma) = 5, while raw visits keep counting.
  for (int i = 0; i < 200; ++i) n.Update(1.0, 0.0, 0.8);
  EXPECT_NEAR(n.count, 5.0, 1e-9);
  EXPECT_NEAR(n.Mean(), 1.0, 1e-9);
  EXPECT_EQ(n.visits, 203);
  // Recent values dominate: after a switch to 0 the mean decays like 0.8^k.
  for (int i = 0; i < 10; ++i) n.Update(0.0, 0.0, 0.8);
  EXPECT_NEAR(n.Mean(), std::pow(0.8, 10), 1e-6);
}

TEST(MctsTree, BackupVisitsThePathOnly) {
  MctsNode root;
  MctsNode* a = Child(&root, 1);
  MctsNode* b = Child(&root, 2);
  MctsNode* a1 = Child(a, 3);
  Backup(a1, 0.7, 0.3, 0.8);
  Backup(a1, 0.7, 0.3, 0.8);
  EXPECT_EQ(root.visits, 2);
  EXPECT_EQ(a->visits, 2);
  EXPECT_EQ(a1->visits, 2);
  EXPECT_EQ(b->visits, 0);
  EXPECT_DOUBLE_EQ(root.value, a1->value);
  EXPECT_EQ(a1->depth(), 2);
}

TEST(MctsTree, UcbFormulaAndSelection) {
  MctsNode root;
  MctsNode* a = Child(&root, 1);
  MctsNode* b = Child(&root, 2);
  for (int i = 0; i < 6; ++i) Backup(a, 0.5, 0.5, 0.8);
  Backup(b, 0.3, 0.3, 0.8);
  const double c = 0.2;
  EXPECT_DOUBLE_EQ(UcbScore(root, *a, c), a->Mean() + c * std::sqrt(std::log(root.count) / a->count));
  EXPECT_DOUBLE_EQ(UcbScore(root, *b, c), 0.3 + c * std::sqrt(std::log(root.count) / 1.0));
  // b has the lower mean but the larger bonus: c decides.
  EXPECT_EQ(SelectUcb(root, 0.0), a);
  EXPECT_EQ(SelectUcb(root, 1.0), b);
  MctsNode* fresh = Child(&root, 3);
  EXPECT_TRUE(std::isinf(UcbScore(root, *fresh, c)));
  EXPECT_EQ(SelectUcb(root, c), fresh);
  MctsNode leaf;
  EXPECT_EQ(SelectUcb(leaf, c), nullptr);
}

TEST(MctsTree, GreedyBranchFollowsTheBestMean) {
  MctsNode root;
  MctsNode* a = Child(&root, 1);
  MctsNode* b = Child(&root, 2);
  MctsNode* b1 = Child(b, 3);
  MctsNode* b2 = Child(b, 4);
  Child(b1, 5);  // never visited: the branch stops before it
  Backup(a, 0.2, 0.2, 0.8);
  Backup(b1, 0.9, 0.9, 0.8);
  Backup(b2, 0.1, 0.1, 0.8);
  const auto branch = GreedyBranch(root);
  ASSERT_EQ(branch.size(), 2u);
  EXPECT_EQ(branch[0], b);
  EXPECT_EQ(branch[1], b1);
  EXPECT_EQ(GreedyBranch(root, 1).size(), 1u);
}

TEST(MctsTree, RerootKeepsTheSubtreeAndItsStatistics) {
  auto root = std::make_unique<MctsNode>();
  MctsNode* a = Child(root.get(), 1);
  MctsNode* b = Child(root.get(), 2);
  MctsNode* a1 = Child(a, 3);
  MctsNode* a2 = Child(a, 4);
  Child(b, 5);
  Backup(a1, 1.0, 1.0, 0.8);
  Backup(a2, 0.5, 0.5, 0.8);
  const double value = a->value, count = a->count;
  EXPECT_EQ(SubtreeSize(*root), 6);
  std::unique_ptr<MctsNode> kept = Reroot(std::move(root), a);
  ASSERT_EQ(kept.get(), a);
  EXPECT_EQ(kept->parent, nullptr);
  EXPECT_EQ(SubtreeSize(*kept), 3);
  EXPECT_EQ(kept->visits, 2);
  EXPECT_DOUBLE_EQ(kept->value, value);
  EXPECT_DOUBLE_EQ(kept->count, count);
  EXPECT_EQ(kept->children[0].get(), a1);
  EXPECT_EQ(a1->parent, a);
  EXPECT_EQ(a1->depth(), 1);
  MctsNode stranger;
  EXPECT_THROW(Reroot(std::move(kept), &stranger), std::invalid_argument);
}

}  // namespace
}  // namespace dexplore
