#pragma once
// Box worlds on OMPL's own state spaces, shared by the RRTRope tests, rope_bench_ompl and the
// demo: RealVectorStateSpace in 2-D and 3-D (a point), SE2StateSpace (a rod) and
// SE3StateSpace (a rigid box), with axis-aligned box obstacles. A rigid body is valid when every
// one of its sample points (corners and points along its edges, every 0.1 at most) is inside
// the bounds and outside every obstacle, which is what OMPL's demos check through a collision
// library; here the checker is exact for the sample points and needs nothing but OMPL.

#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace rope::geometric::worlds {

struct Box {
  Eigen::Vector3d min;
  Eigen::Vector3d max;
  [[nodiscard]] bool contains(const Eigen::Vector3d& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
};

// The 3-D world: a 10 m cube crossed by three walls (x = 2.5, 5, 7.5, 0.4 thick), each with a
// 2.4 x 2.4 window at a different place, and two pillars; start and goal at opposite corners.
inline std::vector<Box> walls3d() {
  std::vector<Box> boxes;
  auto wall = [&](double x, double wy, double wz) {
    const double t = 0.2;
    const double h = 1.2;
    // The wall minus the window [wy-h, wy+h] x [wz-h, wz+h], as four boxes.
    boxes.push_back({{x - t, 0, 0}, {x + t, wy - h, 10}});
    boxes.push_back({{x - t, wy + h, 0}, {x + t, 10, 10}});
    boxes.push_back({{x - t, wy - h, 0}, {x + t, wy + h, wz - h}});
    boxes.push_back({{x - t, wy - h, wz + h}, {x + t, wy + h, 10}});
  };
  wall(2.5, 7.5, 2.5);
  wall(5.0, 2.5, 7.5);
  wall(7.5, 7.0, 6.0);
  boxes.push_back({{3.3, 4.0, 0}, {4.2, 5.0, 10}});
  boxes.push_back({{5.8, 4.5, 2.0}, {6.7, 5.5, 10}});
  return boxes;
}

// The 2-D world: the plane z = 0 of a 10 m square with three walls with gaps and a block.
inline std::vector<Box> walls2d() {
  return {{{2.3, 0, -1}, {2.7, 7.5, 1}},
          {{4.8, 2.5, -1}, {5.2, 10, 1}},
          {{7.3, 0, -1}, {7.7, 6.0, 1}},
          {{7.3, 7.5, -1}, {7.7, 10, 1}},
          {{3.4, 8.2, -1}, {4.2, 9.0, 1}}};
}

inline bool blocked(const std::vector<Box>& boxes, const Eigen::Vector3d& p) {
  for (const Box& b : boxes) {
    if (b.contains(p)) return true;
  }
  return false;
}

inline bool inside(const Eigen::Vector3d& p, double hi, int dims) {
  for (int k = 0; k < dims; ++k) {
    if (p[k] < 0.0 || p[k] > hi) return false;
  }
  return true;
}

// Sample points of a box body with half extents h: corners, and points along the edges every
// 0.1 at most.
inline std::vector<Eigen::Vector3d> bodyPoints(const Eigen::Vector3d& h) {
  std::vector<Eigen::Vector3d> pts;
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3;
    const int b = (axis + 2) % 3;
    const int n = std::max(1, static_cast<int>(std::ceil(2.0 * h[axis] / 0.1)));
    for (int sa : {-1, 1}) {
      for (int sb : {-1, 1}) {
        for (int k = 0; k <= n; ++k) {
          Eigen::Vector3d p;
          p[axis] = -h[axis] + 2.0 * h[axis] * k / n;
          p[a] = sa * h[a];
          p[b] = sb * h[b];
          pts.push_back(p);
        }
      }
    }
  }
  return pts;
}

// A planning problem: the SimpleSetup (space, checker, start, goal) and its name.
struct Problem {
  std::string name;
  std::shared_ptr<ompl::geometric::SimpleSetup> setup;
};

inline bool isProblem(const std::string& name) {
  return name == "point2d" || name == "point3d" || name == "se2" || name == "se3";
}

