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
  Scene s{std::make_unique<AnalyticWorld>(Bounds{Vec3(0, 0, 0), Vec3(10, 10, 10)}), Vec3(1, 1, 1),
          Vec3(9, 8, 7), 0.0};
  s.optimum_m = (s.goal - s.start).norm();
  return s;
}

// A wall x in [-0.1, 0.1] with one hole y in [2, 4], z in [-1, 1]; start and goal on the axis
// y = z = 0, so the shortest path crosses at the hole's lower edge y = 2, z = 0.
inline Scene wallWithHole() {
  Scene s{std::make_unique<AnalyticWorld>(Bounds{Vec3(-6, -6, -3), Vec3(6, 6, 3)}), Vec3(-5, 0, 0),
          Vec3(5, 0, 0), 0.0};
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
  Scene s{std::make_unique<AnalyticWorld>(Bounds{Vec3(0, 0, 0), Vec3(10, 10, 2)}), Vec3(1, 9, 1),
          Vec3(9, 1, 1), 0.0};
  s.world->addBox(Vec3(2, 2, -1), Vec3(11, 11, 3));
  s.optimum_m = 2.0 * std::hypot(1.0, 7.0);
  return s;
}

// A square pillar of half-width 0.5 between start and goal; the shortest path wraps two of its
// vertical edges.
inline Scene pillar() {
  Scene s{std::make_unique<AnalyticWorld>(Bounds{Vec3(-6, -6, 0), Vec3(6, 6, 3)}), Vec3(-5, 0, 1.5),
          Vec3(5, 0, 1.5), 0.0};
  s.world->addBox(Vec3(-0.5, -0.5, -1), Vec3(0.5, 0.5, 4));
  s.optimum_m = 2.0 * std::hypot(4.5, 0.5) + 1.0;
  return s;
}

// A wall that seals the box: no path exists.
inline Scene sealedWall() {
  Scene s{std::make_unique<AnalyticWorld>(Bounds{Vec3(-6, -6, -3), Vec3(6, 6, 3)}), Vec3(-5, 0, 0),
          Vec3(5, 0, 0), 0.0};
  s.world->addBox(Vec3(-0.1, -7, -4), Vec3(0.1, 7, 4));
  return s;
}

// ---- Straight-edge worlds with an exact optimum (taut within a corridor) ---------------------
// When every edge the shortest path wraps is parallel to one axis and the obstacles span the
// world along it, the path's projection across that axis is the 2D shortest path (length L2)
// and the coordinate along it varies linearly with arc length: the optimum is
// hypot(L2, delta along the axis).

// A full-height wall x in [-0.1, 0.1] with a gap on one side (y > 2); start and goal at
// different heights and offsets (a tilted approach): the path wraps the wall's two vertical
// edges at y = 2.
inline Scene sideGapWall() {
  Scene s{std::make_unique<AnalyticWorld>(Bounds{Vec3(-6, -6, -3), Vec3(6, 6, 3)}),
          Vec3(-5, -1, -2), Vec3(5, 0.5, 2.2), 0.0};
  s.world->addBox(Vec3(-0.1, -7, -4), Vec3(0.1, 2, 4));
  const double l2 = std::hypot(4.9, 3.0) + 0.2 + std::hypot(4.9, 1.5);
  s.optimum_m = std::hypot(l2, 4.2);
  return s;
}

// A wall to pass over (x in [-2.1, -1.9], top z = 1) and then one to pass under (x in
// [1.9, 2.1], bottom z = -1), both spanning y; start and goal offset in y.
inline Scene overUnderWalls() {
  Scene s{std::make_unique<AnalyticWorld>(Bounds{Vec3(-6, -3, -3), Vec3(6, 3, 3)}), Vec3(-5, -2, 0),
          Vec3(5, 1.5, 0), 0.0};
  s.world->addBox(Vec3(-2.1, -4, -4), Vec3(-1.9, 4, 1));
  s.world->addBox(Vec3(1.9, -4, -1), Vec3(2.1, 4, 4));
  const double l2 = std::hypot(2.9, 1.0) + 0.2 + std::hypot(3.8, 2.0) + 0.2 + std::hypot(2.9, 1.0);
  s.optimum_m = std::hypot(l2, 3.5);
  return s;
}

// A wall x in [-0.1, 0.1] with a horizontal slot z in [0.5, 1.0] across its whole width; the
// straight line would pass below the slot, so the path bends on the slot's lower edge at
// x = -0.1 (and clears the edge at x = 0.1).
inline Scene slotWall() {
  Scene s{std::make_unique<AnalyticWorld>(Bounds{Vec3(-6, -3, -3), Vec3(6, 3, 3)}),
          Vec3(-5, -1.5, -1), Vec3(5, 2, 2), 0.0};
  s.world->addBox(Vec3(-0.1, -4, -4), Vec3(0.1, 4, 0.5));
  s.world->addBox(Vec3(-0.1, -4, 1.0), Vec3(0.1, 4, 4));
  const double l2 = std::hypot(4.9, 1.5) + std::hypot(5.1, 1.5);
  s.optimum_m = std::hypot(l2, 3.5);
  return s;
}

// The L corridor with a climb: free space [0,2]x[0,10] union [0,10]x[0,2], z in [0, 2].
inline Scene lCorridorTilted() {
  Scene s{std::make_unique<AnalyticWorld>(Bounds{Vec3(0, 0, 0), Vec3(10, 10, 2)}), Vec3(1, 9, 0.2),
          Vec3(9, 1, 1.8), 0.0};
  s.world->addBox(Vec3(2, 2, -1), Vec3(11, 11, 3));
  s.optimum_m = std::hypot(2.0 * std::hypot(1.0, 7.0), 1.6);
  return s;
}

