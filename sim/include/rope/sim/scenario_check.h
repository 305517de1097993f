#pragma once
/// @file
/// Checks a scenario's points and exploration route against its world and reports every problem
/// at once (rather than the first), with the clearance of each point and route segment.

#include "rope/sim/errors.h"
#include "rope/sim/mesh_world.h"
#include "rope/sim/scenario.h"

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
  double required_clearance_m = 0.0;  ///< uav.radius_m + uav.safety_margin_m
  std::vector<PointCheck> points;      ///< home, route[0..], mission_end, in flight order
  std::vector<SegmentCheck> segments;  ///< the legs between consecutive points
  std::vector<ScenarioProblem> problems;

  [[nodiscard]] bool ok() const { return problems.empty(); }
};

/// Checks every key point (inside the mesh bounds, in free space, clearance at least
/// uav.radius_m + uav.safety_margin_m) and every leg of the exploration flight (swept by a sphere
/// of that same clearance without touching the mesh), collecting every problem.
[[nodiscard]] ScenarioCheck checkScenario(const Scenario& scenario, const MeshWorld& world);

/// An InputError for the problems of a check: the first problem's field and value, and the
/// message lists every problem. @pre !problems.empty().
[[nodiscard]] InputError scenarioProblemsError(const std::string& file,
                                               const std::vector<ScenarioProblem>& problems);

}  // namespace rope::sim
