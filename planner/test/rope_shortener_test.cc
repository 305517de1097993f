#include "rope/planner/rope_shortener.h"

#include "rope/planner/analytic_world.h"
#include "rope/planner/certify.h"
#include "rope/planner/plan_result.h"
#include "rope/planner/rng.h"
#include "rope/planner/rrt_connect.h"
#include "rope/planner/rrt_rope.h"
#include "test_worlds.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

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

// ---- The paper-exact preset against a literal reference -------------------------------------

// Algorithms 1-2 of Petit & Lussier Desbiens (SMC 2021) written out plainly on a path (the
// "simplified version on a given path" of Sec. III-B), sharing no code with the shortener: i
// runs from the start; for each i, j runs from the last node back to i + 1; the first j whose
// segment is free ends the search for this i (line 17); if it also lowers the cost (Algorithm 2:
// dist + cost(q_i) < cost(q_j), costs along the path from the start) and the subpath is not
// already straight (the text's bypass, with a 1e-9 rounding margin), the subpath is replaced by
// intermediate nodes every delta at most and i restarts at 0 (line 16).
std::vector<Vec3> referenceAlgorithm1(const CollisionChecker& checker, std::vector<Vec3> tau,
                                      double delta_m) {
  const auto costs = [](const std::vector<Vec3>& t) {
    std::vector<double> c(t.size(), 0.0);
    for (std::size_t k = 1; k < t.size(); ++k) c[k] = c[k - 1] + (t[k] - t[k - 1]).norm();
    return c;
  };
  std::vector<double> cost = costs(tau);
  for (long i = 0; i < static_cast<long>(tau.size()); ++i) {
    for (long j = static_cast<long>(tau.size()) - 1; j >= i + 1; --j) {
      const Vec3 qi = tau[static_cast<std::size_t>(i)];
      const Vec3 qj = tau[static_cast<std::size_t>(j)];
      if (!checker.isSegmentFree(qi, qj)) continue;
      const double dist = (qj - qi).norm();
      const double ci = cost[static_cast<std::size_t>(i)];
      const double cj = cost[static_cast<std::size_t>(j)];
      const bool straight = (cj - ci) - dist <= 1e-9 * (cj - ci);
      if (!straight && dist + ci < cj) {
        const long n = std::max(1L, static_cast<long>(std::ceil(dist / delta_m)));
        std::vector<Vec3> next(tau.begin(), tau.begin() + i + 1);
        for (long k = 1; k < n; ++k) {
          next.push_back(qi + (qj - qi) * (static_cast<double>(k) / static_cast<double>(n)));
        }
        next.insert(next.end(), tau.begin() + j, tau.end());
        tau = next;
        cost = costs(tau);
        i = -1;
      }
      break;
    }
  }
  return tau;
}

void expectSameNodes(const std::vector<Vec3>& got, const std::vector<Vec3>& want,
                     const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_LE((got[k] - want[k]).cwiseAbs().maxCoeff(), 1e-12) << what << ", node " << k;
  }
}

struct NamedScene {
  const char* name;
  std::function<test::Scene()> make;
};

std::vector<NamedScene> paperScenes() {
  return {{"emptyBox", test::emptyBox},
          {"wallWithHole", test::wallWithHole},
          {"lCorridor", test::lCorridor},
          {"pillar", test::pillar},
          {"sideGapWall", test::sideGapWall},
          {"overUnderWalls", test::overUnderWalls},
          {"zCorridor", test::zCorridor},
          {"twoHoleWall", test::twoHoleWall},
          {"sphere", test::sphere}};
}

TEST(PaperExact, PresetTurnsEveryDepartureOff) {
  const ShortenOptions o = ShortenOptions::paperExact(0.4);
  EXPECT_EQ(o.delta_m, 0.4);
  EXPECT_TRUE(o.restart_after_shortcut);
  EXPECT_FALSE(o.converge);
  EXPECT_EQ(o.min_gain_m, 0.0);
  EXPECT_FALSE(o.refine_corners);
  EXPECT_FALSE(o.slide_corners);
  EXPECT_EQ(o.shift_wraps_m, 0.0);
  EXPECT_FALSE(o.taut_corners);
  o.validate();
  const ShortenOptions d;
  EXPECT_FALSE(d.restart_after_shortcut);  // the default is unchanged
  const RrtRopeOptions r = RrtRopeOptions::paper(0.4, 7);
  EXPECT_EQ(r.delta_m, 0.4);
  EXPECT_EQ(r.seed, 7u);
  EXPECT_EQ(r.restarts, 0u);
  EXPECT_TRUE(r.shortening.restart_after_shortcut);
  r.validate();
}

