#include "rope/planner/rrt_star.h"

#include "rope/planner/certify.h"
#include "test_worlds.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace rope::planner {
namespace {

RrtStarOptions options(bool informed, bool use_epsilon, std::uint64_t seed) {
  RrtStarOptions o;
  o.informed = informed;
  o.use_epsilon = use_epsilon;
  o.seed = seed;
  return o;
}

PlanResult plan(const test::Scene& s, const RrtStarOptions& o, std::uint64_t iterations) {
  RrtStar planner(o);
  return planner.solve(*s.world, s.start, s.goal,
                       TerminationCondition::afterIterations(iterations));
}

void expectValid(const test::Scene& s, const PlanResult& r, const std::string& name) {
  ASSERT_EQ(r.status, PlannerStatus::kExact) << name;
  EXPECT_EQ(r.path.front(), s.start) << name;
  EXPECT_EQ(r.path.back(), s.goal) << name;
  EXPECT_EQ(firstUncertifiedSegment(*s.world, r.path), -1) << name;
  EXPECT_GE(r.stats.cost_m, s.optimum_m - 1e-9) << name;
  EXPECT_LE(r.stats.cost_m, r.stats.cost_found_m + 1e-9) << name;
  EXPECT_EQ(r.stats.waypoints, r.path.size()) << name;
  EXPECT_NEAR(r.stats.cost_m, pathCost_m(r.path), 1e-9) << name;
}

TEST(RrtStar, EmptyBoxConvergesToTheStraightLine) {
  const test::Scene s = test::emptyBox();
  struct Case {
    const char* name;
    bool informed;
    bool eps;
    double epsilon_m;
    std::uint64_t iterations;
    double tolerance;  // relative, over the straight line
  };
  for (const Case c : {Case{"rrt-star", false, true, 2.0, 10000, 0.03},
                       Case{"informed-rrt-star", true, true, 2.0, 4000, 0.02},
                       Case{"informed-rrt-star default step", true, true, 0.6, 20000, 0.05},
                       Case{"informed-rrt-star-noeps", true, false, 0.6, 3000, 0.03}}) {
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      RrtStarOptions o = options(c.informed, c.eps, seed);
      o.epsilon_m = c.epsilon_m;
      const PlanResult r = plan(s, o, c.iterations);
      expectValid(s, r, c.name);
      EXPECT_LE(r.stats.cost_m, s.optimum_m * (1.0 + c.tolerance)) << c.name << " seed " << seed;
      // Anytime: it ran to the limit.
      EXPECT_EQ(r.stats.iterations, c.iterations) << c.name;
    }
  }
}

TEST(RrtStar, FindsCertifiedPathsAroundObstacles) {
  struct Case {
    const char* name;
    test::Scene (*make)();
  };
  for (const Case c :
       {Case{"wall-with-hole", test::wallWithHole}, Case{"l-corridor", test::lCorridor}}) {
    const test::Scene s = c.make();
    for (const bool informed : {false, true}) {
      for (const bool eps : {true, false}) {
        const std::string name =
            std::string(c.name) + (informed ? " informed" : "") + (eps ? "" : " noeps");
        RrtStarOptions o = options(informed, eps, 3);
        o.epsilon_m = 1.0;
        const PlanResult r = plan(s, o, 10000);
        expectValid(s, r, name);
        EXPECT_LE(r.stats.cost_m, s.optimum_m * 1.2) << name;
        if (eps) {
          for (std::size_t i = 1; i < r.path.size(); ++i) {
            EXPECT_LE((r.path[i] - r.path[i - 1]).norm(), 1.0 + 1e-9) << name;
          }
        }
      }
    }
  }
}

TEST(RrtStar, InformedImprovesWithIterations) {
  const test::Scene s = test::wallWithHole();
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    // Same seed: the longer run extends the shorter one, so its cost can only be lower.
    RrtStarOptions o = options(true, true, seed);
    o.epsilon_m = 1.0;
    const PlanResult few = plan(s, o, 1000);
    const PlanResult many = plan(s, o, 10000);
    expectValid(s, few, "few");
    expectValid(s, many, "many");
    EXPECT_DOUBLE_EQ(many.stats.cost_found_m, few.stats.cost_found_m) << seed;
    EXPECT_LT(many.stats.cost_m, few.stats.cost_m) << seed;
    EXPECT_LT(many.stats.cost_m, many.stats.cost_found_m) << seed;
    EXPECT_LE(many.stats.cost_m, s.optimum_m * 1.05) << seed;
  }
}

