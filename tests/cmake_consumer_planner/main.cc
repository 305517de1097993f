// RRT-Rope through the installed package: a box world, one query, a certified path.
#include <rope/planner/analytic_world.h>
#include <rope/planner/certify.h>
#include <rope/planner/rrt_rope.h>

#include <iostream>

int main() {
  using namespace rope::planner;
  AnalyticWorld world(Bounds{Vec3(0, 0, 0), Vec3(10, 10, 10)});
  world.addBox(Vec3(4, 0, 0), Vec3(6, 8, 10));
  // The default planner rrt-rope at delta 0.3 m, seed 5 (RrtRopeOptions::fast: the rope alone).
  RrtRope planner(RrtRopeOptions::standard(0.3, 5));
  const PlanResult r = planner.solve(world, Vec3(1, 1, 5), Vec3(9, 1, 5),
                                     TerminationCondition::afterIterations(200000));
  if (r.status != PlannerStatus::kExact || firstUncertifiedSegment(world, r.path) >= 0) {
    std::cerr << "cmake_consumer_planner: no certified path\n";
    return 1;
  }
  std::cout << "cmake_consumer_planner: path of " << r.path.size() << " nodes, cost "
            << r.stats.cost_m << " m\n";
  return 0;
}
