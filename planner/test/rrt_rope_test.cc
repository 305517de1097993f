#include "rope/planner/rrt_rope.h"

#include "rope/planner/certify.h"
#include "test_worlds.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace rope::planner {
namespace {

PlanResult plan(const test::Scene& s, double delta_m, std::uint64_t seed,
                std::uint64_t iterations = 20000) {
  RrtRopeOptions o;
  o.delta_m = delta_m;
  o.seed = seed;
  RrtRope planner(o);
  return planner.solve(*s.world, s.start, s.goal,
                       TerminationCondition::afterIterations(iterations));
}

TEST(RrtRope, EmptyBoxGivesTheStraightLine) {
  const test::Scene s = test::emptyBox();
  const PlanResult r = plan(s, 0.6, 1);
  ASSERT_EQ(r.status, PlannerStatus::kExact);
  EXPECT_NEAR(r.stats.cost_m, s.optimum_m, 1e-9);
  EXPECT_EQ(r.path.front(), s.start);
  EXPECT_EQ(r.path.back(), s.goal);
  // m_rope (eq. 4): the straight line carries a node every delta at most.
  EXPECT_EQ(r.stats.waypoints, r.path.size());
  EXPECT_GE(r.path.size(), static_cast<std::size_t>(std::ceil(s.optimum_m / 0.6)) + 1);
}

TEST(RrtRope, WithinOnePercentOfTheAnalyticOptimumAtDeltaOneTenth) {
  struct Case {
    const char* name;
    test::Scene (*make)();
  };
  for (const Case c : {Case{"wall-with-hole", test::wallWithHole},
                       Case{"l-corridor", test::lCorridor}, Case{"pillar", test::pillar}}) {
    const test::Scene s = c.make();
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const PlanResult r = plan(s, 0.1, seed);
      ASSERT_EQ(r.status, PlannerStatus::kExact) << c.name;
      EXPECT_LE(r.stats.cost_m, s.optimum_m * 1.01) << c.name << " seed " << seed;
      EXPECT_GE(r.stats.cost_m, s.optimum_m - 1e-9) << c.name;
      EXPECT_LE(r.stats.cost_m, r.stats.cost_found_m) << c.name;
      EXPECT_EQ(firstUncertifiedSegment(*s.world, r.path), -1) << c.name;
      EXPECT_EQ(r.stats.waypoints, r.path.size());
      EXPECT_GE(r.stats.nodes_a, r.stats.nodes_a_found);
    }
  }
}

TEST(RrtRope, SameSeedSamePathBitForBit) {
  const test::Scene s = test::pillar();
  const PlanResult a = plan(s, 0.3, 11);
  const PlanResult b = plan(s, 0.3, 11);
  ASSERT_EQ(a.status, PlannerStatus::kExact);
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(a.path[i][k], b.path[i][k]);
  }
  EXPECT_EQ(a.stats.segment_checks, b.stats.segment_checks);
  // The same planner object solving twice also repeats itself.
  RrtRopeOptions o;
  o.delta_m = 0.3;
  o.seed = 11;
  RrtRope planner(o);
  const auto t = TerminationCondition::afterIterations(20000);
  const PlanResult c = planner.solve(*s.world, s.start, s.goal, t);
  const PlanResult d = planner.solve(*s.world, s.start, s.goal, t);
  EXPECT_EQ(c.path, a.path);
  EXPECT_EQ(d.path, a.path);
  // Another seed gives another search.
  EXPECT_NE(plan(s, 0.3, 12).stats.cost_found_m, a.stats.cost_found_m);
}

TEST(RrtRope, InvalidStartAndGoal) {
  const test::Scene s = test::pillar();
  RrtRope planner(RrtRopeOptions{});
  const auto t = TerminationCondition::afterIterations(100);
  const double nan = std::nan("");
  EXPECT_EQ(planner.solve(*s.world, Vec3(nan, 0, 1), s.goal, t).status,
            PlannerStatus::kInvalidStart);
  EXPECT_EQ(planner.solve(*s.world, Vec3(-50, 0, 1), s.goal, t).status,
            PlannerStatus::kInvalidStart);
  EXPECT_EQ(planner.solve(*s.world, Vec3(0, 0, 1.5), s.goal, t).status,
            PlannerStatus::kInvalidStart);
  EXPECT_EQ(planner.solve(*s.world, s.start, Vec3(0, nan, 1), t).status,
            PlannerStatus::kInvalidGoal);
  EXPECT_EQ(planner.solve(*s.world, s.start, Vec3(5, 0, 30), t).status,
            PlannerStatus::kInvalidGoal);
  const PlanResult r = planner.solve(*s.world, s.start, Vec3(0.2, 0.2, 1), t);
  EXPECT_EQ(r.status, PlannerStatus::kInvalidGoal);
  EXPECT_TRUE(r.path.empty());
}

