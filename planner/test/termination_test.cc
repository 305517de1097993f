#include "rope/planner/termination.h"

#include "rope/planner/a_star.h"
#include "rope/planner/certify.h"
#include "rope/planner/path_shorteners.h"
#include "rope/planner/rope_shortener.h"
#include "rope/planner/rrt.h"
#include "rope/planner/rrt_rope.h"
#include "rope/planner/rrt_star.h"
#include "test_worlds.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace rope::planner {
namespace {

TEST(TerminationCondition, IterationLimitsCompose) {
  const auto ten = TerminationCondition::afterIterations(10);
  const auto five = TerminationCondition::afterIterations(5);
  EXPECT_FALSE(ten.shouldStop(9));
  EXPECT_TRUE(ten.shouldStop(10));
  const auto either = ten || five;
  EXPECT_TRUE(either.shouldStop(5));
  EXPECT_FALSE(either.shouldStop(4));
  const auto both = ten && five;
  EXPECT_FALSE(both.shouldStop(7));
  EXPECT_TRUE(both.shouldStop(10));
  EXPECT_FALSE(TerminationCondition::never().shouldStop(1u << 30));
  EXPECT_TRUE((TerminationCondition::never() || ten).shouldStop(10));
}

TEST(TerminationCondition, RejectsBadLimits) {
  EXPECT_THROW(TerminationCondition::afterIterations(0), std::invalid_argument);
  EXPECT_THROW(TerminationCondition::afterSeconds(0.0), std::invalid_argument);
  EXPECT_THROW(TerminationCondition::afterSeconds(-1.0), std::invalid_argument);
  EXPECT_THROW(TerminationCondition::afterSeconds(std::nan("")), std::invalid_argument);
  EXPECT_THROW(TerminationCondition::afterSeconds(INFINITY), std::invalid_argument);
  EXPECT_THROW(TerminationCondition::fromFunction({}), std::invalid_argument);
}

TEST(TerminationCondition, WallClockLimitCombinesWithIterations) {
  // No timing is asserted: a one-hour limit has not fired, the iteration limit decides.
  const auto t =
      TerminationCondition::afterSeconds(3600.0) || TerminationCondition::afterIterations(3);
  EXPECT_FALSE(t.shouldStop(2));
  EXPECT_TRUE(t.shouldStop(3));
}

TEST(TerminationCondition, HugeWallClockLimitsSaturateInsteadOfOverflowing) {
  // 1e10 s is 1e19 ns, past the steady clock's 64-bit tick count: it used to wrap to a deadline
  // in the past and stop at once.
  for (const double s : {1e10, 1e12, 1e300, 1.7e308}) {
    EXPECT_FALSE(TerminationCondition::afterSeconds(s).shouldStop(0)) << s;
  }
  EXPECT_FALSE(TerminationCondition::afterSeconds(1e9).shouldStop(0));  // 31 years: representable
}

TEST(TerminationPoll, EvaluatesAtTheFirstUnitThenEveryStrideAndLatches) {
  int evaluations = 0;
  bool fire = false;
  const auto c = TerminationCondition::fromFunction([&](std::uint64_t) {
    ++evaluations;
    return fire;
  });
  std::uint64_t iterations = 7;
  TerminationPoll poll(c, &iterations, 4);
  EXPECT_FALSE(poll.stop());  // the first unit evaluates
  EXPECT_EQ(evaluations, 1);
  fire = true;
  for (int k = 0; k < 3; ++k) EXPECT_FALSE(poll.stop());  // units 2-4: not evaluated
  EXPECT_EQ(evaluations, 1);
  EXPECT_TRUE(poll.stop());  // unit 5, a stride after the first
  EXPECT_EQ(evaluations, 2);
  EXPECT_TRUE(poll.fired());
  fire = false;  // latched, and no further evaluations
  const int before = evaluations;
  EXPECT_TRUE(poll.stop());
  EXPECT_TRUE(poll.stopNow());
  EXPECT_EQ(evaluations, before);
}

TEST(TerminationPoll, PassesTheCallersIterationCount) {
  const auto c = TerminationCondition::afterIterations(5);
  std::uint64_t iterations = 4;
  TerminationPoll poll(c, &iterations, 1);
  EXPECT_FALSE(poll.stop());
  iterations = 5;
  EXPECT_TRUE(poll.stop());
  TerminationPoll zero(c);  // no counter: evaluated at 0
  EXPECT_FALSE(zero.stopNow());
}

// ---- Every planner honours a condition in every phase -------------------------------------

// Counts every query a planner makes (points, segments, clearances).
class CountedWorld final : public CollisionChecker {
 public:
  explicit CountedWorld(const CollisionChecker& inner) : inner_(inner) {}
  [[nodiscard]] Bounds bounds() const override { return inner_.bounds(); }
  [[nodiscard]] bool isFree(const Vec3& p) const override {
    ++calls;
    return inner_.isFree(p);
  }
  [[nodiscard]] bool isSegmentFree(const Vec3& a, const Vec3& b) const override {
    ++calls;
    return inner_.isSegmentFree(a, b);
  }
  [[nodiscard]] double clearance_m(const Vec3& p) const override {
    ++calls;
    return inner_.clearance_m(p);
  }
  mutable std::uint64_t calls = 0;