// A Z corridor (a chicane): a full-height wall y in [3, 3.4] from x = 0 to 7 and one y in
// [6.6, 7] from x = 3 to 10; the path wraps the first wall's right end and the second's left
// end, climbing.
inline Scene zCorridor() {
  Scene s{std::make_unique<AnalyticWorld>(Bounds{Vec3(0, 0, 0), Vec3(10, 10, 3)}), Vec3(1, 1, 0.3),
          Vec3(9, 9, 2.5), 0.0};
  s.world->addBox(Vec3(-1, 3, -1), Vec3(7, 3.4, 4));
  s.world->addBox(Vec3(3, 6.6, -1), Vec3(11, 7, 4));
  const double l2 = std::hypot(6.0, 2.0) + 0.4 + std::hypot(4.0, 3.2) + 0.4 + std::hypot(6.0, 2.0);
  s.optimum_m = std::hypot(l2, 2.2);
  return s;
}

// Two corridors (local minima): a wall x in [-0.1, 0.1] with a small hole
// y in [1, 2.2], z in [-0.8, 0.8] next to the straight line and a large one y in [-5.5, -2],
// z in [-2.5, 2.5] farther off, which the first path of RRT-Connect often takes. The optimum
// crosses the small hole's lower edge (y = 1, z = 0); through the large one it is 5.7% longer.
inline Scene twoHoleWall() {
  Scene s{std::make_unique<AnalyticWorld>(Bounds{Vec3(-6, -6, -3), Vec3(6, 6, 3)}), Vec3(-5, 0, 0),
          Vec3(5, 0, 0), 0.0};
  // The wall as boxes around the two holes.
  s.world->addBox(Vec3(-0.1, 2.2, -4), Vec3(0.1, 7, 4));       // beside the small hole
  s.world->addBox(Vec3(-0.1, -2, -4), Vec3(0.1, 1, 4));        // between the holes
  s.world->addBox(Vec3(-0.1, 1, -4), Vec3(0.1, 2.2, -0.8));    // under and over the small
  s.world->addBox(Vec3(-0.1, 1, 0.8), Vec3(0.1, 2.2, 4));      //   hole
  s.world->addBox(Vec3(-0.1, -7, -4), Vec3(0.1, -5.5, 4));     // beyond the large hole
  s.world->addBox(Vec3(-0.1, -5.5, -4), Vec3(0.1, -2, -2.5));  // under and over the large
  s.world->addBox(Vec3(-0.1, -5.5, 2.5), Vec3(0.1, -2, 4));    //   hole
  s.optimum_m = 2.0 * std::hypot(4.9, 1.0) + 0.2;
  return s;
}

// A ball of radius 1 between start and goal on a line through its centre: the shortest path is
// two tangents and a great-circle arc.
inline Scene sphere() {
  Scene s{std::make_unique<AnalyticWorld>(Bounds{Vec3(-5, -3, -3), Vec3(5, 3, 3)}), Vec3(-4, 0, 0),
          Vec3(4, 0, 0), 0.0};
  s.world->addSphere(Vec3::Zero(), 1.0);
  const double tangent = std::sqrt(16.0 - 1.0);
  s.optimum_m = 2.0 * tangent + (M_PI - 2.0 * std::acos(0.25));
  return s;
}

// A cave of the kind of a mine's vertical shaft: a large open cavern (24 x 60 x 86 m) reached
// from two drifts 6 m wide, the start's low at one end and the goal's high at the other, with a
// narrow dead-end shaft (2 x 2 x 4 m) in its floor. The segment from start to goal runs through
// both drifts and the cavern, so it is the shortest path.
inline Scene caveShaft() {
  Scene s{std::make_unique<AnalyticWorld>(Bounds{Vec3(-15, -40, 0), Vec3(15, 40, 95)}),
          Vec3(0, 34, 8), Vec3(0, -34, 78), 0.0};
  AnalyticWorld& w = *s.world;
  // The start's drift, y in [30, 40]: x in [-3, 3], z in [5, 14].
  w.addBox(Vec3(-16, 30, -1), Vec3(-3, 41, 96));
  w.addBox(Vec3(3, 30, -1), Vec3(16, 41, 96));
  w.addBox(Vec3(-3, 30, -1), Vec3(3, 41, 5));
  w.addBox(Vec3(-3, 30, 14), Vec3(3, 41, 96));
  // The goal's drift, y in [-40, -30]: x in [-3, 3], z in [72, 82].
  w.addBox(Vec3(-16, -41, -1), Vec3(-3, -30, 96));
  w.addBox(Vec3(3, -41, -1), Vec3(16, -30, 96));
  w.addBox(Vec3(-3, -41, -1), Vec3(3, -30, 72));
  w.addBox(Vec3(-3, -41, 82), Vec3(3, -30, 96));
  // The cavern, x in [-12, 12], y in [-30, 30], z in [4, 90]: walls, ceiling, and a floor with
  // the shaft's mouth x, y in [-1, 1].
  w.addBox(Vec3(-16, -30, -1), Vec3(-12, 30, 96));
  w.addBox(Vec3(12, -30, -1), Vec3(16, 30, 96));
  w.addBox(Vec3(-12, -30, 90), Vec3(12, 30, 96));
  w.addBox(Vec3(-12, -30, -1), Vec3(-1, 30, 4));
  w.addBox(Vec3(1, -30, -1), Vec3(12, 30, 4));
  w.addBox(Vec3(-1, -30, -1), Vec3(1, -1, 4));
  w.addBox(Vec3(-1, 1, -1), Vec3(1, 30, 4));
  s.optimum_m = (s.goal - s.start).norm();
  return s;
}

}  // namespace rope::planner::test
