#include "rope/sim/map/planning_map.h"

#include "planning_map_internal.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

// The cell lookups of the point queries, inlined into them: g++ 12 at -O3 kept them as calls
// from lowerBound and isFree, about a sixth of the samples of env2's planning benchmark.
#define ROPE_HOT_INLINE [[gnu::always_inline]] inline

// The point and segment queries the planner asks of the map.

namespace rope::sim {

using namespace planning_map_detail;  // NOLINT(google-build-using-namespace): the map's helpers

ROPE_HOT_INLINE const float* PlanningMap::blockAtKey(const Eigen::Vector3i& key) const {
  // Keys are >= 0: key >> 4 is key / kB.
  const int bx = (key.x() >> 4) - table_lo_.x(), by = (key.y() >> 4) - table_lo_.y();
  const int bz = (key.z() >> 4) - table_lo_.z();
  return distances_[bx + static_cast<std::size_t>(table_n_.x()) *
                             (by + static_cast<std::size_t>(table_n_.y()) * bz)];
}

ROPE_HOT_INLINE int PlanningMap::indexInBlock(const Eigen::Vector3i& key) {
  return localIndex(key.x() & (kB - 1), key.y() & (kB - 1), key.z() & (kB - 1));
}

ROPE_HOT_INLINE float PlanningMap::distanceAtKey(const Eigen::Vector3i& key) const {
  return blockAtKey(key)[indexInBlock(key)];
}

float PlanningMap::cellDistance_m(const octomap::OcTreeKey& key) const {
  const Eigen::Vector3i k(key[0], key[1], key[2]);
  const std::ptrdiff_t s = slot(k / kB);
  if (s < 0) return options_.unknown_is_blocked ? 0.0f : static_cast<float>(cap_m_);
  return distances_[s][localIndex(k.x() % kB, k.y() % kB, k.z() % kB)];
}

ROPE_HOT_INLINE Eigen::Vector3i PlanningMap::cellKey(const planner::Vec3& g,
                                                     Eigen::Vector3i* cell) const {
  Eigen::Vector3i c;
  for (int a = 0; a < 3; ++a) {
    c[a] = std::clamp(static_cast<int>(g[a]), pad_, dims_[a] - 1 - pad_);  // g >= 0: floor
  }
  if (cell != nullptr) *cell = c;
  return grid_key0_ + c;
}

bool PlanningMap::cellBlocked(const planner::Vec3& p) const {
  // A blocked cell's centre lies in its own box: its stored distance is 0 exactly.
  return distanceAtKey(cellKey((p - grid_min_m_) * inv_resolution_, nullptr)) <= 0.0f;
}

double PlanningMap::clearance_m(const planner::Vec3& p) const {
  return obstacleDistance_m(p) - inflation_m_;
}

double PlanningMap::clearanceAtLeast_m(const planner::Vec3& p, double enough_m) const {
  if (!p.allFinite() || !bounds_.contains(p)) return -inflation_m_;  // clearance_m's value there
  // lowerBound with floor 0 returns obstacleDistance_m or a smaller bound above its enough_m.
  return lowerBound(p, enough_m + inflation_m_, 0.0) - inflation_m_;
}

// D(p) denotes the distance from p to the union of blocked voxel boxes, and E the stored D at the
// cell centres (rounded down, and capped: E <= D at every centre, and E is 1-Lipschitz over the
// centres as the minimum of a 1-Lipschitz function and a constant). Two lower bounds, of which the
// larger is returned:
// - the cone: D is 1-Lipschitz, so D(p) >= D(c) - |p - c| >= E(c) - |p - c| for the centre c of
//   p's cell;
// - the interpolation: on the cube of the 8 centres around p, D >= r > 0 with
//   r = min(E) - half-diagonal (every point of the cube is within a half-diagonal of a corner).
//   There D is a minimum of distances to points at least r away, each of Hessian <= 1/r, so
//   D - |x|^2 / (2r) is concave and the trilinear interpolation of its corner values lies below
//   it (Jensen; trilinear weights reproduce linear functions, and are >= 0, so interpolating
//   E <= D gives less). As the interpolation of |x|^2 exceeds |x|^2 by h^2 sum_a t_a (1 - t_a),
//   D(p) >= trilinear(E)(p) - h^2 / (2r) sum_a t_a (1 - t_a).
//   This bound is continuous inside a cube and has no dip at the cell borders, where the cone
//   loses up to a half-diagonal: taut paths see a smooth wall instead of one scallop per voxel.
// Both read only centres within sqrt(3) h of c; when one of them is capped, E(c) >= cap - sqrt(3) h
// (Lipschitz), so the cone alone gives at least cap - 3 sqrt(3) h / 2: below that, both bounds are
// those of the uncapped transform.
double PlanningMap::lowerBound(const planner::Vec3& p, double enough_m, double floor_m) const {
  const Eigen::Vector3d g = (p - grid_min_m_) * inv_resolution_;  // >= 0 inside bounds_
  Eigen::Vector3i c;
  const double e =
      distanceAtKey(cellKey(g, &c));  // 0 exactly in blocked cells, >= h / 2 in the others
  if (e <= 0.0) return 0.0;
  // Both bounds are at most e + sqrt(3) h: the cone at most e, the interpolation at most its
  // largest corner, a centre within sqrt(3) h of this one (E is 1-Lipschitz).
  if (e + 2.0 * half_diagonal_m_ <= floor_m) return 0.0;
  if (e - half_diagonal_m_ > enough_m) return e - half_diagonal_m_;  // the cone's worst case
  double best = e - (g - c.cast<double>() - Eigen::Vector3d::Constant(0.5)).norm() * resolution_m_;
  if (best > enough_m) return best;
  Eigen::Vector3i l;
  Eigen::Vector3d t;
  bool inside = true;
  for (int a = 0; a < 3; ++a) {
    const double u = g[a] - 0.5;           // >= -0.5
    l[a] = static_cast<int>(u + 1.0) - 1;  // floor
    t[a] = u - l[a];
    if (l[a] < 0 || l[a] + 1 >= dims_[a]) inside = false;
  }
  // The 8 centres around p, v[dx + 2 dy + 4 dz].
  std::array<double, 8> v;
  const Eigen::Vector3i k = grid_key0_ + l;
  constexpr int kLast = kB - 1;  // a block's last cell along an axis
  if (inside && (k.x() & kLast) != kLast && (k.y() & kLast) != kLast && (k.z() & kLast) != kLast) {
    // The 8 centres lie in one block.
    const float* b = blockAtKey(k) + indexInBlock(k);
    constexpr int sy = kB, sz = kB * kB;
    v = {b[0], b[1], b[sy], b[sy + 1], b[sz], b[sz + 1], b[sz + sy], b[sz + sy + 1]};
  } else {
    cornersAround(l, v);
  }
  const double v000 = v[0], v100 = v[1], v010 = v[2], v110 = v[3];
  const double v001 = v[4], v101 = v[5], v011 = v[6], v111 = v[7];
  const double r = *std::min_element(v.begin(), v.end()) - half_diagonal_m_;
  if (r > 0.0) {
    const double x00 = v000 + t.x() * (v100 - v000), x10 = v010 + t.x() * (v110 - v010);
    const double x01 = v001 + t.x() * (v101 - v001), x11 = v011 + t.x() * (v111 - v011);
    const double y0 = x00 + t.y() * (x10 - x00), y1 = x01 + t.y() * (x11 - x01);
    const double interp = y0 + t.z() * (y1 - y0);
    const double spread = t.x() * (1 - t.x()) + t.y() * (1 - t.y()) + t.z() * (1 - t.z());
    best = std::max(best, interp - resolution_m_ * resolution_m_ / (2.0 * r) * spread);
  }
  return std::max(0.0, best);
}

// The 8 centres around a point, one at a time (they span blocks), v[dx + 2 dy + 4 dz]. Near a
// face of a map whose outside is free (pad_ 0), some lie outside the grid: each takes the value
// of its nearest grid centre, which is its mirror image across the faces it lies beyond. Every
// blocked box lies inside the grid, on the mirror's side, so none is nearer to the outside
// centre than to its mirror, and E there is a lower bound of D. Without them the bound would
// fall back to the cone within half a cell of the face, up to a half-diagonal below the
// interpolation a cell in.
void PlanningMap::cornersAround(const Eigen::Vector3i& l, std::array<double, 8>& v) const {
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3i want = l + Eigen::Vector3i(i & 1, (i >> 1) & 1, i >> 2);
    Eigen::Vector3i mirror;
    for (int a = 0; a < 3; ++a) mirror[a] = std::clamp(want[a], 0, dims_[a] - 1);
    v[i] = distanceAtKey(grid_key0_ + mirror);
  }
}