// "point2d", "point3d", "se2" (a 1 m rod), "se3" (a 0.6 x 0.24 x 0.24 box).
// The validity-checking resolution is 0.2% of the space's extent (at most ~4 cm).
inline Problem makeProblem(const std::string& name) {
  namespace ob = ompl::base;
  if (name == "point2d" || name == "point3d") {
    const unsigned dims = name == "point2d" ? 2 : 3;
    auto space = std::make_shared<ob::RealVectorStateSpace>(dims);
    space->setBounds(0.0, 10.0);
    auto ss = std::make_shared<ompl::geometric::SimpleSetup>(space);
    const auto boxes = dims == 2 ? walls2d() : walls3d();
    ss->setStateValidityChecker([boxes, dims](const ob::State* s) {
      const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
      const Eigen::Vector3d p(r->values[0], r->values[1], dims == 3 ? r->values[2] : 0.0);
      return inside(p, 10.0, static_cast<int>(dims)) && !blocked(boxes, p);
    });
    ob::ScopedState<> start(space);
    ob::ScopedState<> goal(space);
    for (unsigned k = 0; k < dims; ++k) {
      start[k] = 0.5;
      goal[k] = 9.5;
    }
    ss->setStartAndGoalStates(start, goal);
    ss->getSpaceInformation()->setStateValidityCheckingResolution(0.002);
    return {name, ss};
  }
  if (name == "se2") {
    auto space = std::make_shared<ob::SE2StateSpace>();
    ob::RealVectorBounds b(2);
    b.setLow(0.0);
    b.setHigh(10.0);
    space->setBounds(b);
    auto ss = std::make_shared<ompl::geometric::SimpleSetup>(space);
    const auto boxes = walls2d();
    const auto pts = bodyPoints({0.5, 0.0, 0.0});
    ss->setStateValidityChecker([boxes, pts](const ob::State* s) {
      const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
      const Eigen::Rotation2Dd rot(se2->getYaw());
      for (const auto& q : pts) {
        const Eigen::Vector2d xy = rot * q.head<2>() + Eigen::Vector2d(se2->getX(), se2->getY());
        const Eigen::Vector3d p(xy.x(), xy.y(), 0.0);
        if (!inside(p, 10.0, 2) || blocked(boxes, p)) return false;
      }
      return true;
    });
    ob::ScopedState<ob::SE2StateSpace> start(space);
    ob::ScopedState<ob::SE2StateSpace> goal(space);
    start->setXY(1.0, 1.0);
    start->setYaw(0.0);
    goal->setXY(9.0, 9.0);
    goal->setYaw(M_PI / 2.0);
    ss->setStartAndGoalStates(start, goal);
    ss->getSpaceInformation()->setStateValidityCheckingResolution(0.002);
    return {name, ss};
  }
  if (name == "se3") {
    auto space = std::make_shared<ob::SE3StateSpace>();
    ob::RealVectorBounds b(3);
    b.setLow(0.0);
    b.setHigh(10.0);
    space->setBounds(b);
    auto ss = std::make_shared<ompl::geometric::SimpleSetup>(space);
    const auto boxes = walls3d();
    const auto pts = bodyPoints({0.3, 0.12, 0.12});
    ss->setStateValidityChecker([boxes, pts](const ob::State* s) {
      const auto* se3 = s->as<ob::SE3StateSpace::StateType>();
      const auto& r = se3->rotation();
      const Eigen::Quaterniond rot(r.w, r.x, r.y, r.z);
      const Eigen::Vector3d t(se3->getX(), se3->getY(), se3->getZ());
      for (const auto& q : pts) {
        const Eigen::Vector3d p = rot * q + t;
        if (!inside(p, 10.0, 3) || blocked(boxes, p)) return false;
      }
      return true;
    });
    ob::ScopedState<ob::SE3StateSpace> start(space);
    ob::ScopedState<ob::SE3StateSpace> goal(space);
    start->setXYZ(1.0, 1.0, 1.0);
    start->rotation().setIdentity();
    goal->setXYZ(9.0, 9.0, 9.0);
    goal->rotation().setAxisAngle(0.0, 0.0, 1.0, M_PI / 2.0);
    ss->setStartAndGoalStates(start, goal);
    ss->getSpaceInformation()->setStateValidityCheckingResolution(0.002);
    return {name, ss};
  }
  throw std::invalid_argument("box world: unknown problem '" + name +
                              "' (known: point2d, point3d, se2, se3)");
}

}  // namespace rope::geometric::worlds
