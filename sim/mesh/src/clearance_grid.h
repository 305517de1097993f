#pragma once
// A cubic grid over a mesh's bounds whose cells are usable where the exact distance from their
// centre to the mesh is at least a clearance (internal to rope::sim: shared by the ground-truth
// shortest paths and the scenario proposal).

#include "rope/sim/mesh/mesh_world.h"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rope::sim {

struct Grid {
  Eigen::Vector3d origin;  // centre of cell (0,0,0)
  double cell = 0.0;
  std::array<int, 3> n{};
  std::vector<std::uint8_t> blocked;  // 1 where the centre is closer than the clearance

  [[nodiscard]] std::size_t size() const { return blocked.size(); }
  [[nodiscard]] std::size_t index(int x, int y, int z) const {
    return static_cast<std::size_t>(x) +
           static_cast<std::size_t>(n[0]) *
               (static_cast<std::size_t>(y) +
                static_cast<std::size_t>(n[1]) * static_cast<std::size_t>(z));
  }
  [[nodiscard]] std::array<int, 3> coords(std::size_t i) const {
    return {
        static_cast<int>(i % static_cast<std::size_t>(n[0])),
        static_cast<int>((i / static_cast<std::size_t>(n[0])) % static_cast<std::size_t>(n[1])),
        static_cast<int>(i / (static_cast<std::size_t>(n[0]) * static_cast<std::size_t>(n[1])))};
  }
  [[nodiscard]] Eigen::Vector3d centre(std::size_t i) const {
    const auto c = coords(i);
    return origin + cell * Eigen::Vector3d(c[0], c[1], c[2]);
  }
};

/// Cells of cell_m over world.freeRegion(), blocked where the centre is strictly closer than
/// clearance_m to a triangle or (with a region) to a face of the region (found by rasterising every triangle into the cells of its box grown
/// by clearance_m, with exact point-triangle distances).
/// @throws InputError when the grid would have more than max_cells cells.
[[nodiscard]] Grid rasterise(const MeshWorld& world, double clearance_m, double cell_m,
                             std::size_t max_cells = std::size_t{1} << 31);

/// Greedy shortcuts over a chain of points: from each kept point, the farthest later point that
/// a sphere of clearance_m reaches (the last one if in sight, else a visibility boundary found by
/// bisection). @pre consecutive points are joined by sweep-free segments.
[[nodiscard]] std::vector<Eigen::Vector3d> pullTaut(const MeshWorld& world,
                                                    const std::vector<Eigen::Vector3d>& pts,
                                                    double clearance_m);

}  // namespace rope::sim
