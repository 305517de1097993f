#include "rope/planner/rrt_rope_auto.h"

#include "rope/planner/certify.h"
#include "test_worlds.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace rope::planner {
namespace {

// Far more iterations than any candidate needs on these worlds: no limit fires.
constexpr std::uint64_t kIterations = 1'000'000;
// What the search picks on the two-hole wall with seed 1 (ChosenDeltaOnPinnedWorlds): every
// candidate's search takes the larger hole there, and the ropes end between 10.8126 m (1.5 m)
// and 10.8273 m (0.3 m), the optimum through the small hole being 10.202 m.
constexpr double kPinnedTwoHoleDelta = 1.5;

PlanResult plainRope(const test::Scene& s, double delta_m, std::uint64_t seed) {
  RrtRopeOptions o;
  o.delta_m = delta_m;
  o.epsilon_m = delta_m;
  o.seed = seed;
  RrtRope planner(o);
  return planner.solve(*s.world, s.start, s.goal,
                       TerminationCondition::afterIterations(kIterations));
}

RrtRopeAutoOptions autoOptions(std::uint64_t seed) {
  RrtRopeAutoOptions o;
  o.rope.seed = seed;
  return o;
}

struct Case {
  const char* name;
  test::Scene (*make)();
};

const std::vector<Case>& cases() {
  static const std::vector<Case> c = {{"wall-with-hole", test::wallWithHole},
                                      {"l-corridor", test::lCorridor},
                                      {"pillar", test::pillar},
                                      {"two-hole-wall", test::twoHoleWall},
                                      {"z-corridor", test::zCorridor},
                                      {"sphere", test::sphere}};
  return c;
}

// The chosen candidate is the shortest of the plain RRT-Rope runs at the candidate deltas with
// the same seed, and its path is theirs bit for bit, certified.
TEST(RrtRopeAuto, KeepsTheShortestCandidateOfTheSameSeed) {
  for (const Case& c : cases()) {
    const test::Scene s = c.make();
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      RrtRopeAuto planner(autoOptions(seed));
      const PlanResult r = planner.solve(*s.world, s.start, s.goal,
                                         TerminationCondition::afterIterations(kIterations));
      ASSERT_EQ(r.status, PlannerStatus::kExact) << c.name << " seed " << seed;
      const DeltaSelection& sel = planner.lastSelection();
      const std::vector<double> deltas = RrtRopeAutoOptions{}.candidates_m;
      ASSERT_EQ(sel.candidates.size(), deltas.size());
      double best = std::numeric_limits<double>::infinity();
      std::size_t best_i = 0;
      std::vector<Vec3> best_path;
      std::uint64_t iterations = 0;
      for (std::size_t i = 0; i < deltas.size(); ++i) {
        const PlanResult plain = plainRope(s, deltas[i], seed);
        ASSERT_EQ(plain.status, PlannerStatus::kExact) << c.name;
        iterations += plain.stats.iterations;
        const DeltaCandidate& k = sel.candidates[i];
        EXPECT_TRUE(k.ran);
        EXPECT_EQ(k.delta_m, deltas[i]);
        EXPECT_EQ(k.status, PlannerStatus::kExact);
        EXPECT_EQ(k.cost_m, plain.stats.cost_m) << c.name << " delta " << deltas[i];
        EXPECT_NEAR(k.g_s, k.cost_m / 2.0 + k.time_s, 1e-12);
        if (plain.stats.cost_m < best - RrtRopeAuto::kTie_m) {
          best = plain.stats.cost_m;
          best_i = i;
          best_path = plain.path;
        }
      }
      EXPECT_EQ(sel.chosen, static_cast<int>(best_i)) << c.name << " seed " << seed;
      EXPECT_EQ(sel.chosen_delta_m, deltas[best_i]);
      EXPECT_EQ(r.path, best_path) << c.name;
      EXPECT_EQ(r.stats.cost_m, best);
      EXPECT_EQ(firstUncertifiedSegment(*s.world, r.path), -1) << c.name;
      EXPECT_GE(r.stats.cost_m, s.optimum_m - 1e-9) << c.name;
      EXPECT_EQ(r.path.front(), s.start);
      EXPECT_EQ(r.path.back(), s.goal);
      // The work of every candidate is counted, and the query's g uses the whole time.
      EXPECT_EQ(r.stats.iterations, iterations);
      EXPECT_NEAR(sel.g_s, r.stats.cost_m / 2.0 + sel.total_s, 1e-12);
      double sum_s = 0.0;
      for (const DeltaCandidate& k : sel.candidates) sum_s += k.time_s;
      EXPECT_GE(sel.total_s, sum_s);
      ASSERT_NE(planner.lastChosen(), nullptr);
      EXPECT_NE(planner.lastChosen()->lastForest(), nullptr);
    }
  }
}

