// RRTRope's default (the rope, the taut step, restarts when the escape test says they can pay)
// on the planner library's analytic worlds with a known optimum (planner/test/test_worlds.h),
// seen as OMPL spaces, and the fast settings (taut 0, restarts 0) that restore the rope alone.
// Each run's sampler has its own seed (SeededSampler), so a run is one seed whatever ran before.

#include "rope/geometric/rrt_rope.h"

#include "box_worlds.h"
#include "test_worlds.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace rope::geometric {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using planner::Vec3;

Vec3 toVec(const ob::State* s) {
  const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  return {r->values[0], r->values[1], r->values[2]};
}

// A uniform sampler with its own seed.
class SeededSampler final : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed) : RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

// The analytic world's isFree, with its exact clearance when `clearance` (specs EXACT).
class WorldValidity final : public ob::StateValidityChecker {
 public:
  WorldValidity(const ob::SpaceInformationPtr& si, const planner::AnalyticWorld& world,
                bool clearance)
      : ob::StateValidityChecker(si), world_(world) {
    if (clearance) specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
  }
  bool isValid(const ob::State* s) const override { return world_.isFree(toVec(s)); }
  double clearance(const ob::State* s) const override { return world_.clearance_m(toVec(s)); }

 private:
  const planner::AnalyticWorld& world_;
};

// The analytic world's exact segment test as OMPL's motion validator.
class WorldMotion final : public ob::MotionValidator {
 public:
  WorldMotion(const ob::SpaceInformationPtr& si, const planner::AnalyticWorld& world)
      : ob::MotionValidator(si), world_(world) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    return world_.isSegmentFree(toVec(a), toVec(b));
  }
  bool checkMotion(const ob::State* a, const ob::State* b,
                   std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(a, b)) return true;
    double lo = 0.0;
    double hi = 1.0;
    ob::State* s = si_->allocState();
    for (int k = 0; k < 30; ++k) {
      const double mid = 0.5 * (lo + hi);
      si_->getStateSpace()->interpolate(a, b, mid, s);
      (world_.isSegmentFree(toVec(a), toVec(s)) ? lo : hi) = mid;
    }
    si_->freeState(s);
    if (last_valid.first != nullptr) si_->getStateSpace()->interpolate(a, b, lo, last_valid.first);
    last_valid.second = lo;
    return false;
  }

 private:
  const planner::AnalyticWorld& world_;
};

// How the world is checked: exactly with its clearance (as the OMPL peers check a map), or as a
// plain OMPL user would, isValid only and OMPL's DiscreteMotionValidator.
enum class Checking { kExactWithClearance, kDiscrete };

// The scene as an OMPL problem on R^3 with the scene's bounds, sampled with `seed`.
std::shared_ptr<og::SimpleSetup> setupOf(const planner::test::Scene& scene, Checking checking,
                                         std::uint32_t seed) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds rb(3);
  const planner::Bounds b = scene.world->bounds();
  for (unsigned k = 0; k < 3; ++k) {
    rb.setLow(k, b.min_m[k]);
    rb.setHigh(k, b.max_m[k]);
  }
  space->setBounds(rb);
  space->setStateSamplerAllocator(
      [seed](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, seed); });
  auto ss = std::make_shared<og::SimpleSetup>(space);
  const ob::SpaceInformationPtr si = ss->getSpaceInformation();
  const bool exact = checking == Checking::kExactWithClearance;
  ss->setStateValidityChecker(std::make_shared<WorldValidity>(si, *scene.world, exact));
  if (exact) {
    si->setMotionValidator(std::make_shared<WorldMotion>(si, *scene.world));
  } else {
    si->setStateValidityCheckingResolution(0.0005);
  }
  ob::ScopedState<> start(space);
  ob::ScopedState<> goal(space);
  for (unsigned k = 0; k < 3; ++k) {
    start[k] = scene.start[static_cast<int>(k)];
    goal[k] = scene.goal[static_cast<int>(k)];
  }
  ss->setStartAndGoalStates(start, goal);
  return ss;
}

// An iteration-style limit: stops after `n` evaluations of the condition (no wall clock).
ob::PlannerTerminationCondition afterCalls(std::uint64_t n) {
  auto calls = std::make_shared<std::uint64_t>(0);
  return ob::PlannerTerminationCondition([calls, n] { return ++*calls > n; });
}

