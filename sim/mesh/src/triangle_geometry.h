#pragma once
// Exact distance primitives on triangles and segments, double precision (internal to rope::sim).
// Closest-point formulas after Ericson, "Real-Time Collision Detection", sections 5.1.5 and 5.1.9.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

namespace rope::sim::detail {

using V3 = Eigen::Vector3d;

// Closest point to p on triangle (a, b, c).
inline V3 closestPointOnTriangle(const V3& p, const V3& a, const V3& b, const V3& c) {
  const V3 ab = b - a;
  const V3 ac = c - a;
  const V3 ap = p - a;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const V3 bp = p - b;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + ab * (d1 / (d1 - d3));
  const V3 cp = p - c;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  }
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) {  // degenerate triangle: fall back to its edges
    auto onSeg = [&p](const V3& s, const V3& e) {
      const V3 d = e - s;
      const double l2 = d.squaredNorm();
      const double t = l2 > 0.0 ? std::clamp((p - s).dot(d) / l2, 0.0, 1.0) : 0.0;
      return V3(s + d * t);
    };
    V3 best = onSeg(a, b);
    for (const V3& q : {onSeg(b, c), onSeg(c, a)}) {
      if ((q - p).squaredNorm() < (best - p).squaredNorm()) best = q;
    }
    return best;
  }
  const double denom = 1.0 / sum;
  return a + ab * (vb * denom) + ac * (vc * denom);
}

inline double pointTriangleDistanceSquared(const V3& p, const V3& a, const V3& b, const V3& c) {
  return (closestPointOnTriangle(p, a, b, c) - p).squaredNorm();
}

// Squared distance between segments [p1, q1] and [p2, q2].
inline double segmentSegmentDistanceSquared(const V3& p1, const V3& q1, const V3& p2,
                                            const V3& q2) {
  constexpr double kEps = 1e-300;
  const V3 d1 = q1 - p1;
  const V3 d2 = q2 - p2;
  const V3 r = p1 - p2;
  const double a = d1.squaredNorm();
  const double e = d2.squaredNorm();
  const double f = d2.dot(r);
  double s = 0.0;
  double t = 0.0;
  if (a <= kEps && e <= kEps) return r.squaredNorm();
  if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + d1 * s) - (p2 + d2 * t)).squaredNorm();
}

// Whether segment [p, q] meets triangle (a, b, c) (closed), double precision.
inline bool segmentIntersectsTriangle(const V3& p, const V3& q, const V3& a, const V3& b,
                                      const V3& c) {
  const V3 n = (b - a).cross(c - a);
  const double dp = n.dot(p - a);
  const double dq = n.dot(q - a);
  if ((dp > 0.0 && dq > 0.0) || (dp < 0.0 && dq < 0.0)) return false;
  if (dp == dq) return false;  // parallel to the plane (coplanar contact is caught by edge tests)
  const V3 x = p + (q - p) * (dp / (dp - dq));
  // x on the plane: inside if on the same side of every edge.
  const double s0 = (b - a).cross(x - a).dot(n);
  const double s1 = (c - b).cross(x - b).dot(n);
  const double s2 = (a - c).cross(x - c).dot(n);
  return s0 >= 0.0 && s1 >= 0.0 && s2 >= 0.0;
}

// Exact squared distance between segment [p, q] and triangle (a, b, c).
inline double segmentTriangleDistanceSquared(const V3& p, const V3& q, const V3& a, const V3& b,
                                             const V3& c) {
  if (segmentIntersectsTriangle(p, q, a, b, c)) return 0.0;
  double d =
      std::min(pointTriangleDistanceSquared(p, a, b, c), pointTriangleDistanceSquared(q, a, b, c));
  d = std::min(d, segmentSegmentDistanceSquared(p, q, a, b));
  d = std::min(d, segmentSegmentDistanceSquared(p, q, b, c));
  d = std::min(d, segmentSegmentDistanceSquared(p, q, c, a));
  return d;
}

}  // namespace rope::sim::detail