// What the search picks on two worlds, pinned (a change here is a change of behaviour): on the
// empty box every delta gives the straight line and the tie goes to the first candidate; on the
// two-hole wall the finest delta is not the shortest (kPinnedTwoHoleDelta).
TEST(RrtRopeAuto, ChosenDeltaOnPinnedWorlds) {
  {
    const test::Scene s = test::emptyBox();
    RrtRopeAuto planner(autoOptions(1));
    const PlanResult r = planner.solve(*s.world, s.start, s.goal,
                                       TerminationCondition::afterIterations(kIterations));
    ASSERT_EQ(r.status, PlannerStatus::kExact);
    EXPECT_NEAR(r.stats.cost_m, s.optimum_m, 1e-9);
    EXPECT_EQ(planner.lastSelection().chosen_delta_m, 0.6);
  }
  {
    const test::Scene s = test::twoHoleWall();
    RrtRopeAuto planner(autoOptions(1));
    const PlanResult r = planner.solve(*s.world, s.start, s.goal,
                                       TerminationCondition::afterIterations(kIterations));
    ASSERT_EQ(r.status, PlannerStatus::kExact);
    EXPECT_EQ(planner.lastSelection().chosen_delta_m, kPinnedTwoHoleDelta);
  }
}

TEST(RrtRopeAuto, SameSeedSameChoiceAndPath) {
  const test::Scene s = test::twoHoleWall();
  RrtRopeAuto a(autoOptions(7));
  RrtRopeAuto b(autoOptions(7));
  const auto t = TerminationCondition::afterIterations(kIterations);
  const PlanResult ra = a.solve(*s.world, s.start, s.goal, t);
  const PlanResult rb = b.solve(*s.world, s.start, s.goal, t);
  const PlanResult ra2 = a.solve(*s.world, s.start, s.goal, t);
  ASSERT_EQ(ra.status, PlannerStatus::kExact);
  EXPECT_EQ(ra.path, rb.path);
  EXPECT_EQ(ra.path, ra2.path);
  EXPECT_EQ(a.lastSelection().chosen, b.lastSelection().chosen);
}

// The termination condition bounds the whole query: with an iteration limit just past the
// first candidate's search, that candidate's path stands and the later ones are cut short or
// not run at all.
TEST(RrtRopeAuto, TheLimitSpansEveryCandidate) {
  const test::Scene s = test::pillar();
  const PlanResult first = plainRope(s, 0.6, 1);
  ASSERT_EQ(first.status, PlannerStatus::kExact);
  RrtRopeAuto planner(autoOptions(1));
  const PlanResult r = planner.solve(
      *s.world, s.start, s.goal, TerminationCondition::afterIterations(first.stats.iterations + 1));
  ASSERT_EQ(r.status, PlannerStatus::kExact);
  const DeltaSelection& sel = planner.lastSelection();
  EXPECT_EQ(sel.chosen, 0);
  EXPECT_EQ(r.path, first.path);
  EXPECT_LE(r.stats.iterations, first.stats.iterations + 1);
  ASSERT_EQ(sel.candidates.size(), 5u);
  EXPECT_TRUE(sel.candidates[0].ran);
  int not_run = 0;
  for (std::size_t i = 1; i < sel.candidates.size(); ++i) {
    EXPECT_NE(sel.candidates[i].status, PlannerStatus::kExact) << i;
    not_run += sel.candidates[i].ran ? 0 : 1;
  }
  EXPECT_GE(not_run, 3);
}

TEST(RrtRopeAuto, NoPathAndInvalidEndpoints) {
  const test::Scene sealed = test::sealedWall();
  RrtRopeAuto planner(autoOptions(1));
  const PlanResult r = planner.solve(*sealed.world, sealed.start, sealed.goal,
                                     TerminationCondition::afterIterations(3000));
  EXPECT_EQ(r.status, PlannerStatus::kTimeout);
  EXPECT_TRUE(r.path.empty());
  EXPECT_EQ(planner.lastSelection().chosen, -1);
  EXPECT_EQ(planner.lastChosen(), nullptr);
  EXPECT_TRUE(std::isinf(planner.lastSelection().g_s));

  const test::Scene s = test::pillar();
  const auto t = TerminationCondition::afterIterations(1000);
  EXPECT_EQ(planner.solve(*s.world, Vec3(0, 0, 1.5), s.goal, t).status,
            PlannerStatus::kInvalidStart);
  EXPECT_EQ(planner.lastSelection().candidates.size(), 1u);  // the others would say the same
  EXPECT_EQ(planner.solve(*s.world, s.start, Vec3(0, 0, 99), t).status,
            PlannerStatus::kInvalidGoal);
}