TEST(RrtRope, BadDeltaThrows) {
  RrtRopeOptions o;
  o.delta_m = 0.0;
  EXPECT_THROW(RrtRope{o}, std::invalid_argument);
  o.delta_m = -0.6;
  EXPECT_THROW(RrtRope{o}, std::invalid_argument);
  o.delta_m = std::nan("");
  EXPECT_THROW(RrtRope{o}, std::invalid_argument);
}

TEST(RrtRope, SealedWallTimesOutWithoutHanging) {
  const test::Scene s = test::sealedWall();
  const PlanResult r = plan(s, 0.6, 1, 5000);
  EXPECT_EQ(r.status, PlannerStatus::kTimeout);
  EXPECT_TRUE(r.path.empty());
  EXPECT_EQ(r.stats.iterations, 5000u);
}

TEST(RrtRope, EpsilonBaselineAndUnshortenedModes) {
  const test::Scene s = test::lCorridor();
  RrtRopeOptions o;
  o.use_epsilon = true;
  o.epsilon_m = 0.5;
  o.seed = 2;
  RrtRope eps(o, "rrt-rope-eps");
  const PlanResult r =
      eps.solve(*s.world, s.start, s.goal, TerminationCondition::afterIterations(50000));
  ASSERT_EQ(r.status, PlannerStatus::kExact);
  EXPECT_LE(r.stats.cost_m, s.optimum_m * 1.02);
  o.shorten = false;
  o.use_epsilon = false;
  RrtRope raw(o, "rrt-connect-noeps");
  const PlanResult q =
      raw.solve(*s.world, s.start, s.goal, TerminationCondition::afterIterations(50000));
  ASSERT_EQ(q.status, PlannerStatus::kExact);
  EXPECT_DOUBLE_EQ(q.stats.cost_m, q.stats.cost_found_m);
  EXPECT_EQ(eps.name(), "rrt-rope-eps");
}

// Taut within a corridor, on the analytic worlds with straight edges and an exact optimum: with the
// taut-corner step, every one of 20 seeds is within 0.5% of the optimum at delta 0.6 and within
// 0.2% at delta 0.1 (the bar), never below it, never longer than without the step, and certified
// segment by segment. The sphere stays where it was (no seed longer than without the step, within
// 0.1%).
struct TautCase {
  const char* name;
  test::Scene (*make)();
};

PlanResult planTaut(const test::Scene& s, double delta_m, std::uint64_t seed, bool taut) {
  RrtRopeOptions o;
  o.delta_m = delta_m;
  o.seed = seed;
  o.shortening.taut_corners = taut;
  RrtRope planner(o);
  return planner.solve(*s.world, s.start, s.goal, TerminationCondition::afterIterations(20000));
}

void expectTautBar(const TautCase& c, double delta_m, double bar) {
  const test::Scene s = c.make();
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const PlanResult off = planTaut(s, delta_m, seed, false);
    const PlanResult on = planTaut(s, delta_m, seed, true);
    ASSERT_EQ(on.status, PlannerStatus::kExact) << c.name << " seed " << seed;
    ASSERT_EQ(off.status, PlannerStatus::kExact) << c.name << " seed " << seed;
    const double excess = on.stats.cost_m / s.optimum_m - 1.0;
    EXPECT_GE(excess, -1e-9) << c.name << " seed " << seed;  // never below the optimum
    EXPECT_LE(excess, bar) << c.name << " delta " << delta_m << " seed " << seed;
    EXPECT_LE(on.stats.cost_m, off.stats.cost_m + 1e-9) << c.name << " seed " << seed;
    EXPECT_EQ(firstUncertifiedSegment(*s.world, on.path), -1) << c.name << " seed " << seed;
    EXPECT_EQ(on.path.front(), s.start);
    EXPECT_EQ(on.path.back(), s.goal);
  }
}

