// RRTRope on an OMPL SimpleSetup through the installed package: a 2-D plane with a wall, then
// ropeShortcutPath after OMPL's RRTConnect.
#include <rope/geometric/rope_simplifier.h>
#include <rope/geometric/rrt_rope.h>

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <iostream>
#include <memory>

namespace ob = ompl::base;
namespace og = ompl::geometric;

int main() {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  space->setBounds(0.0, 10.0);
  og::SimpleSetup ss(space);
  ss.setStateValidityChecker([](const ob::State* s) {
    const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
    return !(r->values[0] > 4.0 && r->values[0] < 6.0 && r->values[1] < 8.0);
  });
  ob::ScopedState<> start(space);
  ob::ScopedState<> goal(space);
  start[0] = 1.0;
  start[1] = 1.0;
  goal[0] = 9.0;
  goal[1] = 1.0;
  ss.setStartAndGoalStates(start, goal);
  ss.setPlanner(std::make_shared<rope::geometric::RRTRope>(ss.getSpaceInformation()));
  if (ss.solve(10.0) != ob::PlannerStatus::EXACT_SOLUTION || !ss.getSolutionPath().check()) {
    std::cerr << "cmake_consumer_ompl: RRTRope found no valid path\n";
    return 1;
  }
  std::cout << "cmake_consumer_ompl: RRTRope path length " << ss.getSolutionPath().length() << "\n";

  ss.setPlanner(std::make_shared<og::RRTConnect>(ss.getSpaceInformation()));
  ss.clear();
  if (ss.solve(10.0) != ob::PlannerStatus::EXACT_SOLUTION) return 1;
  og::PathGeometric path = ss.getSolutionPath();
  rope::geometric::ropeShortcutPath(path);
  if (!path.check()) {
    std::cerr << "cmake_consumer_ompl: ropeShortcutPath broke the path\n";
    return 1;
  }
  std::cout << "cmake_consumer_ompl: RRTConnect + ropeShortcutPath length " << path.length()
            << "\n";
  return 0;
}