double PlanningMap::obstacleDistance_m(const planner::Vec3& p) const {
  if (!p.allFinite() || !bounds_.contains(p)) return 0.0;
  return lowerBound(p, std::numeric_limits<double>::infinity(), 0.0);
}

bool PlanningMap::isFree(const planner::Vec3& p) const {
  if (!p.allFinite() || !bounds_.contains(p)) return false;
  // The cell's verdict settles most points without reading its distance (storeVerdicts).
  const Eigen::Vector3i key = cellKey((p - grid_min_m_) * inv_resolution_, nullptr);
  const Verdict v = verdictAt(blockAtKey(key), indexInBlock(key));
  if (v != kVerdictUnsure) return v == kVerdictFree;
  return lowerBound(p, free_threshold_m_, free_threshold_m_) > free_threshold_m_;
}

// D(c) at the cell centre c is at most e / (1 - 1e-6), as storeCluster rounded it down (and to
// a float), and D is 1-Lipschitz: D(p) <= D(c) + |p - c|. Every point y closer to p than
// inflation - D(p) has D(y) < inflation, so isFree(y) is false (lowerBound <= D) and no segment
// through y is free (isSegmentFree's steps certify D > inflation along what they pass).
double PlanningMap::blockedRadius_m(const planner::Vec3& p) const {
  if (!p.allFinite() || !bounds_.contains(p)) return 0.0;
  const Eigen::Vector3d g = (p - grid_min_m_) * inv_resolution_;
  Eigen::Vector3i c;
  const double e = distanceAtKey(cellKey(g, &c));
  if (e >= static_cast<float>(cap_m_)) return 0.0;  // at the cap: no upper bound
  const double offset_m =
      (g - c.cast<double>() - Eigen::Vector3d::Constant(0.5)).norm() * resolution_m_;
  const double upper_m = e * (1.0 + 1e-5) + 1e-9 + offset_m;
  return std::max(0.0, inflation_m_ - upper_m);
}

