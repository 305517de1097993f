#pragma once
// Private: forwards to a checker and counts the calls, for PlannerStats.

#include "rope/planner/collision_checker.h"

#include <cstdint>

namespace rope::planner::detail {

class CountingChecker final : public CollisionChecker {
 public:
  explicit CountingChecker(const CollisionChecker& inner) : inner_(inner) {}
  [[nodiscard]] Bounds bounds() const override { return inner_.bounds(); }
  [[nodiscard]] bool isFree(const Vec3& p) const override {
    ++point_checks;
    return inner_.isFree(p);
  }
  [[nodiscard]] bool isSegmentFree(const Vec3& a, const Vec3& b) const override {
    ++segment_checks;
    return inner_.isSegmentFree(a, b);
  }
  [[nodiscard]] SegmentVerdict checkSegment(const Vec3& a, const Vec3& b) const override {
    ++segment_checks;
    return inner_.checkSegment(a, b);
  }
  [[nodiscard]] double clearance_m(const Vec3& p) const override { return inner_.clearance_m(p); }
  [[nodiscard]] double clearanceAtLeast_m(const Vec3& p, double enough_m) const override {
    return inner_.clearanceAtLeast_m(p, enough_m);
  }
  [[nodiscard]] double blockedRadius_m(const Vec3& p) const override {
    return inner_.blockedRadius_m(p);
  }
  [[nodiscard]] BlockedBall blockedBall(const Vec3& p) const override {
    return inner_.blockedBall(p);
  }

  mutable std::uint64_t point_checks = 0;
  mutable std::uint64_t segment_checks = 0;

 private:
  const CollisionChecker& inner_;
};

}  // namespace rope::planner::detail