// kOwnTime at a crawl: c / v dwarfs any time, so it picks as kShortest does whenever the
// candidates' costs differ by more than a millimetre (at 0.01 m/s, 0.1 s of g).
TEST(RrtRopeAuto, OwnTimeScoreAtACrawlPicksTheShortest) {
  const test::Scene s = test::wallWithHole();
  RrtRopeAutoOptions o = autoOptions(2);
  RrtRopeAuto shortest(o);
  o.score = DeltaScore::kOwnTime;
  o.speed_mps = 0.01;
  RrtRopeAuto own(o);
  const auto t = TerminationCondition::afterIterations(kIterations);
  const PlanResult a = shortest.solve(*s.world, s.start, s.goal, t);
  const PlanResult b = own.solve(*s.world, s.start, s.goal, t);
  ASSERT_EQ(a.status, PlannerStatus::kExact);
  ASSERT_EQ(b.status, PlannerStatus::kExact);
  double second = std::numeric_limits<double>::infinity();
  for (const DeltaCandidate& k : shortest.lastSelection().candidates) {
    if (k.cost_m > a.stats.cost_m) second = std::min(second, k.cost_m);
  }
  if (second - a.stats.cost_m > 1e-3) {
    EXPECT_EQ(own.lastSelection().chosen, shortest.lastSelection().chosen);
    EXPECT_EQ(b.path, a.path);
  }
  for (const DeltaCandidate& k : own.lastSelection().candidates) {
    EXPECT_NEAR(k.g_s, k.cost_m / 0.01 + k.time_s, 1e-9);
  }
}

TEST(RrtRopeAuto, BadOptionsNameTheField) {
  const auto expectField = [](RrtRopeAutoOptions o, const std::string& field) {
    try {
      RrtRopeAuto planner(std::move(o));
      ADD_FAILURE() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  RrtRopeAutoOptions o;
  o.candidates_m = {};
  expectField(o, "candidates_m");
  o.candidates_m = {0.6, 0.6};
  expectField(o, "candidates_m");
  o.candidates_m = {0.6, -0.3};
  expectField(o, "delta_m");
  o.candidates_m = {0.6};
  o.speed_mps = 0.0;
  expectField(o, "speed_mps");
  o.speed_mps = std::nan("");
  expectField(o, "speed_mps");
  o.speed_mps = 2.0;
  o.model.points = {{10.0, 2.0, 0.0}};
  expectField(o, "points[0].delta_m");
  o.model.points = {{-1.0, 2.0, 0.6}};
  expectField(o, "points[0].distance_m");
  o.model.points = {{10.0, std::nan(""), 0.6}};
  expectField(o, "points[0].speed_mps");
  o.model.points = {{10.0, 2.0, 0.6}, {10.0, 2.0, 0.9}};
  expectField(o, "points[1].speed_mps");
}

// delta* of the model: linear in log(speed) at each distance, then linear in distance, held
// beyond the ends of both.
TEST(DeltaModel, InterpolatesInLogSpeedThenDistance) {
  DeltaModel m;
  m.points = {{20.0, 1.0, 0.4}, {20.0, 4.0, 0.8}, {40.0, 1.0, 1.0}, {40.0, 4.0, 1.4}};
  EXPECT_NO_THROW(m.validate());
  EXPECT_DOUBLE_EQ(m.deltaFor(20.0, 1.0), 0.4);
  EXPECT_DOUBLE_EQ(m.deltaFor(40.0, 4.0), 1.4);
  EXPECT_DOUBLE_EQ(m.deltaFor(20.0, 2.0), 0.6);  // log 2 is halfway between log 1 and log 4
  EXPECT_DOUBLE_EQ(m.deltaFor(30.0, 1.0), 0.7);
  EXPECT_DOUBLE_EQ(m.deltaFor(30.0, 2.0), 0.9);
  EXPECT_DOUBLE_EQ(m.deltaFor(5.0, 0.1), 0.4);     // held below both ranges
  EXPECT_DOUBLE_EQ(m.deltaFor(500.0, 50.0), 1.4);  // and above
  DeltaModel one;
  one.points = {{33.0, 2.0, 0.75}};
  EXPECT_DOUBLE_EQ(one.deltaFor(1.0, 8.0), 0.75);
}

// With a model there is no search: one RRT-Rope query at the model's delta for the query's
// distance and speed, the same path as plain RRT-Rope at that delta with the same seed.
TEST(RrtRopeAuto, AModelRunsOneQueryAtItsDelta) {
  const test::Scene s = test::wallWithHole();
  const double distance = (s.goal - s.start).norm();
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    RrtRopeAutoOptions o = autoOptions(seed);
    o.speed_mps = 2.0;
    o.model.points = {{distance / 2, 2.0, 0.3}, {distance * 2, 2.0, 1.2}};
    const double expected = 0.3 + (1.2 - 0.3) * (distance - distance / 2) / (distance * 1.5);
    RrtRopeAuto planner(o);
    const PlanResult r = planner.solve(*s.world, s.start, s.goal,
                                       TerminationCondition::afterIterations(kIterations));
    ASSERT_EQ(r.status, PlannerStatus::kExact);
    const DeltaSelection& sel = planner.lastSelection();
    EXPECT_TRUE(sel.by_model);
    ASSERT_EQ(sel.candidates.size(), 1u);
    EXPECT_DOUBLE_EQ(sel.chosen_delta_m, expected);
    const PlanResult plain = plainRope(s, sel.chosen_delta_m, seed);
    ASSERT_EQ(plain.status, PlannerStatus::kExact);
    EXPECT_EQ(r.path, plain.path) << "seed " << seed;
    EXPECT_EQ(firstUncertifiedSegment(*s.world, r.path), -1) << "seed " << seed;
  }
}

}  // namespace
}  // namespace rope::planner