constexpr TautCase kStraightEdgeWorlds[] = {{"side-gap-wall", test::sideGapWall},
                                            {"over-under", test::overUnderWalls},
                                            {"slot", test::slotWall},
                                            {"l-tilted", test::lCorridorTilted},
                                            {"z-corridor", test::zCorridor},
                                            {"wall-with-hole", test::wallWithHole},
                                            {"l-corridor", test::lCorridor},
                                            {"pillar", test::pillar}};

TEST(RrtRope, TautCornersWithinHalfAPercentOfTheOptimumOnEverySeedAtDelta06) {
  for (const TautCase& c : kStraightEdgeWorlds) expectTautBar(c, 0.6, 0.005);
}

TEST(RrtRope, TautCornersWithinAFifthOfAPercentOfTheOptimumOnEverySeedAtDelta01) {
  for (const TautCase& c : kStraightEdgeWorlds) expectTautBar(c, 0.1, 0.002);
}

// The default planner rrt-rope (RrtRopeOptions::standard, taut and escaping when it can pay) on
// the straight-edge worlds at delta 0.6, every one of 20 seeds: within `bar` of the exact optimum
// (never below it), certified, and its anytime curve going only down to the path's cost. Returns
// the worst excess.
double expectDefaultBar(const RrtRopeOptions& preset, double bar) {
  double worst = 0.0;
  for (const TautCase& c : kStraightEdgeWorlds) {
    const test::Scene s = c.make();
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      RrtRopeOptions o = preset;
      o.seed = seed;
      RrtRope planner(o);
      const PlanResult r =
          planner.solve(*s.world, s.start, s.goal, TerminationCondition::afterIterations(200000));
      EXPECT_EQ(r.status, PlannerStatus::kExact) << c.name << " seed " << seed;
      if (r.status != PlannerStatus::kExact) continue;
      const double excess = r.stats.cost_m / s.optimum_m - 1.0;
      worst = std::max(worst, excess);
      EXPECT_GE(excess, -1e-9) << c.name << " seed " << seed;
      EXPECT_LE(excess, bar) << c.name << " seed " << seed;
      EXPECT_EQ(firstUncertifiedSegment(*s.world, r.path), -1) << c.name << " seed " << seed;
      EXPECT_FALSE(r.stats.cost_over_time.empty()) << c.name << " seed " << seed;
      for (std::size_t k = 1; k < r.stats.cost_over_time.size(); ++k) {
        EXPECT_LT(r.stats.cost_over_time[k].cost_m, r.stats.cost_over_time[k - 1].cost_m);
      }
      if (!r.stats.cost_over_time.empty()) {
        EXPECT_DOUBLE_EQ(r.stats.cost_over_time.back().cost_m, r.stats.cost_m);
      }
    }
  }
  return worst;
}

// The default's taut corners touch the inflated obstacles (taut_clearance_m 1e-4), as the
// optimum of these worlds touches the edges: every seed within 0.5%. With corners kept 0.1 m
// off (rrt-rope-escape's setting) the same steps cost up to about 1.6%.
TEST(RrtRope, TheDefaultIsNearTheOptimumOnEverySeedAtDelta06) {
  const double worst = expectDefaultBar(RrtRopeOptions::standard(0.6), 0.005);
  std::printf("default: worst seed %.3f%% above the optimum\n", 100.0 * worst);
  RrtRopeOptions off = RrtRopeOptions::standard(0.6);
  off.shortening.taut_clearance_m = 0.1;
  const double worst_off = expectDefaultBar(off, 0.02);
  std::printf("corners 0.1 m off: worst seed %.3f%% above the optimum\n", 100.0 * worst_off);
}

TEST(RrtRope, TautCornersLeaveTheSphereWhereItWas) {
  for (const double delta : {0.6, 0.1}) expectTautBar({"sphere", test::sphere}, delta, 0.001);
}

TEST(RrtRope, TautCornersAreDeterministic) {
  const test::Scene s = test::overUnderWalls();
  for (const std::uint64_t seed : {4u, 19u}) {
    const PlanResult a = planTaut(s, 0.6, seed, true);
    const PlanResult b = planTaut(s, 0.6, seed, true);
    ASSERT_EQ(a.status, PlannerStatus::kExact);
    EXPECT_EQ(a.path, b.path);
    EXPECT_EQ(a.stats.segment_checks, b.stats.segment_checks);
  }
}

