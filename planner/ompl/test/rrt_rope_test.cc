#include "rope/geometric/rrt_rope.h"

#include "box_worlds.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalRegion.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

namespace rope::geometric {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// An iteration-style limit: stops after `n` evaluations of the condition (no wall clock).
ob::PlannerTerminationCondition afterCalls(std::uint64_t n) {
  auto calls = std::make_shared<std::uint64_t>(0);
  return ob::PlannerTerminationCondition([calls, n] { return ++*calls > n; });
}

class RrtRopeTest : public ::testing::TestWithParam<std::string> {
 protected:
  static void SetUpTestSuite() {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(7);
  }
};

TEST_P(RrtRopeTest, SolvesWithAValidShortenedPath) {
  auto problem = worlds::makeProblem(GetParam());
  og::SimpleSetup& ss = *problem.setup;
  auto planner = std::make_shared<RRTRope>(ss.getSpaceInformation());
  ss.setPlanner(planner);
  ss.setup();
  const ob::PlannerStatus status = ss.getPlanner()->solve(afterCalls(50'000'000));
  ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION) << status.asString();
  ASSERT_TRUE(ss.haveExactSolutionPath());
  og::PathGeometric& path = ss.getSolutionPath();
  EXPECT_TRUE(path.check());
  const auto& si = *ss.getSpaceInformation();
  EXPECT_DOUBLE_EQ(si.distance(path.getState(0), ss.getProblemDefinition()->getStartState(0)), 0.0);
  EXPECT_TRUE(ss.getGoal()->isSatisfied(path.getStates().back()));
  EXPECT_GT(planner->lastRawCost(), 0.0);
  EXPECT_LE(path.length(), planner->lastRawCost() + 1e-9);
  EXPECT_GT(planner->lastSimplifierStats().shortcuts, 0u);
  // No shorter than the straight start-goal distance.
  EXPECT_GE(path.length(), si.distance(path.getState(0), path.getStates().back()) - 1e-9);

  ob::PlannerData data(ss.getSpaceInformation());
  planner->getPlannerData(data);
  EXPECT_EQ(data.numStartVertices(), 1u);
  EXPECT_GE(data.numGoalVertices(), 1u);
  EXPECT_GT(data.numVertices(), 2u);
  EXPECT_GT(data.numEdges(), 1u);
  const auto props = planner->getPlannerProgressProperties();
  ASSERT_EQ(props.count("best cost REAL"), 1u);
  EXPECT_NEAR(std::stod(props.at("best cost REAL")()), path.length(), 1e-3 * path.length());
  EXPECT_GT(std::stoull(props.at("iterations INTEGER")()), 0u);
}

INSTANTIATE_TEST_SUITE_P(BoxWorlds, RrtRopeTest,
                         ::testing::Values("point2d", "point3d", "se2", "se3"));

TEST(RrtRope, AnImmediateDeadlineGivesATimeout) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  auto problem = worlds::makeProblem("point3d");
  auto planner = std::make_shared<RRTRope>(problem.setup->getSpaceInformation());
  problem.setup->setPlanner(planner);
  problem.setup->setup();
  EXPECT_EQ(planner->solve(ob::PlannerTerminationCondition([] { return true; })),
            ob::PlannerStatus::TIMEOUT);
  EXPECT_FALSE(problem.setup->getProblemDefinition()->hasSolution());
}

TEST(RrtRope, ADeadlineInTheSearchGivesAValidApproximatePath) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  auto problem = worlds::makeProblem("se3");
  auto planner = std::make_shared<RRTRope>(problem.setup->getSpaceInformation());
  problem.setup->setPlanner(planner);
  problem.setup->setup();
  const ob::PlannerStatus status = planner->solve(afterCalls(400));
  ASSERT_EQ(status, ob::PlannerStatus::APPROXIMATE_SOLUTION) << status.asString();
  const auto& pdef = *problem.setup->getProblemDefinition();
  EXPECT_TRUE(pdef.hasApproximateSolution());
  EXPECT_FALSE(pdef.hasExactSolution());
  EXPECT_GT(pdef.getSolutionDifference(), 0.0);
  EXPECT_TRUE(pdef.getSolutionPath()->as<og::PathGeometric>()->check());
}

