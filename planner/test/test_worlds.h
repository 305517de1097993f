#pragma once
// Analytic worlds shared by the planner tests, with their known shortest paths.

#include "rope/planner/analytic_world.h"

#include <cmath>
#include <memory>

namespace rope::planner::test {

struct Scene {
  std::unique_ptr<AnalyticWorld> world;
  Vec3 start;
  Vec3 goal;
  double optimum_m;  // analytic shortest path length (infimum over free paths)
};

inline Scene emptyBox() {
  Scene s{std::make_unique<AnalyticWorld>(Bounds{Vec3(0, 0, 0), Vec3(10, 10, 10)}),
          Vec3(1, 1, 1), Vec3(9, 8, 7), 0.0};
  s.optimum_m = (s.goal - s.start).norm();
  return s;
}

// A wall x in [-0.1, 0.1] with one hole y in [2, 4], z in [-1, 1]; start and goal on the axis
// y = z = 0, so the shortest path crosses at the hole's lower edge y = 2, z = 0.
inline Scene wallWithHole() {
  Scene s{std::make_unique<AnalyticWorld>(Bounds{Vec3(-6, -6, -3), Vec3(6, 6, 3)}),
          Vec3(-5, 0, 0), Vec3(5, 0, 0), 0.0};
  s.world->addBox(Vec3(-0.1, -7, -4), Vec3(0.1, 2, 4));
  s.world->addBox(Vec3(-0.1, 4, -4), Vec3(0.1, 7, 4));
  s.world->addBox(Vec3(-0.1, 2, -4), Vec3(0.1, 4, -1));
  s.world->addBox(Vec3(-0.1, 2, 1), Vec3(0.1, 4, 4));
  s.optimum_m = 2.0 * std::hypot(4.9, 2.0) + 0.2;
  return s;
}

// An L-shaped corridor: free space is [0,2]x[0,10] union [0,10]x[0,2] (z in [0, 2]); the
// shortest path bends at the inner corner (2, 2).
inline Scene lCorridor() {
  Scene s{std::make_unique<AnalyticWorld>(Bounds{Vec3(0, 0, 0), Vec3(10, 10, 2)}),
          Vec3(1, 9, 1), Vec3(9, 1, 1), 0.0};
  s.world->addBox(Vec3(2, 2, -1), Vec3(11, 11, 3));
  s.optimum_m = 2.0 * std::hypot(1.0, 7.0);
  return s;
}

// A square pillar of half-width 0.5 between start and goal; the shortest path wraps two of its
// vertical edges.
inline Scene pillar() {
  Scene s{std::make_unique<AnalyticWorld>(Bounds{Vec3(-6, -6, 0), Vec3(6, 6, 3)}),
          Vec3(-5, 0, 1.5), Vec3(5, 0, 1.5), 0.0};
  s.world->addBox(Vec3(-0.5, -0.5, -1), Vec3(0.5, 0.5, 4));
  s.optimum_m = 2.0 * std::hypot(4.5, 0.5) + 1.0;
  return s;
}

// A wall that seals the box: no path exists.
inline Scene sealedWall() {
  Scene s{std::make_unique<AnalyticWorld>(Bounds{Vec3(-6, -6, -3), Vec3(6, 6, 3)}),
          Vec3(-5, 0, 0), Vec3(5, 0, 0), 0.0};
  s.world->addBox(Vec3(-0.1, -7, -4), Vec3(0.1, 7, 4));
  return s;
}

}  // namespace rope::planner::test