TEST(PaperExact, PathFormMatchesTheReferenceNodeForNode) {
  const test::Scene s = test::pillar();
  const std::vector<Vec3> detour{s.start,         Vec3(-5, 5, 2.5), Vec3(0, 5, 0.5),
                                 Vec3(5, 5, 2.5), Vec3(4, -3, 1),   s.goal};
  for (const double delta : {0.1, 0.3, 0.8}) {
    std::vector<Vec3> sampled{detour.front()};  // the detour with nodes every delta, as a search
    for (std::size_t k = 0; k + 1 < detour.size(); ++k) {
      const double d = (detour[k + 1] - detour[k]).norm();
      const long n = std::max(1L, static_cast<long>(std::ceil(d / delta)));
      for (long m = 1; m <= n; ++m) {
        sampled.push_back(detour[k] + (detour[k + 1] - detour[k]) *
                                          (static_cast<double>(m) / static_cast<double>(n)));
      }
    }
    ShortenStats stats;
    const auto got = shortenPath(*s.world, sampled, ShortenOptions::paperExact(delta), &stats);
    const auto want = referenceAlgorithm1(*s.world, sampled, delta);
    expectSameNodes(got, want, "pillar detour, delta " + std::to_string(delta));
    EXPECT_GT(stats.shortcuts, 0u);
    EXPECT_EQ(stats.passes, 1u);
    EXPECT_LT(pathCost_m(got), pathCost_m(sampled));
  }
}

// On the trees of a real search: the preset's shortenTrees against the reference on the same
// raw path, several worlds, seeds and deltas; then RrtRope with RrtRopeOptions::paper returns
// that same path, certified, and again on a second run.
TEST(PaperExact, TreeFormMatchesTheReferenceNodeForNode) {
  int compared = 0;
  int shortened = 0;
  for (const auto& named : paperScenes()) {
    for (const double delta : {0.25, 0.6, 1.1}) {
      for (std::uint64_t seed = 1; seed <= 4; ++seed) {
        const test::Scene s = named.make();
        const std::string what = std::string(named.name) + ", delta " + std::to_string(delta) +
                                 ", seed " + std::to_string(seed);
        RrtRope planner(RrtRopeOptions::paper(delta, seed));
        const PlanResult r =
            planner.solve(*s.world, s.start, s.goal, TerminationCondition::afterSeconds(30.0));
        ASSERT_EQ(r.status, PlannerStatus::kExact) << what;
        const std::vector<Vec3> raw = planner.lastRawPath();
        const auto want = referenceAlgorithm1(*s.world, raw, delta);
        expectSameNodes(r.path, want, what);
        EXPECT_EQ(firstUncertifiedSegment(*s.world, r.path), -1) << what;
        EXPECT_LE(pathCost_m(r.path), pathCost_m(raw) + 1e-12) << what;
        // The same search by hand, shortened on its trees by the preset.
        Forest forest(s.start, s.goal);
        SplitMix64 rng(seed);
        PlannerStats stats;
        RrtConnectOptions search;
        search.delta_m = delta;
        ASSERT_EQ(
            growRrtConnect(*s.world, search, TerminationCondition::never(), rng, forest, stats),
            PlannerStatus::kExact)
            << what;
        expectSameNodes(rawPath(forest), raw, what + " (raw path)");
        const auto trees = shortenTrees(*s.world, forest, ShortenOptions::paperExact(delta));
        expectSameNodes(trees, want, what + " (shortenTrees)");
        // The rewired trees hold that path (lines 11-12 and 15: tau_raw read from the trees).
        expectSameNodes(rawPath(forest), want, what + " (path of the rewired trees)");
        // Deterministic: a second solve gives the same nodes.
        const PlanResult again =
            planner.solve(*s.world, s.start, s.goal, TerminationCondition::afterSeconds(30.0));
        expectSameNodes(again.path, r.path, what + " (second run)");
        ++compared;
        if (want.size() != raw.size() || pathCost_m(want) < pathCost_m(raw)) ++shortened;
      }
    }
  }
  EXPECT_EQ(compared, 9 * 3 * 4);
  EXPECT_GT(shortened, compared / 2);  // the comparisons are not all trivial
}

}  // namespace
}  // namespace rope::planner