TEST(RrtStar, FixedRewireRadius) {
  const test::Scene s = test::pillar();
  RrtStarOptions o = options(false, true, 2);
  o.rewire_radius_m = 1.0;
  const PlanResult r = plan(s, o, 3000);
  expectValid(s, r, "fixed radius");
  EXPECT_LE(r.stats.cost_m, s.optimum_m * 1.15);
}

TEST(RrtStar, ProlateHyperspheroidSamplesFillTheEllipsoid) {
  SplitMix64 rng(5);
  const Vec3 a(1, 2, 3);
  const Vec3 b(4, -2, 3);  // |b - a| = 5
  const double c = 6.0;
  Vec3 mean = Vec3::Zero();
  double widest = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Vec3 x = sampleProlateHyperspheroid(a, b, c, rng);
    EXPECT_LE((x - a).norm() + (x - b).norm(), c + 1e-9);
    mean += x / n;
    // Distance from the focal axis reaches the conjugate radius sqrt(c^2 - 5^2) / 2.
    const Vec3 axis = (b - a).normalized();
    const Vec3 off = (x - a) - axis * (x - a).dot(axis);
    widest = std::max(widest, off.norm());
  }
  EXPECT_LT((mean - (a + b) / 2.0).norm(), 0.05);
  EXPECT_GT(widest, 0.95 * std::sqrt(c * c - 25.0) / 2.0);
  // A degenerate ellipsoid (diameter = focal distance) is the segment itself.
  const Vec3 x = sampleProlateHyperspheroid(a, b, 5.0, rng);
  EXPECT_NEAR((x - a).norm() + (x - b).norm(), 5.0, 1e-9);
}

TEST(RrtStar, SameSeedSamePathBitForBit) {
  const test::Scene s = test::wallWithHole();
  const RrtStarOptions o = options(true, true, 9);
  const PlanResult a = plan(s, o, 2000);
  const PlanResult b = plan(s, o, 2000);
  ASSERT_EQ(a.status, PlannerStatus::kExact);
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.stats.segment_checks, b.stats.segment_checks);
  EXPECT_EQ(a.stats.samples, b.stats.samples);
  RrtStar planner(o);
  const auto t = TerminationCondition::afterIterations(2000);
  EXPECT_EQ(planner.solve(*s.world, s.start, s.goal, t).path, a.path);
  EXPECT_EQ(planner.solve(*s.world, s.start, s.goal, t).path, a.path);
  EXPECT_NE(plan(s, options(true, true, 10), 2000).path, a.path);
}

TEST(RrtStar, InvalidStartAndGoal) {
  const test::Scene s = test::pillar();
  RrtStar planner(RrtStarOptions{});
  const auto t = TerminationCondition::afterIterations(100);
  EXPECT_EQ(planner.solve(*s.world, Vec3(std::nan(""), 0, 1), s.goal, t).status,
            PlannerStatus::kInvalidStart);
  EXPECT_EQ(planner.solve(*s.world, Vec3(0, 0, 1.5), s.goal, t).status,
            PlannerStatus::kInvalidStart);
  EXPECT_EQ(planner.solve(*s.world, s.start, Vec3(50, 0, 1), t).status,
            PlannerStatus::kInvalidGoal);
  EXPECT_EQ(planner.solve(*s.world, s.start, Vec3(0.2, 0.2, 1), t).status,
            PlannerStatus::kInvalidGoal);
}

TEST(RrtStar, BadOptionsThrowNamingTheField) {
  auto message = [](RrtStarOptions o) -> std::string {
    try {
      RrtStar planner(o);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  RrtStarOptions o;
  o.epsilon_m = -1.0;
  EXPECT_NE(message(o).find("epsilon_m"), std::string::npos);
  o = RrtStarOptions{};
  o.goal_bias = 2.0;
  EXPECT_NE(message(o).find("goal_bias"), std::string::npos);
  o = RrtStarOptions{};
  o.rewire_radius_m = -0.5;
  EXPECT_NE(message(o).find("rewire_radius_m"), std::string::npos);
  o = RrtStarOptions{};
  o.gamma_m = std::nan("");
  EXPECT_NE(message(o).find("gamma_m"), std::string::npos);
}

TEST(RrtStar, SealedWallTimesOut) {
  const test::Scene s = test::sealedWall();
  const PlanResult r = plan(s, options(true, true, 1), 2000);
  EXPECT_EQ(r.status, PlannerStatus::kTimeout);
  EXPECT_TRUE(r.path.empty());
  EXPECT_EQ(r.stats.iterations, 2000u);
}

}  // namespace
}  // namespace rope::planner
