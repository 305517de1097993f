#pragma once
// Small hand-made meshes for the sim tests.

#include "rope/sim/mesh/mesh.h"

#include <Eigen/Core>

#include <utility>

namespace rope::sim {

// Faces of addBox, for its `faces` mask.
enum BoxFace : unsigned {
  kBoxZLo = 1U << 0,
  kBoxZHi = 1U << 1,
  kBoxYLo = 1U << 2,
  kBoxYHi = 1U << 3,
  kBoxXLo = 1U << 4,
  kBoxXHi = 1U << 5,
  kBoxAllFaces = 0x3FU
};

// A box [lo, hi] whose triangles face `towards` (inwards for a room, outwards for a pillar);
// only the faces in `faces` (an open box without them).
inline void addBox(TriangleMesh& m, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                   bool inwards, unsigned faces = kBoxAllFaces) {
  const int base = static_cast<int>(m.vertices.size());
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(),
                            (i & 4) ? hi.z() : lo.z());
  }
  const int quads[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
  const Eigen::Vector3d centre = (lo + hi) / 2.0;
  for (int k = 0; k < 6; ++k) {
    if ((faces & (1U << k)) == 0) continue;
    const auto& f = quads[k];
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

// A U-shaped drift with a tunnel through the rock between its arms, as open meshes have: a
// 12 x 8 x 4 m room, and in it the rock between the arms (x in [2, 10], y < 5) as a box with no end
// faces, a 5 x 4 m tunnel along x open into both arms. The tunnel's inside is not free space (the
// winding number is about 0.15 at its middle), yet no triangle stands in the way through it.
inline TriangleMesh uDriftWithATunnel() {
  TriangleMesh m;
  addBox(m, {0, 0, 0}, {12, 8, 4}, true);
  addBox(m, {2, 0.02, 0.02}, {10, 5, 3.98}, false, kBoxAllFaces & ~(kBoxXLo | kBoxXHi));
  return m;
}

}  // namespace rope::sim