// Solves the two-hole wall at delta 0.6 with the plain planner and with `escape` (the same
// options with one way out of the local minimum turned on), seeds 1-20. Checks that every path
// of the escape is certified, runs start to goal and is no longer than the plain one, calls
// `more` on each pair, and counts the plain seeds 3% or more above the optimum and the escape's
// seeds above `far_factor` times it.
struct EscapeCounts {
  int far_plain = 0;
  int far_escape = 0;
};
template <class Escape, class More>
EscapeCounts solveTwoHoleWall(const Escape& escape, double far_factor, const More& more) {
  const test::Scene s = test::twoHoleWall();
  EscapeCounts counts;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    RrtRopeOptions o;
    o.delta_m = 0.6;
    o.seed = seed;
    RrtRope plain(o);
    escape(o);
    RrtRope escaping(o);
    const auto t = TerminationCondition::afterIterations(200000);
    const PlanResult a = plain.solve(*s.world, s.start, s.goal, t);
    const PlanResult b = escaping.solve(*s.world, s.start, s.goal, t);
    EXPECT_EQ(a.status, PlannerStatus::kExact) << "seed " << seed;
    EXPECT_EQ(b.status, PlannerStatus::kExact) << "seed " << seed;
    if (a.status != PlannerStatus::kExact || b.status != PlannerStatus::kExact) continue;
    EXPECT_LE(b.stats.cost_m, a.stats.cost_m + 1e-9) << "seed " << seed;
    EXPECT_GE(b.stats.cost_m, s.optimum_m - 1e-9) << "seed " << seed;
    EXPECT_EQ(firstUncertifiedSegment(*s.world, b.path), -1) << "seed " << seed;
    EXPECT_EQ(b.path.front(), s.start);
    EXPECT_EQ(b.path.back(), s.goal);
    EXPECT_EQ(b.stats.waypoints, b.path.size());
    EXPECT_GE(b.stats.iterations, a.stats.iterations);
    more(o, a, b);
    counts.far_plain += a.stats.cost_m > 1.03 * s.optimum_m ? 1 : 0;
    counts.far_escape += b.stats.cost_m > far_factor * s.optimum_m ? 1 : 0;
    std::printf("seed %2llu: plain %.4f, escaping %.4f (optimum %.4f)\n",
                static_cast<unsigned long long>(seed), a.stats.cost_m, b.stats.cost_m, s.optimum_m);
  }
  return counts;
}

// Escape from local minima, the cheaper alternative: restarts. On the wall with a small hole by the
// straight line and a large one farther off, most first paths take the large one and the rope
// cannot leave it (16 of 20 seeds 3% or more above the optimum); with 7 restarts (8 searches, the
// shortest kept) 3 of 20 are, and no seed is longer than without.
TEST(RrtRope, RestartsEscapeTheLongerCorridor) {
  const EscapeCounts n =
      solveTwoHoleWall([](RrtRopeOptions& o) { o.restarts = 7; }, 1.03,
                       [](const RrtRopeOptions&, const PlanResult&, const PlanResult&) {});
  EXPECT_GE(n.far_plain, 12);  // the world has the local minimum it is meant to have
  EXPECT_LE(n.far_escape, 4);
}

TEST(RrtRope, RestartsAreDeterministicAndTautTheKeptPath) {
  const test::Scene s = test::twoHoleWall();
  RrtRopeOptions o;
  o.delta_m = 0.6;
  o.seed = 5;
  o.restarts = 3;
  RrtRope a(o);
  RrtRope b(o);
  const auto t = TerminationCondition::afterIterations(200000);
  const PlanResult ra = a.solve(*s.world, s.start, s.goal, t);
  const PlanResult rb = b.solve(*s.world, s.start, s.goal, t);
  ASSERT_EQ(ra.status, PlannerStatus::kExact);
  EXPECT_EQ(ra.path, rb.path);
  EXPECT_EQ(ra.stats.segment_checks, rb.stats.segment_checks);
  ASSERT_NE(a.lastForest(), nullptr);
  o.shortening.taut_corners = true;
  RrtRope taut(o);
  const PlanResult rt = taut.solve(*s.world, s.start, s.goal, t);
  ASSERT_EQ(rt.status, PlannerStatus::kExact);
  EXPECT_LE(rt.stats.cost_m, ra.stats.cost_m + 1e-9);
  EXPECT_EQ(firstUncertifiedSegment(*s.world, rt.path), -1);
  // The best cost over time: one point per improvement, falling, ending at the returned cost.
  for (const PlanResult* r : {&ra, &rt}) {
    ASSERT_FALSE(r->stats.cost_over_time.empty());
    for (std::size_t k = 1; k < r->stats.cost_over_time.size(); ++k) {
      EXPECT_LT(r->stats.cost_over_time[k].cost_m, r->stats.cost_over_time[k - 1].cost_m);
      EXPECT_GE(r->stats.cost_over_time[k].t_s, r->stats.cost_over_time[k - 1].t_s);
    }
    EXPECT_DOUBLE_EQ(r->stats.cost_over_time.back().cost_m, r->stats.cost_m);
  }
}

