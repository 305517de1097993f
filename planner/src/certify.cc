#include "rope/planner/certify.h"

#include <cmath>

namespace rope::planner {

Certification certifySegmentByClearance(const CollisionChecker& checker, const Vec3& a,
                                        const Vec3& b, double min_clearance_m,
                                        std::size_t max_steps) {
  if (!a.allFinite() || !b.allFinite()) return Certification::kBlocked;
  const double c0 = checker.clearance_m(a);
  if (std::isnan(c0)) return Certification::kUnavailable;
  const Vec3 d = b - a;
  const double length = d.norm();
  // Walk from a: the ball of radius c around the current point is free, so [t - c, t + c] is.
  double t = 0.0;
  double c = c0;
  for (std::size_t step = 0; step < max_steps; ++step) {
    if (!(c > min_clearance_m)) return Certification::kBlocked;
    t += c;
    if (t >= length) {
      // The last ball covers b; b itself still must be free.
      return checker.clearance_m(b) > min_clearance_m ? Certification::kFree
                                                      : Certification::kBlocked;
    }
    c = checker.clearance_m(a + d * (t / length));
  }
  return Certification::kBlocked;
}

long firstUncertifiedSegment(const CollisionChecker& checker, const std::vector<Vec3>& path) {
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!checker.isFree(path[i])) return i == 0 ? 0 : static_cast<long>(i - 1);
  }
  const bool has_clearance = !path.empty() && !std::isnan(checker.clearance_m(path.front()));
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const bool ok = has_clearance
                        ? certifySegmentByClearance(checker, path[i], path[i + 1]) ==
                              Certification::kFree
                        : checker.isSegmentFree(path[i], path[i + 1]);
    if (!ok) return static_cast<long>(i);
  }
  return -1;
}

}  // namespace rope::planner
