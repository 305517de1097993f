#include "rope/planner/path_shorteners.h"

#include "rope/planner/certify.h"
#include "test_worlds.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

namespace rope::planner {
namespace {

// A zigzag of free segments through the empty box, from start to goal.
std::vector<Vec3> zigzag(const test::Scene& s, int teeth) {
  std::vector<Vec3> path{s.start};
  for (int k = 1; k < teeth; ++k) {
    const double t = static_cast<double>(k) / teeth;
    const Vec3 on = s.start + (s.goal - s.start) * t;
    path.push_back(on + Vec3((k % 2 == 0) ? 0.8 : -0.8, (k % 3 == 0) ? 0.5 : -0.3, 0.4));
  }
  path.push_back(s.goal);
  return path;
}

// The first path of RRT-Connect without epsilon (as the registered planners shorten).
std::vector<Vec3> rawRrtConnectPath(const test::Scene& s, std::uint64_t seed) {
  SplitMix64 rng(seed);
  Forest forest(s.start, s.goal);
  PlannerStats stats;
  const PlannerStatus st =
      growRrtConnect(*s.world, RrtConnectOptions{}, TerminationCondition::afterIterations(50000),
                     rng, forest, stats);
  EXPECT_EQ(st, PlannerStatus::kExact);
  return rawPath(forest);
}

enum class Which { kPartial, kPruning, kElastic };

std::vector<Vec3> run(Which w, const CollisionChecker& checker, const std::vector<Vec3>& path,
                      std::uint64_t seed, PlannerStats* stats = nullptr) {
  SplitMix64 rng(seed);
  switch (w) {
    case Which::kPartial:
      return partialShortcut(checker, path, PartialShortcutOptions{}, rng, stats);
    case Which::kPruning:
      return randomNodePruning(checker, path, NodePruningOptions{}, rng, stats);
    case Which::kElastic:
      return elasticStrips(checker, path, ElasticStripsOptions{}, stats);
  }
  return {};
}

const char* nameOf(Which w) {
  switch (w) {
    case Which::kPartial:
      return "partial-shortcut";
    case Which::kPruning:
      return "node-pruning";
    case Which::kElastic:
      return "elastic-strips";
  }
  return "";
}

TEST(PathShorteners, NeverLongerAlwaysCertifiedEndpointsKept) {
  struct Case {
    const char* name;
    test::Scene (*make)();
  };
  for (const Case c : {Case{"wall-with-hole", test::wallWithHole},
                       Case{"l-corridor", test::lCorridor}, Case{"pillar", test::pillar}}) {
    const test::Scene s = c.make();
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const std::vector<Vec3> raw = rawRrtConnectPath(s, seed);
      ASSERT_EQ(firstUncertifiedSegment(*s.world, raw), -1);
      for (const Which w : {Which::kPartial, Which::kPruning, Which::kElastic}) {
        PlannerStats stats;
        const std::vector<Vec3> out = run(w, *s.world, raw, seed, &stats);
        const std::string name = std::string(c.name) + " " + nameOf(w);
        ASSERT_GE(out.size(), 2u) << name;
        EXPECT_EQ(out.front(), s.start) << name;
        EXPECT_EQ(out.back(), s.goal) << name;
        EXPECT_EQ(firstUncertifiedSegment(*s.world, out), -1) << name;
        EXPECT_LE(pathCost_m(out), pathCost_m(raw) + 1e-9) << name;
        EXPECT_GE(pathCost_m(out), s.optimum_m - 1e-9) << name;
        EXPECT_GT(stats.shorten_passes, 0u) << name;
      }
    }
  }
}

TEST(PathShorteners, EmptyBoxZigzagStraightens) {
  const test::Scene s = test::emptyBox();
  const std::vector<Vec3> path = zigzag(s, 9);
  ASSERT_EQ(firstUncertifiedSegment(*s.world, path), -1);
  ASSERT_GT(pathCost_m(path), s.optimum_m * 1.05);
  // Pruning sees the goal from the start: the straight line exactly.
  SplitMix64 rng(1);
  PlannerStats stats;
  const auto pruned = randomNodePruning(*s.world, path, NodePruningOptions{}, rng, &stats);
  ASSERT_EQ(pruned.size(), 2u);
  EXPECT_NEAR(pathCost_m(pruned), s.optimum_m, 1e-12);
  EXPECT_EQ(stats.shortcuts, path.size() - 2);
  // Partial shortcut and elastic strips converge towards it.
  const auto partial = partialShortcut(*s.world, path, PartialShortcutOptions{}, rng, nullptr);
  EXPECT_LE(pathCost_m(partial), s.optimum_m * 1.02);
  ElasticStripsOptions eo;
  eo.iterations = 2000;
  eo.min_drop_m = 1e-6;
  const auto elastic = elasticStrips(*s.world, path, eo, nullptr);
  EXPECT_LE(pathCost_m(elastic), s.optimum_m * 1.03);
  EXPECT_EQ(firstUncertifiedSegment(*s.world, elastic), -1);
}

TEST(PathShorteners, PartialShortcutMovesOneCoordinate) {
  // A path in the plane z = 1 stays in it: any interpolated coordinate keeps z = 1.
  const test::Scene s = test::emptyBox();
  const std::vector<Vec3> path{Vec3(1, 1, 1), Vec3(5, 2, 1), Vec3(3, 6, 1), Vec3(8, 8, 1)};
  SplitMix64 rng(3);
  PlannerStats stats;
  const auto out = partialShortcut(*s.world, path, PartialShortcutOptions{200}, rng, &stats);
  EXPECT_GT(stats.shortcuts, 0u);
  EXPECT_EQ(stats.shorten_passes, 200u);
  EXPECT_LT(pathCost_m(out), pathCost_m(path));
  for (const Vec3& p : out) EXPECT_DOUBLE_EQ(p.z(), 1.0);
}

TEST(PathShorteners, ElasticStripsWithoutClearanceAndWithRepulsion) {
  const test::Scene s = test::pillar();
  const std::vector<Vec3> raw = rawRrtConnectPath(s, 4);
  // A checker with no clearance: contraction only.
  const AnalyticWorld& world = *s.world;
  LambdaChecker blind(
      world.bounds(), [&](const Vec3& p) { return world.isFree(p); },
      [&](const Vec3& a, const Vec3& b) { return world.isSegmentFree(a, b); }, nullptr);
  ASSERT_TRUE(std::isnan(blind.clearance_m(s.start)));
  const auto contracted = elasticStrips(blind, raw, ElasticStripsOptions{}, nullptr);
  EXPECT_EQ(firstUncertifiedSegment(world, contracted), -1);
  EXPECT_LE(pathCost_m(contracted), pathCost_m(raw) + 1e-9);
  // Strong repulsion: still certified and never longer than the input.
  ElasticStripsOptions strong;
  strong.repulsion_gain = 2.0;
  strong.clearance_threshold_m = 1.0;
  const auto repelled = elasticStrips(world, raw, strong, nullptr);
  EXPECT_EQ(firstUncertifiedSegment(world, repelled), -1);
  EXPECT_LE(pathCost_m(repelled), pathCost_m(raw) + 1e-9);
}

TEST(PathShorteners, SameSeedSamePathBitForBit) {
  const test::Scene s = test::wallWithHole();
  const std::vector<Vec3> raw = rawRrtConnectPath(s, 2);
  for (const Which w : {Which::kPartial, Which::kPruning, Which::kElastic}) {
    EXPECT_EQ(run(w, *s.world, raw, 5), run(w, *s.world, raw, 5)) << nameOf(w);
  }
  EXPECT_NE(run(Which::kPartial, *s.world, raw, 5), run(Which::kPartial, *s.world, raw, 6));
}

TEST(PathShorteners, BadOptionsThrowNamingTheField) {
  const test::Scene s = test::emptyBox();
  const std::vector<Vec3> path{s.start, Vec3(5, 5, 5), s.goal};
  SplitMix64 rng(1);
  auto expectField = [](const std::function<void()>& f, const char* field) {
    try {
      f();
      ADD_FAILURE() << "expected std::invalid_argument for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  expectField([&] { (void)partialShortcut(*s.world, path, PartialShortcutOptions{0}, rng); },
              "attempts");
  expectField(
      [&] {
        (void)randomNodePruning(*s.world, path, NodePruningOptions{0, true}, rng);
      },
      "attempts");
  auto elastic = [&](auto edit, const char* field) {
    ElasticStripsOptions o;
    edit(o);
    expectField([&] { (void)elasticStrips(*s.world, path, o); }, field);
  };
  elastic([](ElasticStripsOptions& o) { o.delta_m = 0.0; }, "delta_m");
  elastic([](ElasticStripsOptions& o) { o.iterations = 0; }, "iterations");
  elastic([](ElasticStripsOptions& o) { o.contraction_gain = 1.5; }, "contraction_gain");
  elastic([](ElasticStripsOptions& o) { o.repulsion_gain = -1.0; }, "repulsion_gain");
  elastic([](ElasticStripsOptions& o) { o.clearance_threshold_m = std::nan(""); },
          "clearance_threshold_m");
  elastic([](ElasticStripsOptions& o) { o.gradient_step_m = 0.0; }, "gradient_step_m");
  elastic([](ElasticStripsOptions& o) { o.min_drop_m = -1.0; }, "min_drop_m");
  ShortenedRrtConnectOptions p;
  p.delta_m = -0.6;
  expectField([&] { ShortenedRrtConnect planner(p); }, "delta_m");
}

TEST(ShortenedRrtConnect, EveryShortenerPlansCertifiedPaths) {
  const test::Scene s = test::wallWithHole();
  for (const PathShortener k : {PathShortener::kPartialShortcut, PathShortener::kNodePruning,
                                PathShortener::kElasticStrips}) {
    ShortenedRrtConnectOptions o;
    o.shortener = k;
    o.seed = 3;
    ShortenedRrtConnect planner(o);
    EXPECT_EQ(planner.name(), toString(k));
    const auto t = TerminationCondition::afterIterations(50000);
    const PlanResult r = planner.solve(*s.world, s.start, s.goal, t);
    ASSERT_EQ(r.status, PlannerStatus::kExact) << toString(k);
    EXPECT_EQ(firstUncertifiedSegment(*s.world, r.path), -1) << toString(k);
    EXPECT_EQ(r.path.front(), s.start);
    EXPECT_EQ(r.path.back(), s.goal);
    EXPECT_LE(r.stats.cost_m, r.stats.cost_found_m + 1e-9) << toString(k);
    EXPECT_GE(r.stats.cost_m, s.optimum_m - 1e-9) << toString(k);
    EXPECT_EQ(r.stats.waypoints, r.path.size());
    EXPECT_GT(r.stats.waypoints_found, 0u);
    EXPECT_GT(r.stats.shorten_segment_checks, 0u);
    EXPECT_GT(r.stats.nodes_a, 0u);
    EXPECT_GT(r.stats.nodes_b, 0u);
    // Same seed, same path; the object re-seeds per solve.
    EXPECT_EQ(planner.solve(*s.world, s.start, s.goal, t).path, r.path) << toString(k);
    EXPECT_EQ(planner.solve(*s.world, Vec3(0, 0, 0), s.goal, t).status,
              PlannerStatus::kInvalidStart);
    EXPECT_EQ(planner.solve(*s.world, s.start, Vec3(0, 3, 9), t).status,
              PlannerStatus::kInvalidGoal);
  }
}

TEST(ShortenedRrtConnect, SealedWallTimesOut) {
  const test::Scene s = test::sealedWall();
  ShortenedRrtConnect planner(ShortenedRrtConnectOptions{});
  const PlanResult r =
      planner.solve(*s.world, s.start, s.goal, TerminationCondition::afterIterations(2000));
  EXPECT_EQ(r.status, PlannerStatus::kTimeout);
  EXPECT_TRUE(r.path.empty());
}

}  // namespace
}  // namespace rope::planner
