#pragma once
/// @file
/// Ground-truth shortest paths on the true mesh, for checking worlds and for best-known costs.

#include "rope/sim/mesh/mesh_world.h"

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace rope::sim {

/// A path found by shortestPath().
struct GridPath {
  bool found = false;                   ///< false when start and goal are not connected
  double length_m = 0.0;                ///< length of `points` (an upper bound on the optimum)
  double grid_length_m = 0.0;           ///< length of the 26-connected grid path before shortcuts
  std::vector<Eigen::Vector3d> points;  ///< start, ..., goal; every segment sweep-free
  std::size_t free_cells = 0;           ///< grid cells whose centre has the clearance
  std::size_t expanded_cells = 0;       ///< cells expanded by the grid search
};

/// Shortest path for a sphere of radius clearance_m from start to goal on the true mesh.
///
/// The mesh bounds are cut into cubic cells of cell_m; a cell is usable when the exact distance
/// from its centre to the mesh is at least clearance_m (found by rasterising every triangle into
/// the cells of its box grown by clearance_m). A* over the 26-connected usable cells gives a grid
/// path, which is then pulled taut: greedy longest-reach shortcuts checked with
/// MeshWorld::sphereSweepFree(.., clearance_m), repeated on ever finer densified paths, then
/// corner cutting (each vertex replaced by the widest sweep-free chord across it) so the path
/// wraps curved clearance surfaces. Every segment of the result is sweep-free, so its length is an
/// upper bound on the true shortest length; on an L-shaped corridor it is within 0.05% of the
/// analytic optimum (grid_path_test).
/// @pre start and goal have clearance >= clearance_m and are in free space.
/// @throws InputError if start or goal violates that (field "start" / "goal"), or cell_m or
///         clearance_m is not positive and finite.
[[nodiscard]] GridPath shortestPath(const MeshWorld& world, const Eigen::Vector3d& start,
                                    const Eigen::Vector3d& goal, double clearance_m,
                                    double cell_m = 0.25);

/// shortestPath(...).length_m, or +infinity when no path exists; the path goes to *path if given.
[[nodiscard]] double shortestPathLength(const MeshWorld& world, const Eigen::Vector3d& start,
                                        const Eigen::Vector3d& goal, double clearance_m,
                                        double cell_m = 0.25,
                                        std::vector<Eigen::Vector3d>* path = nullptr);

}  // namespace rope::sim
