#include "rope/planner/analytic_world.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rope::planner {
namespace {

// Segments are tested against obstacles grown by this much, so that rounding can only make the
// answer conservative, and so that every free segment also passes certifySegmentByClearance
// (whose default treats clearances below 1e-6 m as blocked).
constexpr double kPad_m = 1e-6;

bool segmentHitsBox(const Vec3& a, const Vec3& b, const Vec3& lo, const Vec3& hi) {
  const Vec3 d = b - a;
  double t0 = 0.0;
  double t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double l = lo[k] - kPad_m;
    const double h = hi[k] + kPad_m;
    if (d[k] == 0.0) {
      if (a[k] < l || a[k] > h) return false;
      continue;
    }
    double ta = (l - a[k]) / d[k];
    double tb = (h - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

AnalyticWorld::AnalyticWorld(Bounds bounds) : bounds_(bounds) {
  if (!bounds_.valid()) throw std::invalid_argument("AnalyticWorld: bounds: not valid");
}

void AnalyticWorld::addBox(const Vec3& min_m, const Vec3& max_m) {
  if (!min_m.allFinite() || !max_m.allFinite() || !(max_m.array() > min_m.array()).all()) {
    throw std::invalid_argument("AnalyticWorld::addBox: empty or non-finite box");
  }
  boxes_.push_back({min_m, max_m});
}

void AnalyticWorld::addSphere(const Vec3& center_m, double radius_m) {
  if (!center_m.allFinite() || !std::isfinite(radius_m) || radius_m <= 0.0) {
    throw std::invalid_argument("AnalyticWorld::addSphere: radius_m: must be positive and finite");
  }
  spheres_.push_back({center_m, radius_m});
}

bool AnalyticWorld::isFree(const Vec3& p) const {
  if (!bounds_.contains(p)) return false;
  for (const auto& box : boxes_) {
    if ((p.array() >= box.min_m.array()).all() && (p.array() <= box.max_m.array()).all()) {
      return false;
    }
  }
  for (const auto& s : spheres_) {
    if ((p - s.center_m).squaredNorm() <= s.radius_m * s.radius_m) return false;
  }
  return true;
}

bool AnalyticWorld::isSegmentFree(const Vec3& a, const Vec3& b) const {
  // Bounds are convex: both ends inside means the whole segment is.
  if (!isFree(a) || !isFree(b)) return false;
  for (const auto& box : boxes_) {
    if (segmentHitsBox(a, b, box.min_m, box.max_m)) return false;
  }
  const Vec3 d = b - a;
  const double dd = d.squaredNorm();
  for (const auto& s : spheres_) {
    const double t = dd > 0.0 ? std::clamp((s.center_m - a).dot(d) / dd, 0.0, 1.0) : 0.0;
    const double r = s.radius_m + kPad_m;
    if ((a + t * d - s.center_m).squaredNorm() <= r * r) return false;
  }
  return true;
}

double AnalyticWorld::clearance_m(const Vec3& p) const {
  if (!p.allFinite()) return 0.0;
  double c = std::min((p - bounds_.min_m).minCoeff(), (bounds_.max_m - p).minCoeff());
  for (const auto& box : boxes_) {
    const Vec3 outside = (box.min_m - p).cwiseMax(Vec3::Zero()).cwiseMax(p - box.max_m);
    c = std::min(c, outside.norm());
  }
  for (const auto& s : spheres_) c = std::min(c, (p - s.center_m).norm() - s.radius_m);
  return c;
}

}  // namespace rope::planner