// The paper's own way out of a local minimum (Sec. VI): Informed RRT* continued from the rope's
// trees, each better joined path rope-shortened. From the same first search as the plain
// planner, no seed gets longer, and every seed ends in the small hole within 1% of the optimum
// (with 7 restarts, 3 of 20 stay 3% or more above it: RestartsEscapeTheLongerCorridor).
TEST(RrtRope, InformedContinuationEscapesTheLongerCorridor) {
  const EscapeCounts n = solveTwoHoleWall(
      [](RrtRopeOptions& o) { o.informed_continuation = true; }, 1.01,
      [](const RrtRopeOptions& o, const PlanResult& plain, const PlanResult& b) {
        EXPECT_DOUBLE_EQ(b.stats.cost_m, pathCost_m(b.path));
        // It ran until patience ran out: at least that many iterations after the search.
        EXPECT_GE(b.stats.iterations, plain.stats.iterations + o.continuation_patience);
        ASSERT_FALSE(b.stats.cost_over_time.empty());
        EXPECT_DOUBLE_EQ(b.stats.cost_over_time.front().cost_m, plain.stats.cost_m);
        EXPECT_DOUBLE_EQ(b.stats.cost_over_time.back().cost_m, b.stats.cost_m);
      });
  EXPECT_GE(n.far_plain, 12);
  EXPECT_EQ(n.far_escape, 0);  // every seed within 1% of the optimum (measured: 0.56% worst)
}

TEST(RrtRope, InformedContinuationIsDeterministicAndStopsAtTheCondition) {
  const test::Scene s = test::twoHoleWall();
  RrtRopeOptions o;
  o.delta_m = 0.6;
  o.seed = 3;
  o.informed_continuation = true;
  RrtRope a(o), b(o);
  const auto t = TerminationCondition::afterIterations(200000);
  const PlanResult ra = a.solve(*s.world, s.start, s.goal, t);
  const PlanResult rb = b.solve(*s.world, s.start, s.goal, t);
  ASSERT_EQ(ra.status, PlannerStatus::kExact);
  EXPECT_EQ(ra.path, rb.path);
  EXPECT_EQ(ra.stats.segment_checks, rb.stats.segment_checks);
  EXPECT_EQ(ra.stats.iterations, rb.stats.iterations);
  // An iteration limit a little past the search's ends the continuation there, with the rope's
  // certified path or a better one.
  o.informed_continuation = false;
  const PlanResult first = RrtRope(o).solve(*s.world, s.start, s.goal, t);
  o.informed_continuation = true;
  const std::uint64_t limit = first.stats.iterations + 50;
  const PlanResult cut =
      RrtRope(o).solve(*s.world, s.start, s.goal, TerminationCondition::afterIterations(limit));
  ASSERT_EQ(cut.status, PlannerStatus::kExact);
  EXPECT_LE(cut.stats.iterations, limit);
  EXPECT_LE(cut.stats.cost_m, first.stats.cost_m + 1e-9);
  EXPECT_EQ(firstUncertifiedSegment(*s.world, cut.path), -1);
  // With restarts too, and bad options refused.
  o.restarts = 2;
  const PlanResult both = RrtRope(o).solve(*s.world, s.start, s.goal, t);
  ASSERT_EQ(both.status, PlannerStatus::kExact);
  EXPECT_EQ(firstUncertifiedSegment(*s.world, both.path), -1);
  o.continuation_patience = 0;
  EXPECT_THROW(RrtRope{o}, std::invalid_argument);
  o.continuation_patience = 10;
  o.continuation_min_gain = 1.0;
  EXPECT_THROW(RrtRope{o}, std::invalid_argument);
}

