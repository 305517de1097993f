#pragma once
/// @file
/// An analytic world of axis-aligned boxes and spheres, with exact segment tests and exact
/// clearance. The oracle for planner tests.

#include "rope/planner/collision_checker.h"

#include <vector>

namespace rope::planner {

/// Free space = bounds minus closed obstacles (boxes and balls). Exact: isSegmentFree is a
/// segment/box slab test and a segment/ball distance test; clearance_m is the exact Euclidean
/// distance to the nearest obstacle or to the bounds' faces. Segments passing closer than 1e-6 m
/// to an obstacle count as blocked (conservative, and consistent with certify.h's default).
class AnalyticWorld final : public CollisionChecker {
 public:
  /// @throws std::invalid_argument if bounds are not valid().
  explicit AnalyticWorld(Bounds bounds);

  /// Adds the closed box [min_m, max_m]. @throws std::invalid_argument if not finite or empty.
  void addBox(const Vec3& min_m, const Vec3& max_m);
  /// Adds the closed ball. @throws std::invalid_argument if not finite or radius_m <= 0.
  void addSphere(const Vec3& center_m, double radius_m);

  [[nodiscard]] Bounds bounds() const override { return bounds_; }
  [[nodiscard]] bool isFree(const Vec3& p) const override;
  [[nodiscard]] bool isSegmentFree(const Vec3& a, const Vec3& b) const override;
  [[nodiscard]] double clearance_m(const Vec3& p) const override;

 private:
  struct Box {
    Vec3 min_m;
    Vec3 max_m;
  };
  struct Sphere {
    Vec3 center_m;
    double radius_m;
  };
  Bounds bounds_;
  std::vector<Box> boxes_;
  std::vector<Sphere> spheres_;
};

}  // namespace rope::planner
