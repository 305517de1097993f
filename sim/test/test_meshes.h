#pragma once
// Small hand-made meshes for the sim tests.

#include "rope/sim/mesh.h"

#include <Eigen/Core>

#include <utility>

namespace rope::sim {

// A box [lo, hi] whose triangles face `towards` (inwards for a room, outwards for a pillar).
inline void addBox(TriangleMesh& m, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, bool inwards) {
  const int base = static_cast<int>(m.vertices.size());
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(),
                            (i & 4) ? hi.z() : lo.z());
  }
  const int faces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
  const Eigen::Vector3d centre = (lo + hi) / 2.0;
  for (const auto& f : faces) {
    for (const auto& t : {Eigen::Vector3i(f[0], f[1], f[2]), Eigen::Vector3i(f[0], f[2], f[3])}) {
      Eigen::Vector3i tri = t + Eigen::Vector3i::Constant(base);
      const Eigen::Vector3d a = m.vertices[tri[0]].cast<double>();
      const Eigen::Vector3d b = m.vertices[tri[1]].cast<double>();
      const Eigen::Vector3d c = m.vertices[tri[2]].cast<double>();
      const bool faces_centre = (b - a).cross(c - a).dot(centre - (a + b + c) / 3.0) > 0.0;
      if (faces_centre != inwards) std::swap(tri[1], tri[2]);
      m.triangles.push_back(tri);
    }
  }
}

}  // namespace rope::sim
