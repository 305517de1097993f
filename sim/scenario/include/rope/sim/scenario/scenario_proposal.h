#pragma once
/// @file
/// Proposes a mission for a mesh: a home, a mission_end and an exploration route in the largest
/// free region, written as a scenario file the user can edit.

#include "rope/sim/mesh/mesh_world.h"

#include <Eigen/Core>

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace rope::sim {

/// Options of proposeMission().
struct ProposalOptions {
  double clearance_m = 0.6;  ///< uav.radius_m + uav.safety_margin_m the scenario will use
  /// Extra distance kept from the rock by the proposed points and route legs, so that the
  /// proposal validates with some room (the route is flown while mapping).
  double extra_clearance_m = 0.3;
  /// map.resolution_m the scenario will use (0: none): the points then keep the clearance the
  /// scenario check asks of them (mapPointClearance_m), so that the UAV's map holds them free.
  double map_resolution_m = 0.0;
  double cell_m = 0.5;                 ///< grid cell of the free-space search, metres
  std::size_t max_cells = 30'000'000;  ///< a larger grid is coarsened (cell_m grows) to fit
  /// Cells sampled per component to tell free space (inside the mine) from rock.
  int free_samples = 64;

  /// @throws InputError (field "proposal.<name>") on a non-positive or non-finite value.
  void validate() const;
};

/// A proposed mission.
struct MissionProposal {
  Eigen::Vector3d home = Eigen::Vector3d::Zero();
  Eigen::Vector3d mission_end = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> route;  ///< exploration waypoints between them (may be empty)
  double cell_m = 0.0;                 ///< grid cell actually used
  std::size_t component_cells = 0;     ///< cells of the chosen free component
  double component_volume_m3 = 0.0;    ///< their volume
  double free_fraction = 0.0;          ///< sampled cells of the component in free space
  double grid_path_m = 0.0;            ///< grid distance home -> mission_end (the farthest pair)
  double route_length_m = 0.0;         ///< home -> route -> mission_end
  std::size_t components = 0;          ///< connected groups of usable cells
  std::vector<std::string> warnings;   ///< what the user should look at
};

/// Finds the largest connected region of cells, over the free region (MeshWorld::freeRegion),
/// whose centres keep clearance_m (or mapPointClearance_m with a map resolution) +
/// extra_clearance_m from the mesh and from the region's faces and lie in free space (`inside`,
/// default MeshWorld::inFreeSpace, asked of every cell; called from several threads at once),
/// then the two cells of it farthest apart along the
/// 26-connected grid (a double Dijkstra sweep), and a route between them: the grid path pulled
/// taut by greedy shortcuts, every leg swept by a sphere of clearance_m + extra_clearance_m.
/// The higher of the two ends is home (a mine's entrance is usually above its workings).
/// Deterministic. @throws InputError on bad options or when no region has room for the UAV.
[[nodiscard]] MissionProposal proposeMission(
    const MeshWorld& world, const ProposalOptions& options,
    const std::function<bool(const Eigen::Vector3d&)>& inside = {});

}  // namespace rope::sim