planner::CollisionChecker::BlockedBall PlanningMap::blockedBall(const planner::Vec3& p) const {
  if (!p.allFinite() || !bounds_.contains(p)) return {p, 0.0};
  Eigen::Vector3i c;
  const double e = distanceAtKey(cellKey((p - grid_min_m_) * inv_resolution_, &c));
  if (e >= static_cast<float>(cap_m_)) return {p, 0.0};
  // blockedRadius_m at the centre, where the offset is 0 (the same bound: D(c) <= e (1 + 1e-5)).
  const planner::Vec3 centre =
      grid_min_m_ + (c.cast<double>() + Eigen::Vector3d::Constant(0.5)) * resolution_m_;
  const double radius = inflation_m_ - (e * (1.0 + 1e-5) + 1e-9);
  if (!(radius > 0.0)) return {p, 0.0};
  return {centre, radius};
}

bool PlanningMap::isSegmentFree(const planner::Vec3& a, const planner::Vec3& b) const {
  return walkSegment(a, b, nullptr);
}

planner::CollisionChecker::SegmentVerdict PlanningMap::checkSegment(const planner::Vec3& a,
                                                                    const planner::Vec3& b) const {
  SegmentVerdict v;
  double stop = 0.0;
  v.free = walkSegment(a, b, &stop);
  if (v.free || !std::isfinite(stop)) return v;
  const double length = (b - a).norm();
  const planner::Vec3 u = length > 0.0 ? planner::Vec3((b - a) / length) : planner::Vec3::Zero();
  // The walk stopped where the segment meets the inflated obstacles; a few voxels on it is
  // usually deeper inside, with a blocked radius that proves neighbouring segments blocked.
  v.located = true;
  v.blocked_at = a + stop * u;
  double deepest = blockedRadius_m(v.blocked_at);
  for (int k = 1; k <= 5; ++k) {
    const double t = stop + k * resolution_m_;
    if (t > length) break;
    const planner::Vec3 q = a + t * u;
    const double r = blockedRadius_m(q);
    if (r > deepest) {
      deepest = r;
      v.blocked_at = q;
    }
  }
  return v;
}

// The walk of isSegmentFree; when it refuses the segment for a point of it, *stop_t (if given)
// is that point's distance from a (NaN when an end is out of bounds or not finite).
bool PlanningMap::walkSegment(const planner::Vec3& a, const planner::Vec3& b,
                              double* stop_t) const {
  if (stop_t != nullptr) *stop_t = std::numeric_limits<double>::quiet_NaN();
  if (!a.allFinite() || !b.allFinite() || !bounds_.contains(a) || !bounds_.contains(b))
    return false;
  const double length = (b - a).norm();
  const planner::Vec3 u = length > 0.0 ? planner::Vec3((b - a) / length) : planner::Vec3::Zero();
  const double eps = minStep(resolution_m_);
  // Far from obstacles a cone bound is a good enough step; near them the full bound.
  const double enough = inflation_m_ + resolution_m_;
  double t = 0.0;
  while (true) {
    // Inside bounds_ (a box) like both ends.
    const double excess = lowerBound(a + t * u, enough, inflation_m_ + eps) - inflation_m_;
    if (excess <= eps) {
      if (stop_t != nullptr) *stop_t = t;
      return false;
    }
    if (t >= length) return true;
    // Every point within `excess` of a + t u keeps a clearance above the inflation.
    t = std::min(length, t + excess);
  }
}

}  // namespace rope::sim