// The termination condition bounds the restarts together (the iteration count runs on): a limit
// that the first search meets but not the 50 more returns the first one's certified path.
TEST(RrtRope, RestartsStopAtTheConditionWithTheBestCertifiedPath) {
  const test::Scene s = test::twoHoleWall();
  RrtRopeOptions o;
  o.delta_m = 0.6;
  o.seed = 2;
  RrtRope plain(o);
  const PlanResult first =
      plain.solve(*s.world, s.start, s.goal, TerminationCondition::afterIterations(200000));
  ASSERT_EQ(first.status, PlannerStatus::kExact);
  o.restarts = 50;
  RrtRope restarts(o);
  const std::uint64_t limit = first.stats.iterations + 3;
  const PlanResult r =
      restarts.solve(*s.world, s.start, s.goal, TerminationCondition::afterIterations(limit));
  ASSERT_EQ(r.status, PlannerStatus::kExact);
  EXPECT_LE(r.stats.iterations, limit);
  EXPECT_LE(r.stats.cost_m, first.stats.cost_m + 1e-9);
  EXPECT_EQ(firstUncertifiedSegment(*s.world, r.path), -1);
  // A limit below the first search's need gives no path, as without restarts.
  const PlanResult none =
      restarts.solve(*s.world, s.start, s.goal, TerminationCondition::afterIterations(1));
  EXPECT_EQ(none.status, PlannerStatus::kTimeout);
  EXPECT_TRUE(none.path.empty());
}

// In a large open cavern the rope pulls taut onto the segment from start to goal, cut every delta
// into collinear pieces whose lengths can sum to less than |goal - start| by rounding. The
// informed continuation then bounded every node of the start tree, its root included, by a cost
// below the segment's length, and sampled an empty RRT* tree (a user's cave-shaft OctoMap at
// deltas 0.5-0.55: SIGSEGV in continueInformed). The same endpoints and deltas in an analytic
// cave: both variants with the continuation return the straight rope, certified.
TEST(RrtRope, ContinuationAfterAStraightRopeInAnOpenCavern) {
  const test::Scene s = test::caveShaft();
  const double c_min = (s.goal - s.start).norm();
  const auto t = TerminationCondition::afterIterations(20000);
  int rounded_below = 0;
  for (const double delta : {0.5, 0.52, 0.55}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      RrtRopeOptions o;
      o.delta_m = delta;
      o.seed = seed;
      const PlanResult plain = RrtRope(o).solve(*s.world, s.start, s.goal, t);
      ASSERT_EQ(plain.status, PlannerStatus::kExact) << delta << " seed " << seed;
      EXPECT_NEAR(plain.stats.cost_m, c_min, 1e-9);
      if (plain.stats.cost_m < c_min) ++rounded_below;
      RrtRopeOptions informed = o;
      informed.informed_continuation = true;
      RrtRopeOptions no_gain = informed;  // keeps any shorter path: the bound is the rope itself
      no_gain.continuation_min_gain = 0.0;
      RrtRopeOptions escape = informed;  // rrt-rope-escape
      escape.restarts = 3;
      escape.shortening.taut_corners = true;
      escape.shortening.taut_clearance_m = 0.1;
      for (const RrtRopeOptions& v : {informed, no_gain, escape}) {
        const PlanResult r = RrtRope(v).solve(*s.world, s.start, s.goal, t);
        ASSERT_EQ(r.status, PlannerStatus::kExact) << delta << " seed " << seed;
        ASSERT_GE(r.path.size(), 2U);
        EXPECT_EQ(r.path.front(), s.start);
        EXPECT_EQ(r.path.back(), s.goal);
        EXPECT_EQ(firstUncertifiedSegment(*s.world, r.path), -1);
        EXPECT_NEAR(r.stats.cost_m, c_min, 1e-9) << delta << " seed " << seed;
        EXPECT_DOUBLE_EQ(r.stats.cost_m, pathCost_m(r.path));
      }
    }
  }
  // The geometry reproduces the rounding (measured: all 9 ropes).
  EXPECT_GT(rounded_below, 0);
}

}  // namespace
}  // namespace rope::planner
