#pragma once
// A plain 3-D RealVectorStateSpace seen as the planner library's CollisionChecker (internal to
// rope::planner_ompl), so that RRTRope reuses the library's taut step (ShortenOptions::
// taut_corners) and escape test (escape_gate.h) on such spaces instead of rewriting them.
//
// isFree(p) is the state's validity (SpaceInformation::isValid) inside the space's bounds;
// isSegmentFree(a, b) is both ends free and the SpaceInformation's checkMotion(a, b) (OMPL's
// DiscreteMotionValidator reproduced by MotionChecker, any other validator called), so "free"
// means what PathGeometric::check() will ask. clearance_m(p) is the validity checker's
// clearance() capped by the distance to the bounds, when its specs say that is exact or a lower
// bound (StateValidityCheckerSpecs::EXACT, BOUNDED_APPROXIMATE), else NaN (no clearance).
//
// Unlike the interface asks, it is not safe to call from several threads (its scratch states
// and motion checker are shared): the library's shortening and escape test call it from the
// planner's own thread only.

#include "motion_chain.h"

#include "rope/planner/collision_checker.h"

#include <ompl/base/SpaceInformation.h>

#include <cstdint>
#include <vector>

namespace rope::geometric::detail {

// Whether `si`'s space is a plain RealVectorStateSpace of dimension 3 (not a subclass): the
// spaces the planner library's checker interface can describe.
[[nodiscard]] bool isPlainR3(const ompl::base::SpaceInformation& si);

class SpaceChecker final : public rope::planner::CollisionChecker {
 public:
  // @pre isPlainR3(si); si is set up.
  explicit SpaceChecker(const ompl::base::SpaceInformation& si);
  ~SpaceChecker() override;
  SpaceChecker(const SpaceChecker&) = delete;
  SpaceChecker& operator=(const SpaceChecker&) = delete;

  [[nodiscard]] rope::planner::Bounds bounds() const override { return bounds_; }
  [[nodiscard]] bool isFree(const rope::planner::Vec3& p) const override;
  [[nodiscard]] bool isSegmentFree(const rope::planner::Vec3& a,
                                   const rope::planner::Vec3& b) const override;
  [[nodiscard]] double clearance_m(const rope::planner::Vec3& p) const override;

  // Whether clearance_m answers (see file comment).
  [[nodiscard]] bool hasClearance() const { return has_clearance_; }
  // Motions checked through isSegmentFree.
  [[nodiscard]] std::uint64_t motionChecks() const { return motion_checks_; }

  [[nodiscard]] static rope::planner::Vec3 toVec(const ompl::base::State* s);
  static void set(ompl::base::State* s, const rope::planner::Vec3& p);

 private:
  const ompl::base::SpaceInformation& si_;
  rope::planner::Bounds bounds_;
  bool has_clearance_ = false;
  mutable MotionChecker checker_;
  ompl::base::State* a_;  // scratch states of the queries
  ompl::base::State* b_;
  mutable std::uint64_t motion_checks_ = 0;
};

}  // namespace rope::geometric::detail