TEST(RrtRope, ADeadlineInTheShorteningKeepsTheExactPathFoundSoFar) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  auto problem = worlds::makeProblem("point3d");
  auto planner = std::make_shared<RRTRope>(problem.setup->getSpaceInformation());
  problem.setup->setPlanner(planner);
  problem.setup->setup();
  // Fires 20 evaluations after the search has found its path (lastRawCost() is set then).
  std::uint64_t after = 0;
  const RRTRope* p = planner.get();
  const ob::PlannerTerminationCondition ptc(
      [p, &after] { return p->lastRawCost() > 0.0 && ++after > 20; });
  ASSERT_EQ(planner->solve(ptc), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_TRUE(planner->lastSimplifierStats().terminated);
  const auto& pdef = *problem.setup->getProblemDefinition();
  EXPECT_TRUE(pdef.hasExactSolution());
  EXPECT_FALSE(pdef.hasApproximateSolution());
  const auto& path = *pdef.getSolutionPath()->as<og::PathGeometric>();
  EXPECT_TRUE(path.check());
  EXPECT_LE(path.length(), planner->lastRawCost() + 1e-9);
}

TEST(RrtRope, ReachesOneOfSeveralGoalStates) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  auto problem = worlds::makeProblem("point2d");
  og::SimpleSetup& ss = *problem.setup;
  auto si = ss.getSpaceInformation();
  auto goals = std::make_shared<ob::GoalStates>(si);
  ob::ScopedState<> g1(si->getStateSpace());
  ob::ScopedState<> g2(si->getStateSpace());
  g1[0] = 9.5;
  g1[1] = 0.5;
  g2[0] = 9.5;
  g2[1] = 9.5;
  goals->addState(g1);
  goals->addState(g2);
  ss.setGoal(goals);
  ss.setPlanner(std::make_shared<RRTRope>(si));
  ss.setup();
  ASSERT_EQ(ss.getPlanner()->solve(afterCalls(50'000'000)), ob::PlannerStatus::EXACT_SOLUTION);
  og::PathGeometric& path = ss.getSolutionPath();
  EXPECT_TRUE(path.check());
  EXPECT_TRUE(goals->isSatisfied(path.getStates().back()));
}

class BallGoal final : public ob::GoalRegion {
 public:
  explicit BallGoal(const ob::SpaceInformationPtr& si) : ob::GoalRegion(si) { threshold_ = 0.5; }
  double distanceGoal(const ob::State* s) const override {
    const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
    return std::hypot(r->values[0] - 9.0, r->values[1] - 9.0);
  }
};

TEST(RrtRope, RejectsAGoalThatCannotBeSampled) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  auto problem = worlds::makeProblem("point2d");
  auto si = problem.setup->getSpaceInformation();
  problem.setup->setGoal(std::make_shared<BallGoal>(si));
  problem.setup->setPlanner(std::make_shared<RRTRope>(si));
  problem.setup->setup();
  EXPECT_EQ(problem.setup->getPlanner()->solve(afterCalls(1000)),
            ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE);
}

TEST(RrtRope, RejectsAnInvalidStart) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  auto problem = worlds::makeProblem("point2d");
  ob::ScopedState<> start(problem.setup->getStateSpace());
  start[0] = 2.5;  // inside the first wall
  start[1] = 1.0;
  problem.setup->setStartState(start);
  problem.setup->setPlanner(std::make_shared<RRTRope>(problem.setup->getSpaceInformation()));
  problem.setup->setup();
  EXPECT_EQ(problem.setup->getPlanner()->solve(afterCalls(1000)), ob::PlannerStatus::INVALID_START);
}

TEST(RrtRope, ParametersAreSetByName) {
  auto problem = worlds::makeProblem("point2d");
  RRTRope planner(problem.setup->getSpaceInformation());
  EXPECT_TRUE(planner.params().setParam("delta", "0.25"));
  EXPECT_DOUBLE_EQ(planner.getDelta(), 0.25);
  EXPECT_TRUE(planner.params().setParam("shorten", "0"));
  EXPECT_FALSE(planner.getShorten());
  EXPECT_THROW(planner.setDelta(-1.0), std::invalid_argument);
  RopeSimplifierOptions bad;
  bad.convergence_ratio = 1.0;
  EXPECT_THROW(planner.setSimplifierOptions(bad), std::invalid_argument);
}

TEST(RrtRope, WithoutShorteningReturnsTheRawPathWithStatesEveryDelta) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  auto problem = worlds::makeProblem("point3d");
  auto si = problem.setup->getSpaceInformation();
  auto planner = std::make_shared<RRTRope>(si);
  planner->setShorten(false);
  planner->setDelta(0.3);
  problem.setup->setPlanner(planner);
  problem.setup->setup();
  ASSERT_EQ(planner->solve(afterCalls(50'000'000)), ob::PlannerStatus::EXACT_SOLUTION);
  const og::PathGeometric& path = problem.setup->getSolutionPath();
  EXPECT_TRUE(path.check());
  EXPECT_DOUBLE_EQ(path.length(), planner->lastRawCost());
  for (std::size_t k = 1; k < path.getStateCount(); ++k) {
    EXPECT_LE(si->distance(path.getState(k - 1), path.getState(k)), 0.3 + 1e-9);
  }
}

}  // namespace
}  // namespace rope::geometric