struct Solved {
  double cost = 0.0;
  RRTRopeSteps steps;
  std::vector<Vec3> path;
};

// Solves `scene` with RRTRope at delta 0.6 (the fast settings when `fast`), checking that the
// solution is exact, valid, from start to goal, and no longer than the first rope.
Solved solve(const planner::test::Scene& scene, Checking checking, std::uint32_t seed, bool fast,
             const ob::PlannerTerminationCondition& ptc = afterCalls(50'000'000)) {
  auto ss = setupOf(scene, checking, seed);
  auto planner = std::make_shared<RRTRope>(ss->getSpaceInformation());
  planner->setDelta(0.6);
  if (fast) {
    EXPECT_TRUE(planner->params().setParam("taut", "0"));
    EXPECT_TRUE(planner->params().setParam("restarts", "0"));
  }
  // The corners on the edges: the optimum touches them.
  planner->setTautClearance(1e-4);
  ss->setPlanner(planner);
  ss->setup();
  Solved r;
  const ob::PlannerStatus status = planner->solve(ptc);
  EXPECT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION) << "seed " << seed;
  if (status != ob::PlannerStatus::EXACT_SOLUTION) return r;
  const og::PathGeometric& path = ss->getSolutionPath();
  EXPECT_TRUE(path.check()) << "seed " << seed;
  r.cost = path.length();
  r.steps = planner->lastSteps();
  for (std::size_t k = 0; k < path.getStateCount(); ++k) r.path.push_back(toVec(path.getState(k)));
  EXPECT_EQ(r.path.front(), scene.start);
  EXPECT_EQ(r.path.back(), scene.goal);
  EXPECT_LE(r.cost, r.steps.rope_cost + 1e-9) << "seed " << seed;
  EXPECT_LE(r.steps.taut_cost, r.steps.rope_cost + 1e-9) << "seed " << seed;
  return r;
}

struct WorldCase {
  const char* name;
  planner::test::Scene (*make)();
};

constexpr WorldCase kStraightEdgeWorlds[] = {{"side-gap-wall", planner::test::sideGapWall},
                                             {"over-under", planner::test::overUnderWalls},
                                             {"slot", planner::test::slotWall},
                                             {"l-tilted", planner::test::lCorridorTilted},
                                             {"z-corridor", planner::test::zCorridor},
                                             {"wall-with-hole", planner::test::wallWithHole},
                                             {"l-corridor", planner::test::lCorridor},
                                             {"pillar", planner::test::pillar}};

// Seeds 1-10 on every straight-edge world: the default within `bar` of the optimum (never
// below it with the exact checks) and never longer than the fast settings on the same seed.
// Returns the worst excess of the default and of the fast settings.
std::pair<double, double> expectBar(Checking checking, double bar) {
  double worst = 0.0;
  double worst_fast = 0.0;
  for (const WorldCase& c : kStraightEdgeWorlds) {
    const planner::test::Scene s = c.make();
    for (std::uint32_t seed = 1; seed <= 10; ++seed) {
      const Solved d = solve(s, checking, seed, false);
      const Solved f = solve(s, checking, seed, true);
      if (d.path.empty() || f.path.empty()) continue;
      const double excess = d.cost / s.optimum_m - 1.0;
      worst = std::max(worst, excess);
      worst_fast = std::max(worst_fast, f.cost / s.optimum_m - 1.0);
      if (checking == Checking::kExactWithClearance) {
        EXPECT_GE(excess, -1e-9) << c.name << " seed " << seed;
      }
      EXPECT_LE(excess, bar) << c.name << " seed " << seed;
      EXPECT_TRUE(d.steps.taut_library) << c.name;
      // The same sampler seed: the fast settings' path is the default's first rope.
      EXPECT_DOUBLE_EQ(f.cost, d.steps.rope_cost) << c.name << " seed " << seed;
      EXPECT_EQ(f.steps.searches, 1u);
      EXPECT_FALSE(f.steps.escape_asked);
      EXPECT_DOUBLE_EQ(f.steps.taut_cost, f.steps.rope_cost);
      EXPECT_LE(d.cost, f.cost + 1e-9) << c.name << " seed " << seed;
    }
  }
  return {worst, worst_fast};
}

