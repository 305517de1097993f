#include "rope/planner/rrt.h"

#include "rope/planner/certify.h"
#include "test_worlds.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace rope::planner {
namespace {

PlanResult plan(const test::Scene& s, std::uint64_t seed, std::uint64_t iterations = 50000,
                double goal_bias = 0.05) {
  RrtOptions o;
  o.seed = seed;
  o.goal_bias = goal_bias;
  Rrt rrt(o);
  return rrt.solve(*s.world, s.start, s.goal, TerminationCondition::afterIterations(iterations));
}

void expectValid(const test::Scene& s, const PlanResult& r, const char* name) {
  ASSERT_EQ(r.status, PlannerStatus::kExact) << name;
  EXPECT_EQ(r.path.front(), s.start) << name;
  EXPECT_EQ(r.path.back(), s.goal) << name;
  EXPECT_EQ(firstUncertifiedSegment(*s.world, r.path), -1) << name;
  EXPECT_GE(r.stats.cost_m, s.optimum_m - 1e-9) << name;
  EXPECT_EQ(r.stats.waypoints, r.path.size()) << name;
  EXPECT_NEAR(r.stats.cost_m, pathCost_m(r.path), 1e-12) << name;
  EXPECT_GT(r.stats.segment_checks, 0u) << name;
  EXPECT_GE(r.stats.nodes_a, r.path.size()) << name;
}

TEST(Rrt, GoalBiasOneWalksTheStraightLineInEpsilonSteps) {
  const test::Scene s = test::emptyBox();
  const PlanResult r = plan(s, 1, 1000, 1.0);
  expectValid(s, r, "empty");
  EXPECT_NEAR(r.stats.cost_m, s.optimum_m, 1e-9);
  // ceil(|goal - start| / epsilon) steps of at most epsilon.
  EXPECT_EQ(r.path.size(), static_cast<std::size_t>(std::ceil(s.optimum_m / 0.6)) + 1);
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    EXPECT_LE((r.path[i] - r.path[i - 1]).norm(), 0.6 + 1e-12);
  }
}

TEST(Rrt, FindsCertifiedPathsInTheAnalyticWorlds) {
  struct Case {
    const char* name;
    test::Scene (*make)();
  };
  for (const Case c : {Case{"empty", test::emptyBox}, Case{"wall-with-hole", test::wallWithHole},
                       Case{"l-corridor", test::lCorridor}}) {
    const test::Scene s = c.make();
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const PlanResult r = plan(s, seed);
      expectValid(s, r, c.name);
      EXPECT_DOUBLE_EQ(r.stats.cost_m, r.stats.cost_found_m) << c.name;  // never shortened
      for (std::size_t i = 1; i + 1 < r.path.size(); ++i) {
        EXPECT_LE((r.path[i] - r.path[i - 1]).norm(), 0.6 + 1e-12) << c.name;
      }
    }
  }
}

TEST(Rrt, SameSeedSamePathBitForBit) {
  const test::Scene s = test::wallWithHole();
  const PlanResult a = plan(s, 7);
  const PlanResult b = plan(s, 7);
  ASSERT_EQ(a.status, PlannerStatus::kExact);
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.stats.iterations, b.stats.iterations);
  EXPECT_EQ(a.stats.segment_checks, b.stats.segment_checks);
  RrtOptions o;
  o.seed = 7;
  Rrt rrt(o);
  const auto t = TerminationCondition::afterIterations(50000);
  EXPECT_EQ(rrt.solve(*s.world, s.start, s.goal, t).path, a.path);
  EXPECT_EQ(rrt.solve(*s.world, s.start, s.goal, t).path, a.path);  // re-seeded each solve
  EXPECT_NE(plan(s, 8).path, a.path);
}

TEST(Rrt, InvalidStartAndGoal) {
  const test::Scene s = test::pillar();
  Rrt rrt(RrtOptions{});
  const auto t = TerminationCondition::afterIterations(100);
  const double nan = std::nan("");
  EXPECT_EQ(rrt.solve(*s.world, Vec3(nan, 0, 1), s.goal, t).status, PlannerStatus::kInvalidStart);
  EXPECT_EQ(rrt.solve(*s.world, Vec3(0, 0, 1.5), s.goal, t).status, PlannerStatus::kInvalidStart);
  EXPECT_EQ(rrt.solve(*s.world, s.start, Vec3(5, 0, 30), t).status, PlannerStatus::kInvalidGoal);
  const PlanResult r = rrt.solve(*s.world, s.start, Vec3(0.2, 0.2, 1), t);
  EXPECT_EQ(r.status, PlannerStatus::kInvalidGoal);
  EXPECT_TRUE(r.path.empty());
}

TEST(Rrt, BadOptionsThrowNamingTheField) {
  auto message = [](RrtOptions o) -> std::string {
    try {
      Rrt rrt(o);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  RrtOptions o;
  o.epsilon_m = 0.0;
  EXPECT_NE(message(o).find("epsilon_m"), std::string::npos);
  o.epsilon_m = std::nan("");
  EXPECT_NE(message(o).find("epsilon_m"), std::string::npos);
  o = RrtOptions{};
  o.goal_bias = 1.5;
  EXPECT_NE(message(o).find("goal_bias"), std::string::npos);
  o.goal_bias = -0.1;
  EXPECT_NE(message(o).find("goal_bias"), std::string::npos);
}

TEST(Rrt, SealedWallTimesOutAtTheIterationLimit) {
  const test::Scene s = test::sealedWall();
  const PlanResult r = plan(s, 1, 3000);
  EXPECT_EQ(r.status, PlannerStatus::kTimeout);
  EXPECT_TRUE(r.path.empty());
  EXPECT_EQ(r.stats.iterations, 3000u);
  EXPECT_EQ(r.stats.samples, 3000u);
}

}  // namespace
}  // namespace rope::planner
