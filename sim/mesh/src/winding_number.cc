#include "rope/sim/mesh/winding_number.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace rope::sim {
namespace {

using V3 = Eigen::Vector3d;
constexpr int kLeafSize = 8;
constexpr double kInv4Pi = 0.25 / std::numbers::pi;

}  // namespace

double solidAngle(const V3& a, const V3& b, const V3& c, const V3& p) {
  const V3 u = a - p, v = b - p, w = c - p;
  const double lu = u.norm(), lv = v.norm(), lw = w.norm();
  const double det = u.dot(v.cross(w));
  const double den = lu * lv * lw + u.dot(v) * lw + u.dot(w) * lv + v.dot(w) * lu;
  if (det == 0.0 && den == 0.0) return 0.0;
  return 2.0 * std::atan2(det, den);
}

double windingNumberExact(const TriangleMesh& mesh, const V3& p) {
  double sum = 0.0;
  for (const auto& t : mesh.triangles) {
    sum += solidAngle(mesh.vertices[t[0]].cast<double>(), mesh.vertices[t[1]].cast<double>(),
                      mesh.vertices[t[2]].cast<double>(), p);
  }
  return -sum * kInv4Pi;
}

FastWindingNumber::FastWindingNumber(const TriangleMesh& mesh, double accuracy) : beta_(accuracy) {
  if (!(accuracy > 1.0) || !std::isfinite(accuracy)) {
    throw std::invalid_argument("FastWindingNumber: accuracy must be a finite number > 1");
  }
  const std::size_t n = mesh.triangles.size();
  std::vector<Tri> input;
  input.reserve(n);
  for (const auto& t : mesh.triangles) {
    input.push_back({mesh.vertices[t[0]].cast<double>(), mesh.vertices[t[1]].cast<double>(),
                     mesh.vertices[t[2]].cast<double>()});
  }
  std::vector<V3> centroid(n);
  std::vector<V3> area_normal(n);  // 0.5 (b-a)x(c-a): area times unit normal
  std::vector<double> area(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Tri& t = input[i];
    centroid[i] = (t.a + t.b + t.c) / 3.0;
    area_normal[i] = 0.5 * (t.b - t.a).cross(t.c - t.a);
    area[i] = area_normal[i].norm();
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);

  struct Job {
    int node, begin, end;
  };
  nodes_.reserve(n > 0 ? 2 * n / 4 + 2 : 1);
  nodes_.emplace_back();
  std::vector<Job> jobs{{0, 0, static_cast<int>(n)}};
  while (!jobs.empty()) {
    const Job job = jobs.back();
    jobs.pop_back();
    // Moments of the node about its area-weighted centroid.
    double total_area = 0.0;
    V3 weighted = V3::Zero();
    V3 lo = V3::Constant(std::numeric_limits<double>::infinity());
    V3 hi = -lo;
    for (int i = job.begin; i < job.end; ++i) {
      const int t = order[i];
      total_area += area[t];
      weighted += area[t] * centroid[t];
      lo = lo.cwiseMin(centroid[t]);
      hi = hi.cwiseMax(centroid[t]);
    }
    Node node;
    node.centre = total_area > 0.0 ? V3(weighted / total_area) : V3(0.5 * (lo + hi));
    double radius2 = 0.0;
    for (int i = job.begin; i < job.end; ++i) {
      const int t = order[i];
      node.normal += area_normal[t];
      node.second += (centroid[t] - node.centre) * area_normal[t].transpose();
      for (const V3* v : {&input[t].a, &input[t].b, &input[t].c}) {
        radius2 = std::max(radius2, (*v - node.centre).squaredNorm());
      }
    }
    node.radius = std::sqrt(radius2);
    const int count = job.end - job.begin;
    if (count <= kLeafSize) {
      node.left = job.begin;
      node.count = count;
      nodes_[job.node] = node;
      continue;
    }
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const int mid = job.begin + count / 2;
    std::nth_element(order.begin() + job.begin, order.begin() + mid, order.begin() + job.end,
                     [&](int x, int y) { return centroid[x][axis] < centroid[y][axis]; });
    node.left = static_cast<std::int32_t>(nodes_.size());
    node.count = 0;
    nodes_[job.node] = node;
    nodes_.emplace_back();
    nodes_.emplace_back();
    jobs.push_back({node.left, job.begin, mid});
    jobs.push_back({node.left + 1, mid, job.end});
  }
  tris_.reserve(n);
  for (const int t : order) tris_.push_back(input[t]);
}

double FastWindingNumber::operator()(const V3& p) const {
  if (tris_.empty()) return 0.0;
  double sum = 0.0;  // of solid angles, standard sign (positive seen from the back)
  std::array<std::int32_t, 128> stack{};
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    const V3 r = node.centre - p;
    const double d2 = r.squaredNorm();
    if (d2 > beta_ * beta_ * node.radius * node.radius) {
      // Barill et al. eq. 10 to second order: the area-weighted normal through the gradient of
      // the Green's function, and its first moment through the Hessian.
      const double d = std::sqrt(d2);
      const double inv3 = 1.0 / (d2 * d);
      const double inv5 = inv3 / d2;
      sum += node.normal.dot(r) * inv3 + node.second.trace() * inv3 -
             3.0 * r.dot(node.second * r) * inv5;
      continue;
    }
    if (node.count > 0) {
      for (int i = node.left; i < node.left + node.count; ++i) {
        sum += solidAngle(tris_[i].a, tris_[i].b, tris_[i].c, p);
      }
      continue;
    }
    stack[top++] = node.left;
    stack[top++] = node.left + 1;
  }
  return -sum * kInv4Pi;
}

}  // namespace rope::sim
