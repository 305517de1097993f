#include "triangle_bvh.h"

#include "triangle_geometry.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

namespace rope::sim::detail {
namespace {

constexpr int kLeafSize = 4;

double boxDistanceSquared(const V3& p, const V3& lo, const V3& hi) {
  double d = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double e = std::max({lo[k] - p[k], 0.0, p[k] - hi[k]});
    d += e * e;
  }
  return d;
}

// Whether segment [a, b] meets the box [lo - r, hi + r] (slab test).
bool segmentMeetsInflatedBox(const V3& a, const V3& b, const V3& lo, const V3& hi, double r) {
  double t0 = 0.0;
  double t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double l = lo[k] - r;
    const double h = hi[k] + r;
    const double d = b[k] - a[k];
    if (std::abs(d) < 1e-300) {
      if (a[k] < l || a[k] > h) return false;
      continue;
    }
    double ta = (l - a[k]) / d;
    double tb = (h - a[k]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

TriangleBvh::TriangleBvh(const TriangleMesh& mesh) {
  const auto n = mesh.triangles.size();
  tris_.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& t = mesh.triangles[i];
    tris_.push_back({mesh.vertices[t[0]].cast<double>(), mesh.vertices[t[1]].cast<double>(),
                     mesh.vertices[t[2]].cast<double>(), static_cast<int>(i)});
  }
  std::vector<V3> centre(n);
  for (std::size_t i = 0; i < n; ++i) centre[i] = (tris_[i].a + tris_[i].b + tris_[i].c) / 3.0;
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);

  nodes_.reserve(n > 0 ? 2 * n / kLeafSize + 2 : 1);
  struct Job {
    int node, begin, end;
  };
  std::vector<Job> jobs;
  nodes_.push_back({});
  jobs.push_back({0, 0, static_cast<int>(n)});
  while (!jobs.empty()) {
    const Job job = jobs.back();
    jobs.pop_back();
    V3 lo = V3::Constant(std::numeric_limits<double>::infinity());
    V3 hi = -lo;
    V3 clo = lo;
    V3 chi = hi;
    for (int i = job.begin; i < job.end; ++i) {
      const Tri& t = tris_[order[i]];
      lo = lo.cwiseMin(t.a).cwiseMin(t.b).cwiseMin(t.c);
      hi = hi.cwiseMax(t.a).cwiseMax(t.b).cwiseMax(t.c);
      clo = clo.cwiseMin(centre[order[i]]);
      chi = chi.cwiseMax(centre[order[i]]);
    }
    nodes_[job.node].lo = lo;
    nodes_[job.node].hi = hi;
    if (job.end - job.begin <= kLeafSize) {
      nodes_[job.node].left = job.begin;
      nodes_[job.node].count = job.end - job.begin;
      continue;
    }
    int axis = 0;
    const V3 ext = chi - clo;
    if (ext[1] > ext[axis]) axis = 1;
    if (ext[2] > ext[axis]) axis = 2;
    const int mid = (job.begin + job.end) / 2;
    std::nth_element(order.begin() + job.begin, order.begin() + mid, order.begin() + job.end,
                     [&](int x, int y) {
                       if (centre[x][axis] != centre[y][axis]) {
                         return centre[x][axis] < centre[y][axis];
                       }
                       return x < y;
                     });
    const int left = static_cast<int>(nodes_.size());
    nodes_.push_back({});
    nodes_.push_back({});
    nodes_[job.node].left = left;
    nodes_[job.node].count = 0;
    jobs.push_back({left, job.begin, mid});
    jobs.push_back({left + 1, mid, job.end});
  }
  std::vector<Tri> sorted;
  sorted.reserve(n);
  for (int i : order) sorted.push_back(tris_[i]);
  tris_ = std::move(sorted);
}

TriangleBvh::Nearest TriangleBvh::nearest(const V3& p, double max_distance_m) const {
  Nearest best{max_distance_m, -1};
  if (tris_.empty()) return best;
  double best2 = std::isfinite(max_distance_m) ? max_distance_m * max_distance_m
                                               : std::numeric_limits<double>::infinity();
  std::array<std::pair<int, double>, 128> stack;
  int top = 0;
  stack[top++] = {0, boxDistanceSquared(p, nodes_[0].lo, nodes_[0].hi)};
  while (top > 0) {
    const auto [ni, d2] = stack[--top];
    if (d2 >= best2) continue;
    const Node& node = nodes_[ni];
    if (node.count > 0) {
      for (int i = node.left; i < node.left + node.count; ++i) {
        const Tri& t = tris_[i];
        const double e2 = pointTriangleDistanceSquared(p, t.a, t.b, t.c);
        if (e2 < best2) {
          best2 = e2;
          best.triangle = t.index;
        }
      }
      continue;
    }
    const int l = node.left;
    double dl = boxDistanceSquared(p, nodes_[l].lo, nodes_[l].hi);
    double dr = boxDistanceSquared(p, nodes_[l + 1].lo, nodes_[l + 1].hi);
    // Push the farther child first so the nearer one is visited first.
    if (dl < dr) {
      if (dr < best2) stack[top++] = {l + 1, dr};
      if (dl < best2) stack[top++] = {l, dl};
    } else {
      if (dl < best2) stack[top++] = {l, dl};
      if (dr < best2) stack[top++] = {l + 1, dr};
    }
  }
  if (best.triangle >= 0) best.distance_m = std::sqrt(best2);
  return best;
}

double TriangleBvh::segmentDistance(const V3& a, const V3& b, double max_distance_m) const {
  double best = max_distance_m;
  if (tris_.empty()) return best;
  std::array<int, 128> stack;
  int top = 0;
  stack[top++] = 0;
  const bool finite = std::isfinite(max_distance_m);
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (std::isfinite(best) || finite) {
      if (!segmentMeetsInflatedBox(a, b, node.lo, node.hi, best)) continue;
    }
    if (node.count > 0) {
      for (int i = node.left; i < node.left + node.count; ++i) {
        const Tri& t = tris_[i];
        const double e = std::sqrt(segmentTriangleDistanceSquared(a, b, t.a, t.b, t.c));
        best = std::min(best, e);
      }
      continue;
    }
    // Visit the child nearer to the segment's midpoint first.
    const V3 m = 0.5 * (a + b);
    const int l = node.left;
    const double dl = boxDistanceSquared(m, nodes_[l].lo, nodes_[l].hi);
    const double dr = boxDistanceSquared(m, nodes_[l + 1].lo, nodes_[l + 1].hi);
    if (dl < dr) {
      stack[top++] = l + 1;
      stack[top++] = l;
    } else {
      stack[top++] = l;
      stack[top++] = l + 1;
    }
  }
  return best;
}

bool TriangleBvh::segmentTouches(const V3& a, const V3& b, double radius_m) const {
  if (tris_.empty()) return false;
  const double r2 = radius_m * radius_m;
  std::array<int, 128> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (!segmentMeetsInflatedBox(a, b, node.lo, node.hi, radius_m)) continue;
    if (node.count > 0) {
      for (int i = node.left; i < node.left + node.count; ++i) {
        const Tri& t = tris_[i];
        if (segmentTriangleDistanceSquared(a, b, t.a, t.b, t.c) <= r2) return true;
      }
      continue;
    }
    stack[top++] = node.left;
    stack[top++] = node.left + 1;
  }
  return false;
}

}  // namespace rope::sim::detail