// Measured: the worst seed 0.26% above the optimum (the fast settings 13.5%).
TEST(RrtRopeDefault, NearTheOptimumOnTheStraightEdgeWorldsWithExactChecks) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const auto [worst, worst_fast] = expectBar(Checking::kExactWithClearance, 0.005);
  std::printf("exact checks: worst seed %.3f%% above the optimum (fast settings %.3f%%)\n",
              100.0 * worst, 100.0 * worst_fast);
}

// Without a clearance the taut step moves corners along their legs' pull and their legs only,
// not along an obstacle's edge: measured, the worst seed 6.1% above the optimum (over-under,
// whose corners must slide along two edges), the fast settings 13.5%.
TEST(RrtRopeDefault, NearerTheOptimumOnTheStraightEdgeWorldsWithOmplsDiscreteChecks) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const auto [worst, worst_fast] = expectBar(Checking::kDiscrete, 0.07);
  std::printf("discrete checks: worst seed %.3f%% above the optimum (fast settings %.3f%%)\n",
              100.0 * worst, 100.0 * worst_fast);
}

// The two-hole wall (two corridors, the far one 5.7% longer): the escape test is asked on every
// seed and the restarts take most seeds that the rope leaves in the far corridor to the near one.
TEST(RrtRopeDefault, RestartsEscapeTheFarCorridorOfTheTwoHoleWall) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const planner::test::Scene s = planner::test::twoHoleWall();
  int far_default = 0;
  int far_fast = 0;
  int restarted = 0;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    const Solved d = solve(s, Checking::kExactWithClearance, seed, false);
    const Solved f = solve(s, Checking::kExactWithClearance, seed, true);
    EXPECT_TRUE(d.steps.escape_asked) << "seed " << seed;
    EXPECT_LE(d.cost, f.cost + 1e-9) << "seed " << seed;
    EXPECT_GE(d.cost, s.optimum_m - 1e-9) << "seed " << seed;
    if (d.steps.searches > 1) {
      EXPECT_TRUE(d.steps.escape_pays);
      EXPECT_EQ(d.steps.searches, 4u) << "seed " << seed;
      ++restarted;
    }
    far_default += d.cost > 1.03 * s.optimum_m ? 1 : 0;
    far_fast += f.cost > 1.03 * s.optimum_m ? 1 : 0;
  }
  std::printf(
      "two-hole wall: 3%% or more above the optimum: %d seeds (fast settings %d); %d "
      "seeds restarted\n",
      far_default, far_fast, restarted);
  EXPECT_GT(restarted, 0);
  EXPECT_LT(far_default, far_fast);
}

TEST(RrtRopeDefault, TheSameSamplerSeedGivesTheSamePath) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const planner::test::Scene s = planner::test::twoHoleWall();
  for (const Checking checking : {Checking::kExactWithClearance, Checking::kDiscrete}) {
    for (const std::uint32_t seed : {3u, 11u}) {
      const Solved a = solve(s, checking, seed, false);
      const Solved b = solve(s, checking, seed, false);
      EXPECT_EQ(a.path, b.path) << "seed " << seed;
      EXPECT_EQ(a.steps.searches, b.steps.searches);
    }
  }
}

TEST(RrtRopeDefault, ParametersRestoreTheFastSettingsAndRefuseBadValues) {
  auto problem = worlds::makeProblem("point3d");
  RRTRope planner(problem.setup->getSpaceInformation());
  EXPECT_TRUE(planner.getTaut());
  EXPECT_EQ(planner.getRestarts(), 3u);
  EXPECT_TRUE(planner.getEscapeGate());
  EXPECT_DOUBLE_EQ(planner.getTautClearance(), 0.0);
  auto& params = planner.params();
  EXPECT_TRUE(params.setParam("taut", "0"));
  EXPECT_FALSE(planner.getTaut());
  EXPECT_TRUE(params.setParam("restarts", "0"));
  EXPECT_EQ(planner.getRestarts(), 0u);
  EXPECT_TRUE(params.setParam("escape_gate", "0"));
  EXPECT_FALSE(planner.getEscapeGate());
  EXPECT_TRUE(params.setParam("taut_clearance", "0.1"));
  EXPECT_DOUBLE_EQ(planner.getTautClearance(), 0.1);
  EXPECT_EQ(params.getParam("restarts")->getValue(), "0");
  // Refused: the value is kept.
  EXPECT_FALSE(params.setParam("restarts", "1001"));
  EXPECT_FALSE(params.setParam("restarts", "-1"));  // wraps to a huge unsigned value
  EXPECT_EQ(planner.getRestarts(), 0u);
  EXPECT_FALSE(params.setParam("taut_clearance", "-0.5"));
  EXPECT_DOUBLE_EQ(planner.getTautClearance(), 0.1);
  EXPECT_THROW(planner.setRestarts(1001), std::invalid_argument);
  EXPECT_THROW(planner.setTautClearance(-1.0), std::invalid_argument);
  EXPECT_THROW(planner.setTautClearance(std::numeric_limits<double>::infinity()),
               std::invalid_argument);
  EXPECT_NO_THROW(planner.setRestarts(1000));
}

