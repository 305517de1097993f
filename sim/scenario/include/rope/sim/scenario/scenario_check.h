#pragma once
/// @file
/// Checks a scenario's points and exploration route against its world and reports every problem
/// at once (rather than the first), with the clearance of each point and route segment.

#include "rope/sim/core/errors.h"
#include "rope/sim/mesh/mesh_world.h"
#include "rope/sim/scenario/scenario.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace rope::sim {

/// One thing wrong with a scenario, as InputError would name it.
struct ScenarioProblem {
  std::string field;    ///< dotted field the user wrote: `home`, `route[2]`, `mission_end`
  std::string value;    ///< the value as written, e.g. `[1, 2, 3]`
  std::string problem;  ///< what is wrong
};

/// What the check found for one key point (home, route[i], mission_end).
struct PointCheck {
  std::string field;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  bool in_bounds = false;      ///< inside the mesh bounds
  bool in_free_space = false;  ///< MeshWorld::inFreeSpace
  double clearance_m = 0.0;    ///< exact distance to the mesh (capped at 4 x the required one)
  /// Distance to the nearest face of the region (MeshWorld::regionClearance_m; +inf without one).
  double region_clearance_m = 0.0;
};

/// What the check found for one leg of the exploration flight (home -> route -> mission_end).
struct SegmentCheck {
  std::string from;
  std::string to;
  double clearance_m = 0.0;  ///< exact distance from the segment to the mesh (capped likewise)
  bool free = false;         ///< a sphere of the required clearance sweeps it without contact
};

/// The whole check of a scenario against its world.
struct ScenarioCheck {
  double required_clearance_m = 0.0;  ///< uav.radius_m + uav.safety_margin_m (the legs)
  /// What home and mission_end need from the mesh and the region's faces (mapPointClearance_m).
  double required_point_clearance_m = 0.0;
  std::vector<PointCheck> points;      ///< home, route[0..], mission_end, in flight order
  std::vector<SegmentCheck> segments;  ///< the legs between consecutive points
  std::vector<ScenarioProblem> problems;

  [[nodiscard]] bool ok() const { return problems.empty(); }
};

/// The clearance a key point needs from the mesh and from the region's faces so that the UAV's
/// map, at the given resolution, holds it free: radius + margin plus the map's discretisation.
/// A wall lies anywhere in its occupied voxels, so the nearest voxel box can be up to a voxel's
/// diagonal (sqrt(3) h) nearer than the wall, and the planning map calls a point free when it
/// keeps 5% of h more than radius + margin from the boxes (planning_map.h). Beyond the region the
/// map stays unknown, which blocks as the rock does.
[[nodiscard]] double mapPointClearance_m(double clearance_m, double resolution_m);

/// Checks every key point (inside the mesh bounds and the region, in free space, keeping
/// uav.radius_m + uav.safety_margin_m from the mesh and from the region's faces; home and
/// mission_end, where the return is planned in the UAV's map, mapPointClearance_m, so that the
/// map holds them free) and every leg of the exploration flight (swept by a sphere of uav.radius_m +
/// uav.safety_margin_m without touching the mesh or leaving the free space), collecting every
/// problem. A point that fails for its clearance is given a fix: the nearest point found that
/// fits (a lattice search within 3 m; for the first 8 such points).
[[nodiscard]] ScenarioCheck checkScenario(const Scenario& scenario, const MeshWorld& world);

/// An InputError for the problems of a check: the first problem's field and value, and the
/// message lists every problem. @pre !problems.empty().
[[nodiscard]] InputError scenarioProblemsError(const std::string& file,
                                               const std::vector<ScenarioProblem>& problems);

}  // namespace rope::sim