 private:
  const CollisionChecker& inner_;
};

struct Named {
  std::string name;
  std::function<std::unique_ptr<Planner>()> make;
  bool anytime = false;
};

std::vector<Named> planners() {
  std::vector<Named> out;
  auto rope = [](bool eps, bool shorten, bool slide) {
    RrtRopeOptions o;
    o.delta_m = 0.3;
    o.seed = 3;
    o.use_epsilon = eps;
    o.epsilon_m = 1.0;
    o.shorten = shorten;
    o.shortening.slide_corners = slide;
    o.shortening.shift_when_converged = slide;
    o.shortening.taut_corners = slide;
    return std::make_unique<RrtRope>(o);
  };
  out.push_back({"rrt-rope", [=] { return rope(false, true, false); }});
  out.push_back({"rrt-rope-slide-shift-taut", [=] { return rope(false, true, true); }});
  out.push_back({"rrt-rope-restarts-taut", [=] {
                   auto o = RrtRopeOptions{};
                   o.delta_m = 0.3;
                   o.seed = 3;
                   o.restarts = 3;
                   o.shortening.taut_corners = true;
                   return std::make_unique<RrtRope>(o);
                 }});
  out.push_back({"rrt-rope-restarts-informed", [=] {
                   auto o = RrtRopeOptions{};
                   o.delta_m = 0.3;
                   o.seed = 3;
                   o.restarts = 1;
                   o.informed_continuation = true;
                   o.continuation_patience = 200;  // so that the sweep crosses every phase
                   return std::make_unique<RrtRope>(o);
                 }});
  out.push_back(
      {"rrt-rope-paper",
       [] { return std::make_unique<RrtRope>(RrtRopeOptions::paper(0.3, 3), "rrt-rope-paper"); }});
  out.push_back({"rrt-rope-eps", [=] { return rope(true, true, false); }});
  out.push_back({"rrt-connect", [=] { return rope(false, false, false); }});
  out.push_back({"rrt", [] {
                   RrtOptions o;
                   o.seed = 3;
                   return std::make_unique<Rrt>(o);
                 }});
  for (const bool informed : {false, true}) {
    for (const bool eps : {true, false}) {
      out.push_back({std::string(informed ? "informed-" : "") + "rrt-star" + (eps ? "" : "-noeps"),
                     [=] {
                       RrtStarOptions o;
                       o.seed = 3;
                       o.informed = informed;
                       o.use_epsilon = eps;
                       return std::make_unique<RrtStar>(o);
                     },
                     true});
    }
  }
  out.push_back({"a-star", [] {
                   AStarOptions o;
                   o.resolution_m = 0.4;
                   return std::make_unique<AStar>(o);
                 }});
  for (const PathShortener sh : {PathShortener::kPartialShortcut, PathShortener::kNodePruning,
                                 PathShortener::kElasticStrips}) {
    out.push_back({toString(sh), [=] {
                     ShortenedRrtConnectOptions o;
                     o.shortener = sh;
                     o.delta_m = 0.3;
                     o.seed = 3;
                     return std::make_unique<ShortenedRrtConnect>(o);
                   }});
  }
  return out;
}

// A condition firing once the world has answered `limit` queries must stop every planner within
// a bounded number of further queries, whichever phase it lands in (search, branch checks, node
// insertion, every phase of the shortening, certification), and a path returned is certified.
TEST(TerminationCondition, EveryPlannerStopsWithinABoundOfFurtherChecksInEveryPhase) {
  // A poll evaluates every 64 units of work (a unit makes one to a few queries); the worst
  // overshoot measured over this sweep is 192 queries (elastic strips, whose units are a move
  // with two segment checks and six clearances); the bound leaves twice that.
  constexpr std::uint64_t kSlack = 400;
  const test::Scene s = test::pillar();
  for (const Named& p : planners()) {
    SCOPED_TRACE(p.name);
    // Anytime planners run to the condition: give the free run an iteration budget.
    const auto budget =
        p.anytime ? TerminationCondition::afterIterations(1500) : TerminationCondition::never();
    CountedWorld free_world(*s.world);
    const PlanResult free_run = p.make()->solve(free_world, s.start, s.goal, budget);
    ASSERT_EQ(free_run.status, PlannerStatus::kExact);
    const std::uint64_t total = free_world.calls;
    ASSERT_GT(total, 10u);
    std::uint64_t worst_overshoot = 0;
    std::uint64_t worst_grace_overshoot = 0;
    int exact = 0;
    int timeouts = 0;
    int stopped_shortening = 0;
    int certified_after_stop = 0;
    const std::uint64_t step = std::max<std::uint64_t>(1, total / 100);
    for (std::uint64_t limit = 1; limit <= total + step; limit += step) {
      CountedWorld world(*s.world);
      const auto at_limit = TerminationCondition::fromFunction(
          [&world, limit](std::uint64_t) { return world.calls >= limit; });
      const PlanResult r = p.make()->solve(world, s.start, s.goal, at_limit || budget);
      const std::uint64_t overshoot = world.calls > limit ? world.calls - limit : 0;
      // A path found in time may still be certified within the grace (certify.h): its units, at
      // most two queries each, come on top of the slack, and never more than the grace.
      const std::uint32_t grace = r.stats.certify_grace_units;
      EXPECT_LE(grace, kCertifyGraceUnits);
      EXPECT_LE(overshoot, kSlack + 2ULL * grace) << "limit " << limit << ", grace " << grace;
      if (grace == 0) {
        worst_overshoot = std::max(worst_overshoot, overshoot);
        EXPECT_FALSE(r.stats.certified_after_stop);
      } else {
        worst_grace_overshoot = std::max(worst_grace_overshoot, overshoot);
      }
      if (r.stats.certified_after_stop) {
        ASSERT_EQ(r.status, PlannerStatus::kExact);
        ++certified_after_stop;
      }
      if (r.status == PlannerStatus::kExact) {
        ++exact;
        ASSERT_GE(r.path.size(), 2u);
        EXPECT_EQ(r.path.front(), s.start);
        EXPECT_EQ(r.path.back(), s.goal);
        EXPECT_EQ(firstUncertifiedSegment(*s.world, r.path), -1) << "limit " << limit;
      } else {
        EXPECT_EQ(r.status, PlannerStatus::kTimeout) << "limit " << limit;
        EXPECT_TRUE(r.path.empty());
        ++timeouts;
      }
      if (r.stats.stopped_shortening) ++stopped_shortening;
    }
    // The sweep crossed the phases: it stopped some runs early and let the last ones finish.
    EXPECT_GT(timeouts, 0);
    EXPECT_GT(exact, 0);
    if (p.name.rfind("rrt-rope", 0) == 0) {
      EXPECT_GT(stopped_shortening, 0);
      // A deadline in the first shortening leaves the path shortened so far, certified.
      EXPECT_GT(certified_after_stop, 0);
    }
    std::printf(
        "%-32s free run %8llu queries, worst overshoot %4llu, %d exact (%d certified "
        "after the stop; with a grace, worst overshoot %5llu), %d timeout\n",
        p.name.c_str(), static_cast<unsigned long long>(total),
        static_cast<unsigned long long>(worst_overshoot), exact, certified_after_stop,
        static_cast<unsigned long long>(worst_grace_overshoot), timeouts);
  }
}

// The shortening alone, stopped at every point of its run: the path it returns is free and
// never longer than the one it was given.
TEST(TerminationCondition, ShortenPathStoppedAnywhereReturnsAFreeNoLongerPath) {
  const test::Scene s = test::wallWithHole();
  std::vector<Vec3> zigzag{s.start};
  for (int k = 1; k < 12; ++k) {
    const double x = -5.0 + 10.0 * k / 12.0;
    if (std::abs(x) < 0.6) continue;
    zigzag.emplace_back(x, k % 2 == 0 ? 3.0 : 2.5, k % 2 == 0 ? 0.5 : -0.5);
  }
  zigzag.push_back(s.goal);
  // Cross the wall through the hole only.
  std::vector<Vec3> path;
  for (const Vec3& p : zigzag) {
    if (!path.empty() && p.x() > 0.0 && path.back().x() < 0.0) {
      path.emplace_back(-0.5, 3.0, 0.0);
      path.emplace_back(0.5, 3.0, 0.0);
    }
    path.push_back(p);
  }
  ASSERT_EQ(firstUncertifiedSegment(*s.world, path), -1);
  ShortenOptions o;
  o.delta_m = 0.2;
  o.shift_when_converged = true;
  o.slide_corners = true;
  o.taut_corners = true;
  CountedWorld free_world(*s.world);
  const auto full = shortenPath(free_world, path, o, TerminationCondition::never());
  const std::uint64_t total = free_world.calls;
  int stopped = 0;
  for (std::uint64_t limit = 1; limit < total; limit += std::max<std::uint64_t>(1, total / 100)) {
    CountedWorld world(*s.world);
    ShortenStats stats;
    const auto out = shortenPath(
        world, path, o,
        TerminationCondition::fromFunction([&](std::uint64_t) { return world.calls >= limit; }),
        &stats);
    EXPECT_LE(world.calls, limit + 400) << limit;
    if (stats.stopped) ++stopped;
    EXPECT_EQ(out.front(), path.front());
    EXPECT_EQ(out.back(), path.back());
    EXPECT_LE(pathCost_m(out), pathCost_m(path) + 1e-9);
    for (std::size_t k = 0; k + 1 < out.size(); ++k) {
      ASSERT_TRUE(s.world->isSegmentFree(out[k], out[k + 1])) << limit << " segment " << k;
    }
  }
  EXPECT_GT(stopped, 50);
  EXPECT_LT(pathCost_m(full), pathCost_m(path));
}

// ---- Node caps -------------------------------------------------------------------------

TEST(NodeCaps, ATinyDeltaStopsTheSearchCleanlyInsteadOfAllocating) {
  const test::Scene s = test::pillar();
  for (const double delta : {1e-30, 1e-9}) {
    RrtRopeOptions o;
    o.delta_m = delta;
    RrtRope planner(o);
    const PlanResult r =
        planner.solve(*s.world, s.start, s.goal, TerminationCondition::afterIterations(1000));
    EXPECT_EQ(r.status, PlannerStatus::kTimeout) << delta;
    EXPECT_TRUE(r.stats.node_limit_reached) << delta;
    EXPECT_LE(r.stats.nodes_a, o.max_tree_nodes);
    EXPECT_LE(r.stats.nodes_b, o.max_tree_nodes);
  }
  // A cap that fits a few branches only.
  RrtRopeOptions o;
  o.delta_m = 1e-3;
  o.max_tree_nodes = 5000;
  RrtRope planner(o);
  const PlanResult r =
      planner.solve(*s.world, s.start, s.goal, TerminationCondition::afterIterations(100000));
  EXPECT_EQ(r.status, PlannerStatus::kTimeout);
  EXPECT_TRUE(r.stats.node_limit_reached);
  EXPECT_LE(r.stats.nodes_a, 5000u);
  EXPECT_LE(r.stats.nodes_b, 5000u);
}

TEST(NodeCaps, TheShorteningStopsAtItsCapWithACertifiedPath) {
  const test::Scene s = test::pillar();
  RrtRopeOptions o;
  o.delta_m = 0.01;
  o.shortening.max_new_nodes = 50;  // less than one shortcut across the scene
  RrtRope planner(o);
  const PlanResult r =
      planner.solve(*s.world, s.start, s.goal, TerminationCondition::afterIterations(20000));
  ASSERT_EQ(r.status, PlannerStatus::kExact);
  EXPECT_TRUE(r.stats.node_limit_reached);
  EXPECT_LE(r.stats.nodes_a + r.stats.nodes_b,
            r.stats.nodes_a_found + r.stats.nodes_b_found + 50 + r.stats.shortcuts);
  EXPECT_EQ(firstUncertifiedSegment(*s.world, r.path), -1);
}

TEST(NodeCaps, OptionsRejectCapsOutOfRange) {
  EXPECT_THROW((RrtConnectOptions{0.5, false, 0.5, 1}.validate()), std::invalid_argument);
  EXPECT_THROW((RrtConnectOptions{0.5, false, 0.5, 1ull << 40}.validate()), std::invalid_argument);
  ShortenOptions so;
  so.max_new_nodes = 0;
  EXPECT_THROW(so.validate(), std::invalid_argument);
  ElasticStripsOptions eo;
  eo.max_waypoints = 1;
  EXPECT_THROW(eo.validate(), std::invalid_argument);
  Tree tree(TreeId::kA, Vec3::Zero());
  EXPECT_THROW(tree.addBranch(0, Vec3(100, 0, 0), 1e-300), std::length_error);
}

}  // namespace
}  // namespace rope::planner
