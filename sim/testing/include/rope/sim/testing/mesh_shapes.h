#pragma once
// Small analytic meshes for the mesh tests, wound as rope wants them (triangles facing the free
// space) unless a test turns them round.

#include "rope/sim/mesh/mesh.h"

#include <Eigen/Core>

#include <cmath>
#include <numbers>
#include <utility>

namespace rope::sim::test {

// Appends a grid of n x n quads spanning corner + s*u + t*v (s, t in [0, 1]), each split into two
// triangles wound so that u x v is their normal.
inline void addGrid(TriangleMesh& m, const Eigen::Vector3d& corner, const Eigen::Vector3d& u,
                    const Eigen::Vector3d& v, int n) {
  const int base = static_cast<int>(m.vertices.size());
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      m.vertices.push_back((corner + u * (double(i) / n) + v * (double(j) / n)).cast<float>());
    }
  }
  const auto id = [&](int i, int j) { return base + j * (n + 1) + i; };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      m.triangles.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      m.triangles.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  }
}

// The box room [lo, hi], each face an n x n grid, triangles facing inwards (the free space).
// `skip` names faces to leave out (bit k: 0 -x, 1 +x, 2 -y, 3 +y, 4 -z, 5 +z): an open room.
// Faces do not share vertices: weldVertices joins them.
inline TriangleMesh gridBoxRoom(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int n,
                                unsigned skip = 0) {
  TriangleMesh m;
  const Eigen::Vector3d d = hi - lo;
  const Eigen::Vector3d X(d.x(), 0, 0), Y(0, d.y(), 0), Z(0, 0, d.z());
  // Normal u x v must point inwards.
  if (!(skip & 1u)) addGrid(m, lo, Y, Z, n);       // -x face, normal +x
  if (!(skip & 2u)) addGrid(m, lo + X, Z, Y, n);   // +x face, normal -x
  if (!(skip & 4u)) addGrid(m, lo, Z, X, n);       // -y face, normal +y
  if (!(skip & 8u)) addGrid(m, lo + Y, X, Z, n);   // +y face, normal -y
  if (!(skip & 16u)) addGrid(m, lo, X, Y, n);      // -z face, normal +z
  if (!(skip & 32u)) addGrid(m, lo + Z, Y, X, n);  // +z face, normal -z
  return m;
}

// A tube of the given radius along +x from x = 0 to length, open at both ends, `segments`
// around and `rings` along, facing inwards. With roof_gap = {x0, x1}, the upper half (z > 0) is
// left out for x0 < x < x1 (a stretch without a roof).
inline TriangleMesh tube(double radius, double length, int segments, int rings,
                         std::pair<double, double> roof_gap = {1.0, -1.0}) {
  TriangleMesh m;
  for (int r = 0; r <= rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const double a = 2.0 * std::numbers::pi * s / segments;
      m.vertices.emplace_back(static_cast<float>(length * r / rings),
                              static_cast<float>(radius * std::cos(a)),
                              static_cast<float>(radius * std::sin(a)));
    }
  }
  const auto id = [&](int r, int s) { return r * segments + (s % segments); };
  for (int r = 0; r < rings; ++r) {
    const double xm = length * (r + 0.5) / rings;
    for (int s = 0; s < segments; ++s) {
      const double am = 2.0 * std::numbers::pi * (s + 0.5) / segments;
      if (xm > roof_gap.first && xm < roof_gap.second && std::sin(am) > 0.0) continue;
      // Inward normal: (p1 - p0) x (p2 - p0) points towards the axis.
      m.triangles.emplace_back(id(r, s), id(r + 1, s), id(r, s + 1));
      m.triangles.emplace_back(id(r, s + 1), id(r + 1, s), id(r + 1, s + 1));
    }
  }
  return m;
}

// Reverses every triangle (an inside-out export).
inline TriangleMesh flipped(TriangleMesh m) {
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

}  // namespace rope::sim::test