// On spaces the escape test cannot be asked on (not a plain 3-D real vector space): the taut
// step is the one on OMPL's abstractions, and no restart runs unless the gate is off.
TEST(RrtRopeDefault, OnOtherSpacesTheGateStaysShutUnlessTurnedOff) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  for (const std::string world : {"point2d", "se2", "se3"}) {
    for (const bool gate : {true, false}) {
      auto problem = worlds::makeProblem(world);
      auto planner = std::make_shared<RRTRope>(problem.setup->getSpaceInformation());
      planner->setEscapeGate(gate);
      problem.setup->setPlanner(planner);
      problem.setup->setup();
      ASSERT_EQ(planner->solve(afterCalls(50'000'000)), ob::PlannerStatus::EXACT_SOLUTION);
      const og::PathGeometric& path = problem.setup->getSolutionPath();
      EXPECT_TRUE(path.check()) << world;
      const RRTRopeSteps& st = planner->lastSteps();
      EXPECT_FALSE(st.taut_library) << world;
      EXPECT_FALSE(st.escape_asked) << world;
      EXPECT_EQ(st.searches, gate ? 1u : 4u) << world;
      EXPECT_LE(st.taut_cost, st.rope_cost + 1e-9) << world;
      EXPECT_LE(path.length(), st.taut_cost + 1e-9) << world;
      std::printf("%s, gate %d: rope %.4f, taut %.4f, returned %.4f\n", world.c_str(), gate ? 1 : 0,
                  st.rope_cost, st.taut_cost, path.length());
    }
  }
}

// A deadline at any point after the first path (in the rope, the taut step, the escape test or
// a restart) returns an exact, valid path no longer than the first rope; the progress property
// "best cost" read at every evaluation of the condition only goes down.
TEST(RrtRopeDefault, ADeadlineAfterTheFirstPathReturnsTheBestSoFarAndTheCostOnlyGoesDown) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const planner::test::Scene s = planner::test::twoHoleWall();
  for (const std::uint64_t after : {1u, 30u, 300u, 3000u, 30000u, 300000u}) {
    for (const std::uint32_t seed : {2u, 5u}) {
      auto ss = setupOf(s, Checking::kExactWithClearance, seed);
      auto planner = std::make_shared<RRTRope>(ss->getSpaceInformation());
      planner->setDelta(0.6);
      planner->setEscapeGate(false);  // the restarts run on every seed
      ss->setPlanner(planner);
      ss->setup();
      const RRTRope* p = planner.get();
      const auto property = planner->getPlannerProgressProperties().at("best cost REAL");
      std::vector<double> seen;
      std::uint64_t calls = 0;
      const ob::PlannerTerminationCondition ptc([&] {
        const double c = std::stod(property());
        if (std::isfinite(c)) seen.push_back(c);
        return p->lastRawCost() > 0.0 && ++calls > after;
      });
      ASSERT_EQ(planner->solve(ptc), ob::PlannerStatus::EXACT_SOLUTION) << after;
      const og::PathGeometric& path = ss->getSolutionPath();
      EXPECT_TRUE(path.check()) << after;
      EXPECT_LE(path.length(), planner->lastRawCost() + 1e-9) << after;
      // (The property is printed to 6 digits.)
      EXPECT_NEAR(std::stod(property()), path.length(), 1e-5 * path.length()) << after;
      for (std::size_t k = 1; k < seen.size(); ++k) {
        EXPECT_LE(seen[k], seen[k - 1] * (1.0 + 1e-12)) << "after " << after << " at " << k;
      }
    }
  }
}

}  // namespace
}  // namespace rope::geometric
