#pragma once
// What rope_fly writes: CSVs, metrics.json, the map and cloud, the renders and report.png.
// Kept apart from rope_fly.cc so that the scenario regression tests write the same files.

#include "rope/planner/planner.h"
#include "rope/render/scene.h"
#include "rope/render/view_plan.h"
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
};

/// @throws InputError when `home` is outside the mesh bounds, in rock, or closer to the mesh than
/// the UAV radius plus margin (field "--home").
void checkHomeOverride(const MeshWorld& world, const Scenario& scenario, const Eigen::Vector3d& home);

/// How a render credits the public mesh at `mesh_path`: "mesh (file), author, licence" from the
/// row of meshes/README.md's credits table (header `| file | mesh | author | licence |`, compiled
/// in) whose file `mesh_path` ends with, whole path components; empty when no row names it.
[[nodiscard]] std::string meshCredit(const std::string& mesh_path);
/// The same, from the Markdown text `readme` instead of the compiled-in meshes/README.md.
[[nodiscard]] std::string meshCredit(const std::string& mesh_path, std::string_view readme);

/// The metrics.json document (with `mesh_credit` when meshCredit names the scenario's mesh).
[[nodiscard]] nlohmann::json flightMetrics(const FlyRun& run);

/// The scene of the paper's Fig. 4: the stope, tree A (green), tree B (pink), the flown trajectory
/// (cyan), the raw path (grey), the rope path (white), home and mission end (spheres of at least
/// 9 px radius, drawn on top); with `voxels`, the occupied OctoMap cells too.
[[nodiscard]] render::Scene flightScene(const FlyRun& run, bool voxels);

/// What rope_fly renders: the view plan (render::planViews on the mesh's bounds, the mission's
/// layers and the occupied cells), the mission scene with the mesh cropped to the plan, and the
/// map panel's scene (occupied cells, no mesh, the plan's cut plane; coloured by height on a
/// flat world).
struct FlightViews {
  render::ViewPlan plan;
  render::Scene scene;
  render::Scene map_scene;
};
/// @param aspect the images' width / height
[[nodiscard]] FlightViews flightViews(const FlyRun& run, double aspect);

/// The flight as one glTF 2.0 binary (scene.glb; render::encodeGlb): nodes `mesh` (the true mesh),
/// `map` (the occupied OctoMap cells as one merged surface), `tree_a`, `tree_b`, `first_path`,
/// `rope_path`, `trajectory` (with the per-sample attributes `_TIME`, simulated seconds, and
/// `_CLEARANCE`, metres from the UAV centre to the true mesh), `replan_<i>` (the path of plans[i],
/// i >= 1, when it has one), `home`, `mission_end`; in the renders' colours (replans orange). The
/// scene's extras hold the plan events (`events`: time, query, status, cost) and the mission's
/// figures the viewer shows. The same flight gives the same bytes.
[[nodiscard]] std::vector<std::uint8_t> flightGlb(const FlyRun& run);

/// viewer.html: one self-contained page (three.js r111 from libjs-three, the scene.glb bytes and
/// `metrics` inlined) that opens from file:// with no network; apps/flight/viewer.html. Empty when
/// the build had no libjs-three.
[[nodiscard]] std::string viewerHtml(const std::vector<std::uint8_t>& glb,
                                     const nlohmann::json& metrics);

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
