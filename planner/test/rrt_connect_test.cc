#include "rope/planner/rrt_connect.h"

#include "rope/planner/planner.h"
#include "test_worlds.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace rope::planner {
namespace {

void expectTreeWellFormed(const Tree& t, double delta_m) {
  for (std::size_t i = 1; i < t.size(); ++i) {
    const auto& n = t.node(i);
    ASSERT_GE(n.parent, 0);
    EXPECT_LE((n.position_m - t.node(n.parent).position_m).norm(), delta_m + 1e-9);
  }
}

TEST(RrtConnect, ConnectsWithIntermediateNodesWithoutEpsilon) {
  const test::Scene s = test::wallWithHole();
  Forest forest(s.start, s.goal);
  SplitMix64 rng(3);
  PlannerStats stats;
  const RrtConnectOptions options{0.5, false, 0.5};
  ASSERT_EQ(growRrtConnect(*s.world, options, TerminationCondition::afterIterations(20000), rng,
                           forest, stats),
            PlannerStatus::kExact);
  EXPECT_EQ(forest.a.node(forest.connect_a).position_m, forest.b.node(forest.connect_b).position_m);
  expectTreeWellFormed(forest.a, 0.5);
  expectTreeWellFormed(forest.b, 0.5);
  const auto path = rawPath(forest);
  EXPECT_EQ(path.front(), s.start);
  EXPECT_EQ(path.back(), s.goal);
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    EXPECT_TRUE(s.world->isSegmentFree(path[i], path[i + 1]));
    EXPECT_LE((path[i + 1] - path[i]).norm(), 0.5 + 1e-9);
  }
  EXPECT_GT(stats.samples, 0u);
}

TEST(RrtConnect, ClassicEpsilonModeStepsAtMostEpsilon) {
  const test::Scene s = test::pillar();
  Forest forest(s.start, s.goal);
  SplitMix64 rng(5);
  PlannerStats stats;
  const RrtConnectOptions options{1.0, true, 0.4};
  ASSERT_EQ(growRrtConnect(*s.world, options, TerminationCondition::afterIterations(20000), rng,
                           forest, stats),
            PlannerStatus::kExact);
  expectTreeWellFormed(forest.a, 0.4);
  expectTreeWellFormed(forest.b, 0.4);
}

TEST(RrtConnect, SealedWallTimesOutByIterations) {
  const test::Scene s = test::sealedWall();
  Forest forest(s.start, s.goal);
  SplitMix64 rng(1);
  PlannerStats stats;
  EXPECT_EQ(growRrtConnect(*s.world, RrtConnectOptions{},
                           TerminationCondition::afterIterations(3000), rng, forest, stats),
            PlannerStatus::kTimeout);
  EXPECT_EQ(stats.iterations, 3000u);
}

TEST(RrtConnect, RejectsBadOptionsAndEndpoints) {
  EXPECT_THROW((RrtConnectOptions{0.0, false, 0.5}.validate()), std::invalid_argument);
  EXPECT_THROW((RrtConnectOptions{-1.0, false, 0.5}.validate()), std::invalid_argument);
  EXPECT_THROW((RrtConnectOptions{0.5, true, 0.0}.validate()), std::invalid_argument);
  const test::Scene s = test::pillar();
  EXPECT_EQ(checkEndpoints(*s.world, Vec3(0, 0, 1.5), s.goal), PlannerStatus::kInvalidStart);
  EXPECT_EQ(checkEndpoints(*s.world, s.start, Vec3(0, 0, 1.5)), PlannerStatus::kInvalidGoal);
  EXPECT_EQ(checkEndpoints(*s.world, s.start, Vec3(50, 0, 1.5)), PlannerStatus::kInvalidGoal);
  EXPECT_EQ(checkEndpoints(*s.world, Vec3(std::nan(""), 0, 1), s.goal),
            PlannerStatus::kInvalidStart);
  EXPECT_EQ(checkEndpoints(*s.world, s.start, s.goal), PlannerStatus::kExact);
}

}  // namespace
}  // namespace rope::planner
