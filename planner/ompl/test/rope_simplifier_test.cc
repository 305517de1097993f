#include "rope/geometric/rope_simplifier.h"

#include "box_worlds.h"

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>

namespace rope::geometric {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// The plane [0,10] x [-10,10] with the box [4,6] x [-10,5]: from (2,0) to (8,0) the shortest
// path goes over the box's top corners (4,5) and (6,5): 2 sqrt(2^2 + 5^2) + 2.
struct Corner {
  ob::SpaceInformationPtr si;
  double optimum = 2.0 * std::sqrt(29.0) + 2.0;
  Corner() {
    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    ob::RealVectorBounds b(2);
    b.setLow(0, 0.0);
    b.setHigh(0, 10.0);
    b.setLow(1, -10.0);
    b.setHigh(1, 10.0);
    space->setBounds(b);
    si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker([](const ob::State* s) {
      const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
      const bool in_box = r->values[0] >= 4.0 && r->values[0] <= 6.0 && r->values[1] <= 5.0;
      return !in_box;
    });
    si->setStateValidityCheckingResolution(0.0005);
    si->setup();
  }
  og::PathGeometric path(std::initializer_list<std::array<double, 2>> points) const {
    og::PathGeometric p(si);
    ob::ScopedState<> s(si->getStateSpace());
    for (const auto& q : points) {
      s[0] = q[0];
      s[1] = q[1];
      p.append(s.get());
    }
    return p;
  }
};

TEST(RopeShortcutPath, PullsAWideDetourTautOverTheCorners) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const Corner c;
  og::PathGeometric path = c.path({{2, 0}, {1, 9}, {5, 9.5}, {9, 9}, {8, 0}});
  ASSERT_TRUE(path.check());
  const double before = path.length();
  RopeSimplifierOptions o;
  o.delta = 0.25;
  RopeSimplifierStats stats;
  EXPECT_TRUE(ropeShortcutPath(path, o, &stats));
  EXPECT_TRUE(path.check());
  EXPECT_LT(path.length(), before);
  EXPECT_LE(path.length(), 1.01 * c.optimum);
  EXPECT_GE(path.length(), 0.999 * c.optimum);
  EXPECT_GT(stats.shortcuts, 0u);
  EXPECT_GT(stats.corner_cuts, 0u);
  EXPECT_FALSE(stats.terminated);
  // The endpoints stay.
  const auto* first = path.getState(0)->as<ob::RealVectorStateSpace::StateType>();
  const auto* last = path.getStates().back()->as<ob::RealVectorStateSpace::StateType>();
  EXPECT_EQ(first->values[0], 2.0);
  EXPECT_EQ(last->values[0], 8.0);
  // Intermediate states every delta at most.
  for (std::size_t k = 1; k < path.getStateCount(); ++k) {
    EXPECT_LE(c.si->distance(path.getState(k - 1), path.getState(k)), 0.25 + 1e-9);
  }
}

TEST(RopeShortcutPath, MakesAZigZagInFreeSpaceStraight) {
  const Corner c;
  og::PathGeometric path = c.path({{1, -9}, {3, 8}, {1, 7}, {3.5, 9}});
  RopeSimplifierOptions o;
  o.refine_corners = false;
  EXPECT_TRUE(ropeShortcutPath(path, o));
  EXPECT_NEAR(path.length(), std::hypot(2.5, 18.0), 1e-9);
  EXPECT_TRUE(path.check());
}

TEST(RopeShortcutPath, AnImmediateDeadlineLeavesTheGeometryAlone) {
  const Corner c;
  og::PathGeometric path = c.path({{2, 0}, {1, 9}, {9, 9}, {8, 0}});
  const double before = path.length();
  RopeSimplifierStats stats;
  EXPECT_FALSE(
      ropeShortcutPath(path, ob::PlannerTerminationCondition([] { return true; }), {}, &stats));
  EXPECT_TRUE(stats.terminated);
  EXPECT_EQ(stats.motion_checks, 0u);
  EXPECT_DOUBLE_EQ(path.length(), before);
  EXPECT_TRUE(path.check());
}

TEST(RopeShortcutPath, ShortensRrtConnectPathsOnEveryBoxWorld) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(11);
  for (const char* name : {"point2d", "point3d", "se2", "se3"}) {
    SCOPED_TRACE(name);
    auto problem = worlds::makeProblem(name);
    og::SimpleSetup& ss = *problem.setup;
    ss.setPlanner(std::make_shared<og::RRTConnect>(ss.getSpaceInformation()));
    ss.setup();
    std::uint64_t calls = 0;
    ASSERT_EQ(ss.getPlanner()->solve(
                  ob::PlannerTerminationCondition([&calls] { return ++calls > 50'000'000; })),
              ob::PlannerStatus::EXACT_SOLUTION);
    og::PathGeometric path = ss.getSolutionPath();
    ASSERT_TRUE(path.check());
    const double before = path.length();
    EXPECT_TRUE(ropeShortcutPath(path));
    EXPECT_TRUE(path.check());
    EXPECT_LT(path.length(), before);
    EXPECT_TRUE(ss.getGoal()->isSatisfied(path.getStates().back()));
  }
}

TEST(RopeSimplifierOptions, RejectsBadValues) {
  RopeSimplifierOptions o;
  o.delta = std::nan("");
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.convergence_ratio = -0.1;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.max_rounds = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  const Corner c;
  og::PathGeometric path = c.path({{2, 0}, {1, 9}});
  EXPECT_THROW(ropeShortcutPath(path, o), std::invalid_argument);
}

}  // namespace
}  // namespace rope::geometric
