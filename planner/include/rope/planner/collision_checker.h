#pragma once
/// @file
/// The narrow interface through which every planner sees the world.
///
/// The planner library knows nothing of Bullet, OctoMap, PCL or GL: the simulation adapts its maps
/// to this interface, and tests use analytic worlds.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <functional>
#include <limits>

namespace rope::planner {

using Vec3 = Eigen::Vector3d;

/// Axis-aligned world bounds in metres. Samples are drawn inside; points outside are never free.
struct Bounds {
  Vec3 min_m = Vec3::Zero();
  Vec3 max_m = Vec3::Zero();

  /// True when every side is positive and every coordinate finite.
  [[nodiscard]] bool valid() const;
  /// True when p lies in the closed box (false for a NaN coordinate). Inline: every point
  /// query of a checker asks it.
  [[nodiscard]] bool contains(const Vec3& p) const {
    return (p.array() >= min_m.array()).all() && (p.array() <= max_m.array()).all();
  }
  [[nodiscard]] Vec3 size_m() const { return max_m - min_m; }
};

/// Collision checker for a point robot in R^3 (the UAV after obstacle inflation).
///
/// All methods are const and must be safe to call concurrently from several threads.
class CollisionChecker {
 public:
  virtual ~CollisionChecker() = default;

  /// World bounds; points outside are blocked.
  [[nodiscard]] virtual Bounds bounds() const = 0;

  /// Whether the point is in free space (inside bounds, not in an inflated obstacle).
  [[nodiscard]] virtual bool isFree(const Vec3& p) const = 0;

  /// Whether every point of the closed segment [a, b] is free. Implementations must be exact or
  /// conservative (never report free a segment that touches blocked space), not a sampling at a
  /// resolution.
  [[nodiscard]] virtual bool isSegmentFree(const Vec3& a, const Vec3& b) const = 0;

  /// A lower bound, in metres, on the distance from p to the nearest blocked point; 0 (or less)
  /// when p is blocked. Returns NaN when the checker offers no clearance.
  [[nodiscard]] virtual double clearance_m(const Vec3& /*p*/) const {
    return std::numeric_limits<double>::quiet_NaN();
  }

  /// clearance_m(p), or a smaller lower bound that still exceeds enough_m: what a walk needs
  /// when a step of enough_m ends it (certifySegmentByClearance), for checkers that can stop
  /// early. Never below min(clearance_m(p), enough_m), strictly above enough_m when below
  /// clearance_m(p); NaN when the checker offers no clearance. The default is clearance_m(p).
  [[nodiscard]] virtual double clearanceAtLeast_m(const Vec3& p, double /*enough_m*/) const {
    return clearance_m(p);
  }

  /// A radius r >= 0 such that every point within r of p is blocked: not free, and no free
  /// segment passes within r of p. 0 when the checker cannot say (the default) or p is free.
  /// The rope shortening uses it to prove candidate shortcuts blocked without probing them.
  [[nodiscard]] virtual double blockedRadius_m(const Vec3& /*p*/) const { return 0.0; }

  /// A ball of blocked space near p, as blockedRadius_m describes one but as large as the
  /// checker can make it: nothing within radius_m of centre is free, and no free segment passes
  /// within it; when blockedRadius_m(p) > 0 the ball holds p's own. radius_m is 0 when the
  /// checker cannot say. The default is p's own ball.
  struct BlockedBall {
    Vec3 centre = Vec3::Zero();
    double radius_m = 0.0;
  };
  [[nodiscard]] virtual BlockedBall blockedBall(const Vec3& p) const {
    return {p, blockedRadius_m(p)};
  }

  /// isSegmentFree's answer with its evidence (checkSegment).
  struct SegmentVerdict {
    bool free = false;               ///< isSegmentFree(a, b)
    bool located = false;            ///< when not free: blocked_at is set
    Vec3 blocked_at = Vec3::Zero();  ///< a point of [a, b] that isFree refuses
  };

  /// isSegmentFree(a, b), and when that is false and the checker can tell where, a point of the
  /// segment that isFree refuses (the default tells nothing). The rope shortening probes the
  /// next candidate shortcuts there first, and keeps the point as a witness when it has a
  /// blocked radius.
  [[nodiscard]] virtual SegmentVerdict checkSegment(const Vec3& a, const Vec3& b) const {
    SegmentVerdict v;
    v.free = isSegmentFree(a, b);
    return v;
  }
};

/// A checker assembled from functions, for tests and small analytic worlds.
///
/// `is_free` is required. When `segment_free` is empty, segments are checked by stepping along
/// them by `clearance` (see certifySegmentByClearance), which then must be given. When
/// `clearance` is empty, clearance_m() returns NaN. Points outside `bounds` are never free.
/// @throws std::invalid_argument if bounds are invalid, `is_free` is empty, or both
///         `segment_free` and `clearance` are empty.
class LambdaChecker final : public CollisionChecker {
 public:
  using PointFn = std::function<bool(const Vec3&)>;
  using SegmentFn = std::function<bool(const Vec3&, const Vec3&)>;
  using ClearanceFn = std::function<double(const Vec3&)>;

  LambdaChecker(Bounds bounds, PointFn is_free, SegmentFn segment_free, ClearanceFn clearance);

  [[nodiscard]] Bounds bounds() const override { return bounds_; }
  [[nodiscard]] bool isFree(const Vec3& p) const override;
  [[nodiscard]] bool isSegmentFree(const Vec3& a, const Vec3& b) const override;
  [[nodiscard]] double clearance_m(const Vec3& p) const override;

 private:
  Bounds bounds_;
  PointFn is_free_;
  SegmentFn segment_free_;
  ClearanceFn clearance_;
};

/// A view of a checker whose clearance_m is measured to the raw obstacles (before inflation by
/// the UAV radius and margin) as a checker honouring this interface: clearance_m(p) is the
/// inner clearance minus `offset_m`. Everything else is forwarded. Holds `inner` by reference.
/// @throws std::invalid_argument if offset_m is negative or not finite.
class ClearanceOffsetChecker final : public CollisionChecker {
 public:
  ClearanceOffsetChecker(const CollisionChecker& inner, double offset_m);
  [[nodiscard]] Bounds bounds() const override { return inner_.bounds(); }
  [[nodiscard]] bool isFree(const Vec3& p) const override { return inner_.isFree(p); }
  [[nodiscard]] bool isSegmentFree(const Vec3& a, const Vec3& b) const override {
    return inner_.isSegmentFree(a, b);
  }
  [[nodiscard]] double clearance_m(const Vec3& p) const override {
    return inner_.clearance_m(p) - offset_m_;
  }
  [[nodiscard]] double clearanceAtLeast_m(const Vec3& p, double enough_m) const override {
    return inner_.clearanceAtLeast_m(p, enough_m + offset_m_) - offset_m_;
  }

 private:
  const CollisionChecker& inner_;
  double offset_m_;
};

}  // namespace rope::planner
