// The rope shortener's corner refinement and corner sliding (ShortenOptions::refine_corners,
// ShortenOptions::slide_corners).

#include "shortener.h"

#include <algorithm>
#include <cmath>

namespace rope::planner::detail {

// Cuts each remaining corner by the largest free chord among fractions 1/2, 1/4, ... of the
// shorter neighbouring segment.
bool Shortener::refineCorners() {
  bool improved = false;
  for (std::size_t k = 1; k + 1 < path_.size(); ++k) {
    if (tick()) return improved;
    const Vec3 prev = path_[k - 1].p;
    const Vec3 cur = path_[k].p;
    const Vec3 next = path_[k + 1].p;
    const double s1 = (cur - prev).norm();
    const double s2 = (next - cur).norm();
    if (len_[k + 1] - len_[k - 1] - (next - prev).norm() <= opt_.min_gain_m) continue;
    const double s = std::min(s1, s2);
    if (opt_.slide_corners && slideCorner(k, prev, cur, next, s)) {
      improved = true;
      continue;
    }
    for (double f = 0.5; f * s > 1e-4 && !stopped(); f *= 0.5) {
      const Vec3 u = cur + (prev - cur) * (f * s / s1);
      const Vec3 w = cur + (next - cur) * (f * s / s2);
      const double gain = (u - cur).norm() + (w - cur).norm() - (w - u).norm();
      if (gain <= opt_.min_gain_m) break;
      if (chainFree(prev, {u, w}, next)) {
        if (!takeNodes(3)) return improved;
        splice(k - 1, k + 1, {u, w});
        ++k;  // the new w is at k + 1; continue after it
        improved = true;
        break;
      }
    }
  }
  return improved;
}

// Moves corner k along the obstacle: down the gradient of |x - prev| + |x - next| with the
// component into the obstacle (along the clearance gradient) removed, by the largest of
// s/2, s/4, ... that keeps both segments free and shortens the path. A corner held on an
// obstacle's edge can so slide along the edge, which shortcuts between nodes cannot do.
bool Shortener::slideCorner(std::size_t k, const Vec3& prev, const Vec3& cur, const Vec3& next,
                            double s) {
  const double c0 = checker_.clearance_m(cur);
  if (std::isnan(c0)) return false;
  const Vec3 g = (cur - prev).normalized() + (cur - next).normalized();
  const double h = std::min(0.1, 0.25 * s);
  Vec3 n;
  for (int a = 0; a < 3; ++a) {
    const Vec3 e = Vec3::Unit(a) * h;
    n[a] = checker_.clearance_m(cur + e) - checker_.clearance_m(cur - e);
  }
  Vec3 d = -g;
  if (n.norm() > 1e-12) {
    n.normalize();
    const double into = d.dot(n);
    if (into < 0.0) d -= into * n;
  }
  if (d.norm() < 1e-9) return false;
  d.normalize();
  const double f0 = (cur - prev).norm() + (next - cur).norm();
  for (double step = 0.5 * s; step > 1e-4 && !stopped(); step *= 0.5) {
    const Vec3 x = cur + step * d;
    if ((x - prev).norm() + (next - x).norm() >= f0 - opt_.min_gain_m) continue;
    if (chainFree(prev, {x}, next)) {
      if (!takeNodes(2)) return false;
      splice(k - 1, k + 1, {x});
      return true;
    }
  }
  return false;
}

}  // namespace rope::planner::detail
