#include "clearance_grid.h"

#include "rope/sim/core/errors.h"
#include "triangle_geometry.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace rope::sim {

Grid rasterise(const MeshWorld& world, double clearance_m, double cell_m, std::size_t max_cells) {
  using V3 = Eigen::Vector3d;
  // The free region: its faces are walls as much as the mesh is.
  const auto box = world.freeRegion();
  Grid g;
  g.cell = cell_m;
  g.origin = box.min() + V3::Constant(cell_m / 2.0);
  double cells = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double nk = std::max(1.0, std::ceil(box.sizes()[k] / cell_m));
    cells *= nk;
    if (!(nk < 2e9) || !(cells <= static_cast<double>(max_cells))) {
      throw InputError("", "cell_m", std::to_string(cell_m),
                       "the mesh bounds need more than " + std::to_string(max_cells) +
                           " grid cells at this cell size");
    }
    g.n[k] = static_cast<int>(nk);
  }
  g.blocked.assign(static_cast<std::size_t>(cells), 0);
  const auto& mesh = world.mesh();
  const double r2 = clearance_m * clearance_m;
  for (const auto& t : mesh.triangles) {
    const V3 a = mesh.vertices[t[0]].cast<double>();
    const V3 b = mesh.vertices[t[1]].cast<double>();
    const V3 c = mesh.vertices[t[2]].cast<double>();
    const V3 lo = a.cwiseMin(b).cwiseMin(c) - V3::Constant(clearance_m);
    const V3 hi = a.cwiseMax(b).cwiseMax(c) + V3::Constant(clearance_m);
    std::array<int, 3> i0{};
    std::array<int, 3> i1{};
    for (int k = 0; k < 3; ++k) {
      i0[k] = std::max(0, static_cast<int>(std::ceil((lo[k] - g.origin[k]) / cell_m)));
      i1[k] = std::min(g.n[k] - 1, static_cast<int>(std::floor((hi[k] - g.origin[k]) / cell_m)));
    }
    for (int z = i0[2]; z <= i1[2]; ++z) {
      for (int y = i0[1]; y <= i1[1]; ++y) {
        for (int x = i0[0]; x <= i1[0]; ++x) {
          const std::size_t i = g.index(x, y, z);
          if (g.blocked[i]) continue;
          const V3 p = g.origin + cell_m * V3(x, y, z);
          // Strictly closer than the clearance: a path may touch the clearance sphere.
          if (detail::pointTriangleDistanceSquared(p, a, b, c) < r2) g.blocked[i] = 1;
        }
      }
    }
  }
  if (world.hasRegion()) {
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (!g.blocked[i] && world.regionClearance_m(g.centre(i)) < clearance_m) g.blocked[i] = 1;
    }
  }
  return g;
}

// Greedy shortcuts: from each kept point, jump as far along the path as a sweep-free segment
// reaches (the last point if it is in sight, else a visibility boundary found by bisection).
// Consecutive input points must already be joined by sweep-free segments.
std::vector<Eigen::Vector3d> pullTaut(const MeshWorld& world,
                                      const std::vector<Eigen::Vector3d>& pts, double clearance_m) {
  using V3 = Eigen::Vector3d;
  std::vector<V3> out{pts.front()};
  std::size_t i = 0;
  const std::size_t last = pts.size() - 1;
  while (i < last) {
    std::size_t j = last;
    if (!world.sphereSweepFree(pts[i], pts[last], clearance_m)) {
      std::size_t lo = i + 1;  // in sight by construction
      std::size_t hi = last;   // not in sight
      while (hi - lo > 1) {
        const std::size_t mid = lo + (hi - lo) / 2;
        if (world.sphereSweepFree(pts[i], pts[mid], clearance_m)) {
          lo = mid;
        } else {
          hi = mid;
        }
      }
      j = lo;
    }
    out.push_back(pts[j]);
    i = j;
  }
  return out;
}

}  // namespace rope::sim
