#include "rope/planner/tree.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rope::planner {
namespace {

TEST(Tree, BranchesGetIntermediateNodesEveryDelta) {
  Tree t(TreeId::kA, Vec3(0, 0, 0));
  const auto end = t.addBranch(0, Vec3(1.0, 0, 0), 0.3);  // ceil(1.0 / 0.3) = 4 pieces
  EXPECT_EQ(t.size(), 5u);
  EXPECT_EQ(t.node(end).position_m, Vec3(1.0, 0, 0));
  EXPECT_NEAR(t.node(end).cost_m, 1.0, 1e-12);
  for (std::size_t i = 1; i < t.size(); ++i) {
    const auto& n = t.node(i);
    EXPECT_LE((n.position_m - t.node(n.parent).position_m).norm(), 0.3 + 1e-12);
  }
  EXPECT_EQ(t.pathToRoot(end).size(), 5u);
  EXPECT_EQ(t.pathToRoot(end).back(), 0);
}

TEST(Tree, RewiringAndCostRecomputation) {
  Tree t(TreeId::kB, Vec3(0, 0, 0));
  const auto a = t.add(Vec3(0, 1, 0), 0);
  const auto b = t.add(Vec3(1, 1, 0), a);
  const auto c = t.add(Vec3(2, 1, 0), b);
  EXPECT_NEAR(t.node(c).cost_m, 3.0, 1e-12);
  t.setParent(b, 0);
  t.recomputeCosts();
  EXPECT_NEAR(t.node(b).cost_m, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(t.node(c).cost_m, std::sqrt(2.0) + 1.0, 1e-12);
  EXPECT_EQ(t.nearest(Vec3(1.9, 1.2, 0)), c);
  EXPECT_EQ(t.id(), TreeId::kB);
}

}  // namespace
}  // namespace rope::planner
