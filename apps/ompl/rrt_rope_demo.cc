// RRT-Rope on a rigid body in SE(3), in the manner of OMPL's RigidBodyPlanning demo: the
// planner set on a SimpleSetup, solved within a time limit, and the path checked and printed;
// then rope shortening (rope::geometric::ropeShortcutPath) after OMPL's own RRTConnect.
//
// Usage: rope_ompl_demo [--quiet] [--time S]
// Exit code 0 when both paths were found and pass PathGeometric::check(), 1 otherwise, 2 on a
// bad argument.

#include "box_worlds.h"
#include "rope/geometric/rope_simplifier.h"
#include "rope/geometric/rrt_rope.h"

#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <cstdlib>
#include <cstdio>
#include <iostream>
#include <string>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

bool planWithRrtRope(double time_s, bool quiet) {
  // The world: a 0.6 x 0.24 x 0.24 box flying through three windowed walls (box_worlds.h).
  auto problem = rope::geometric::worlds::makeProblem("se3");
  og::SimpleSetup& ss = *problem.setup;
  auto planner = std::make_shared<rope::geometric::RRTRope>(ss.getSpaceInformation());
  ss.setPlanner(planner);
  ss.setup();
  if (!quiet) ss.print(std::cout);

  const ob::PlannerStatus solved = ss.solve(time_s);
  if (solved != ob::PlannerStatus::EXACT_SOLUTION) {
    std::cout << "RRTRope: no exact solution (" << solved.asString() << ")\n";
    return false;
  }
  og::PathGeometric& path = ss.getSolutionPath();
  std::cout << "RRTRope: found a path of length " << planner->lastRawCost()
            << ", rope-shortened to " << path.length() << " (" << path.getStateCount()
            << " states, " << planner->lastSimplifierStats().shortcuts << " shortcuts) in "
            << ss.getLastPlanComputationTime() << " s\n";
  if (!quiet) path.printAsMatrix(std::cout);
  return path.check();
}

bool ropeAfterRrtConnect(double time_s, bool quiet) {
  auto problem = rope::geometric::worlds::makeProblem("se3");
  og::SimpleSetup& ss = *problem.setup;
  ss.setPlanner(std::make_shared<og::RRTConnect>(ss.getSpaceInformation()));
  if (ss.solve(time_s) != ob::PlannerStatus::EXACT_SOLUTION) {
    std::cout << "RRTConnect: no exact solution\n";
    return false;
  }
  og::PathGeometric path = ss.getSolutionPath();
  const double before = path.length();
  rope::geometric::RopeSimplifierStats stats;
  rope::geometric::ropeShortcutPath(path, ob::timedPlannerTerminationCondition(time_s), {}, &stats);
  std::cout << "RRTConnect + ropeShortcutPath: " << before << " -> " << path.length() << " ("
            << stats.shortcuts << " shortcuts, " << stats.corner_cuts << " corner cuts)\n";
  if (!quiet) path.printAsMatrix(std::cout);
  return path.check();
}

}  // namespace

int main(int argc, char** argv) {
  bool quiet = false;
  double time_s = 10.0;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--help" || a == "-h") {
      std::cout << "Plans a rigid body in SE(3) through a wall's gap with rope::geometric::RRTRope "
                   "as an OMPL planner, then RRTConnect + ropeShortcutPath, in the manner of "
                   "OMPL's demos.\nusage: rope_ompl_demo [--quiet] [--time S]\n"
                   "  --quiet   warnings only, no path printed\n"
                   "  --time S  planning time per planner, seconds (default 10)\n"
                   "Exit codes: 0 both paths found and valid; 1 a path missing or invalid; 2 bad "
                   "command line; 7 standard output could not be written.\n";
      std::cout.flush();
      return std::cout ? 0 : 7;
    }
    if (a == "--quiet") {
      quiet = true;
    } else if (a == "--time" && k + 1 < argc) {
      char* end = nullptr;
      time_s = std::strtod(argv[++k], &end);
      if (*end != '\0' || !(time_s > 0.0)) {
        std::cerr << "rope_ompl_demo: --time: expected a positive number of seconds, got '"
                  << argv[k] << "'\n";
        return 2;
      }
    } else {
      std::cerr << "rope_ompl_demo: unknown argument '" << a << "' (usage: rope_ompl_demo "
                << "[--quiet] [--time S])\n";
      return 2;
    }
  }
  ompl::msg::setLogLevel(quiet ? ompl::msg::LOG_WARN : ompl::msg::LOG_INFO);
  const bool a = planWithRrtRope(time_s, quiet);
  const bool b = ropeAfterRrtConnect(time_s, quiet);
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0) {
    std::cerr << "rope_ompl_demo: error: standard output: write failed\n";
    return 7;
  }
  return a && b ? 0 : 1;
}
