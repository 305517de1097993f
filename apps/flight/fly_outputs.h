#pragma once
// What rope_fly writes: CSVs, metrics.json, the map and cloud, the renders and report.png.
// Kept apart from rope_fly.cc so that the scenario regression tests write the same files.
// The pieces: metrics.json (flight_metrics.h), the scene, views and scene.glb (flight_scene.h),
// the mesh credit (mesh_credit.h) and viewer.html (viewer_page.h).

#include "flight_metrics.h"
#include "flight_scene.h"
#include "mesh_credit.h"
#include "viewer_page.h"

#include "rope/planner/planner.h"
#include "rope/sim/perception/cloud.h"
#include "rope/sim/flight/flight.h"
#include "rope/sim/mesh/mesh_world.h"
#include "rope/sim/scenario/scenario.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace rope::sim {

/// Everything a finished (or failed) mission produced.
struct FlyRun {
  const Scenario& scenario;
  const MeshWorld& world;
  const planner::Planner& planner;
  const Flight& flight;
  const FlightReport& report;
  const LidarCloud& cloud;  ///< accumulated, voxel-filtered returns
  std::string out_dir;
  std::string planner_name;
  std::string world_path;
  FaultOptions faults{};  ///< the faults it was flown with (metrics.json's "faults")
};

/// @throws InputError when `home` is outside the mesh bounds, in rock, or closer to the mesh than
/// the UAV radius plus margin (field "--home").
void checkHomeOverride(const MeshWorld& world, const Scenario& scenario,
                       const Eigen::Vector3d& home);

/// Writes trajectory.csv, path.csv (when a plan succeeded), map.bt, cloud.pcd, metrics.json and,
/// with `render`, render_{side,top,oblique,map}.png and report.png, in run.out_dir (the views of
/// flightViews: on a flat world render_side.png holds the side view raised above the horizon).
/// scene.glb and viewer.html are written with or without `render`.
/// Every file that can be written is written, also for a failed mission.
void writeFlightOutputs(const FlyRun& run, bool render);

/// Removes what writeFlightOutputs writes from an earlier run in `dir` (a missing folder is fine),
/// so that a run that fails leaves none of it behind.
void removeFlightOutputs(const std::string& dir);

/// metrics.json for a run that failed before it could fly (bad value, unreadable mesh, ...):
/// success false, the failure and the exit code. Does nothing when `dir` does not exist.
void writeFailureMetrics(const std::string& dir, const std::string& world_path,
                         const std::string& failure, int exit_code);

/// A few lines of figures on `out`.
void printSummary(const FlyRun& run, std::ostream& out);

}  // namespace rope::sim
