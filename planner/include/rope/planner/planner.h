#pragma once
/// @file
/// The common interface of every planner (RRT-Rope, its baselines, the OMPL peers).

#include "rope/planner/collision_checker.h"
#include "rope/planner/plan_result.h"
#include "rope/planner/termination.h"

#include <string>

namespace rope::planner {

/// A single-query planner. Each owns its random engine, seeded from its options (RrtRope re-seeds
/// at the start of every solve(), so one query with one seed always gives the same path; for the
/// OMPL peers see ompl_peer.h).
class Planner {
 public:
  virtual ~Planner() = default;
  /// The --planner name ("rrt-rope", ...).
  [[nodiscard]] virtual std::string name() const = 0;
  /// Plans from start to goal on `checker`; stops when `termination` fires.
  /// Start and goal that are not finite, outside bounds() or blocked give kInvalidStart /
  /// kInvalidGoal (start is checked first).
  [[nodiscard]] virtual PlanResult solve(const CollisionChecker& checker, const Vec3& start,
                                         const Vec3& goal,
                                         const TerminationCondition& termination) = 0;
};

/// kExact when both endpoints are valid, else kInvalidStart or kInvalidGoal.
[[nodiscard]] PlannerStatus checkEndpoints(const CollisionChecker& checker, const Vec3& start,
                                           const Vec3& goal);

}  // namespace rope::planner
