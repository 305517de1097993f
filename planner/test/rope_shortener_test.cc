#include "rope/planner/rope_shortener.h"

#include "rope/planner/analytic_world.h"
#include "rope/planner/plan_result.h"
#include "test_worlds.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace rope::planner {
namespace {

ShortenOptions withDelta(double delta_m) {
  ShortenOptions o;
  o.delta_m = delta_m;
  return o;
}

void expectNonIncreasing(const std::vector<double>& costs, double start_cost) {
  double prev = start_cost;
  for (const double c : costs) {
    EXPECT_LE(c, prev + 1e-12);
    prev = c;
  }
}

TEST(ShortenPath, ZigZagInEmptyBoxBecomesTheStraightLine) {
  const test::Scene s = test::emptyBox();
  const std::vector<Vec3> zigzag{s.start, Vec3(8, 2, 2), Vec3(2, 7, 3), Vec3(9, 9, 9), s.goal};
  ShortenStats stats;
  const auto out = shortenPath(*s.world, zigzag, withDelta(0.5), &stats);
  EXPECT_NEAR(pathCost_m(out), s.optimum_m, 1e-9);
  EXPECT_EQ(out.front(), s.start);
  EXPECT_EQ(out.back(), s.goal);
  for (std::size_t i = 0; i + 1 < out.size(); ++i) {
    EXPECT_LE((out[i + 1] - out[i]).norm(), 0.5 + 1e-9);
  }
  expectNonIncreasing(stats.cost_after_pass_m, pathCost_m(zigzag));
}

TEST(ShortenPath, DetourAroundPillarReachesTheOptimum) {
  const test::Scene s = test::pillar();
  const std::vector<Vec3> detour{s.start, Vec3(-5, 5, 2.5), Vec3(0, 5, 0.5), Vec3(5, 5, 2.5),
                                 s.goal};
  ShortenStats stats;
  const auto out = shortenPath(*s.world, detour, withDelta(0.1), &stats);
  EXPECT_LE(pathCost_m(out), s.optimum_m * 1.01);
  EXPECT_GE(pathCost_m(out), s.optimum_m - 1e-9);
  for (std::size_t i = 0; i + 1 < out.size(); ++i) {
    ASSERT_TRUE(s.world->isSegmentFree(out[i], out[i + 1]));
  }
  expectNonIncreasing(stats.cost_after_pass_m, pathCost_m(detour));
  EXPECT_GT(stats.shortcuts, 0u);
}

// A wall to climb over whose top is 2 m lower for y > 0. A path over the high part stays there
// under shortcuts and corner cuts (its two corners sit on the high top edges); the wrap shift
// moves it sideways onto the low part.
TEST(ShortenPath, WrapShiftMovesTheCrossingToALowerPass) {
  AnalyticWorld world({Vec3(0, -5, 0), Vec3(10, 5, 10)});
  world.addBox(Vec3(4.7, -5, 0), Vec3(5.3, 0, 8));
  world.addBox(Vec3(4.7, 0, 0), Vec3(5.3, 5, 6));
  const Vec3 start(1, -0.5, 1), goal(9, -0.5, 1);
  const std::vector<Vec3> over_high{start, Vec3(4.7, -0.5, 8.01), Vec3(5.3, -0.5, 8.01), goal};
  ShortenOptions o = withDelta(0.5);
  o.shift_wraps_m = 0.0;
  const auto stays = shortenPath(world, over_high, o);
  EXPECT_GT(pathCost_m(stays), 16.0);
  o.shift_wraps_m = 0.8;
  ShortenStats stats;
  const auto moved = shortenPath(world, over_high, o, &stats);
  EXPECT_GE(stats.wrap_shifts, 1u);
  // Over the low top edges near y = 0: 2 * |(3.7, 0.5, 5)| + 0.6 = 13.08 m.
  EXPECT_LT(pathCost_m(moved), 13.4);
  for (std::size_t i = 0; i + 1 < moved.size(); ++i) {
    ASSERT_TRUE(world.isSegmentFree(moved[i], moved[i + 1]));
  }
  expectNonIncreasing(stats.cost_after_pass_m, pathCost_m(over_high));
  // The same after convergence (shift_when_converged), with corner refinement in the trials.
  o.shift_when_converged = true;
  ShortenStats late;
  const auto late_moved = shortenPath(world, over_high, o, &late);
  EXPECT_GE(late.wrap_shifts, 1u);
  EXPECT_LT(pathCost_m(late_moved), 13.4);
  expectNonIncreasing(late.cost_after_pass_m, pathCost_m(over_high));
}

TEST(ShortenOptions, BadShiftOptionsNameTheField) {
  ShortenOptions o;
  o.shift_wraps_m = -1.0;
  EXPECT_THROW(
      {
        try {
          o.validate();
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("shift_wraps_m"), std::string::npos);
          throw;
        }
      },
      std::invalid_argument);
  o = ShortenOptions{};
  o.wrap_gap_m = 0.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

TEST(ShortenPath, WithoutConvergenceDoesOnePass) {
  const test::Scene s = test::lCorridor();
  const std::vector<Vec3> p{s.start, Vec3(1, 1, 1), s.goal};
  ShortenOptions o = withDelta(0.5);
  o.converge = false;
  ShortenStats stats;
  const auto out = shortenPath(*s.world, p, o, &stats);
  EXPECT_EQ(stats.passes, 1u);
  EXPECT_LE(pathCost_m(out), pathCost_m(p));
}

TEST(ShortenTrees, RewiredTreesHoldTheShortenedPath) {
  for (auto make : {test::lCorridor, test::pillar, test::wallWithHole}) {
    const test::Scene s = make();
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      Forest forest(s.start, s.goal);
      SplitMix64 rng(seed);
      PlannerStats ps;
      ASSERT_EQ(growRrtConnect(*s.world, RrtConnectOptions{0.3, false, 0.3},
                               TerminationCondition::afterIterations(20000), rng, forest, ps),
                PlannerStatus::kExact);
      const auto raw = rawPath(forest);
      const std::size_t n_a = forest.a.size();
      const std::size_t n_b = forest.b.size();
      ShortenStats stats;
      const auto out = shortenTrees(*s.world, forest, withDelta(0.3), &stats);
      // The trees were rewired so that tree-to-path gives back the shortened path (Alg. 1).
      EXPECT_EQ(rawPath(forest), out);
      const double cost = pathCost_m(out);
      EXPECT_NEAR(forest.a.node(forest.connect_a).cost_m + forest.b.node(forest.connect_b).cost_m,
                  cost, 1e-9);
      expectNonIncreasing(stats.cost_after_pass_m, pathCost_m(raw));
      EXPECT_GE(forest.a.size(), n_a);  // eq. 5: n' <= n_rope
      EXPECT_GE(forest.b.size(), n_b);
      EXPECT_LE(cost, s.optimum_m * 1.02);
    }
  }
}

TEST(ShortenOptions, RejectsBadValues) {
  const test::Scene s = test::emptyBox();
  const std::vector<Vec3> p{s.start, Vec3(5, 5, 5), s.goal};
  EXPECT_THROW((void)shortenPath(*s.world, p, withDelta(0.0)), std::invalid_argument);
  EXPECT_THROW((void)shortenPath(*s.world, p, withDelta(-0.3)), std::invalid_argument);
  ShortenOptions o;
  o.max_passes = 0;
  EXPECT_THROW((void)shortenPath(*s.world, p, o), std::invalid_argument);
  o = ShortenOptions{};
  o.min_gain_m = -1.0;
  EXPECT_THROW((void)shortenPath(*s.world, p, o), std::invalid_argument);
  o = ShortenOptions{};
  o.convergence_ratio = 1.0;
  EXPECT_THROW((void)shortenPath(*s.world, p, o), std::invalid_argument);
  o.convergence_ratio = std::nan("");
  EXPECT_THROW((void)shortenPath(*s.world, p, o), std::invalid_argument);
}

}  // namespace
}  // namespace rope::planner
