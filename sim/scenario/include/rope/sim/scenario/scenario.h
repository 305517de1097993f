#pragma once
/// @file
/// Scenario files (`worlds/<name>.yaml`): the world mesh, the mission's key points, and the
/// options of the lidar, the UAV, the map and the planner.
///
/// Schema (every key below is required unless marked optional; unknown keys are errors):
/// @code{.yaml}
/// mesh: ../meshes/env2.ply       # relative to the yaml file
/// home: [x, y, z]                # take-off point, where the return ends (metres)
/// mission_end: [x, y, z]         # deepest point; the return starts here
/// route:                         # optional: exploration waypoints flown home -> route -> mission_end
///   - [x, y, z]
/// lidar:
///   preset: os1-64               # os1-64 | os1-128 | vlp-16
///   mount_tilt_deg: 45           # spin axis tilt from the vertical, degrees, in [0, 90]
///   mount_spin_rate_hz: 0.5      # optional (0): mount rotation about the UAV's vertical axis
///   noise_sigma_m: 0.01          # range noise standard deviation, >= 0
///   dropout_probability: 0.0     # in [0, 1]
/// uav: {radius_m: 0.4, safety_margin_m: 0.2, speed_mps: 1.5, max_speed_mps: 2.0, max_accel_mps2: 1.0}
/// map: {resolution_m: 0.2, unknown_is_blocked: true, max_clear_range_m: 20}
///   # optional max_range_m: 30: returns farther than this are not mapped (0, absent: no cap)
/// planner: {delta_m: 0.6, seed: 1, time_limit_s: 5}   # delta_m: a number, or auto
/// best_known: {cost_m: 27.3, how: "..."}   # optional
/// mesh_options:                  # optional: how to turn the mesh as published into rope's world
///   up_axis: z                   # x | y | z | -x | -y | -z: the loaded mesh's axis that is up
///   flip_winding: false          # auto | true | false (triangles must face the free space)
///   scale: 1.0                   # metres per mesh unit
///   transform: {rotation_rpy_deg: [0, 0, 0], translation_m: [0, 0, 0]}
///   min_component_triangles: 0   # drop edge-connected components with fewer triangles
///   min_component_size_m: 0      # drop components whose bounding-box diagonal is shorter
///   encloses: free_space         # free_space (a mine's cavity) | rock (solid bodies in open space)
/// region:                        # optional: the mine's region; outside it is rock
///   min: [x, y, z]               # any of these four; each bounds the box on its side
///   max: [x, y, z]
///   floor_z: -2.0
///   ceiling_z: 6.0
/// @endcode
///
/// Mesh options (mesh_options.h) apply in this order after loadMesh: up axis, scale, rotation,
/// translation, dropping components, winding; home, mission_end, route and region are in the
/// frame after them. `rope_mesh inspect FILE` prints the options a mesh needs. The region closes
/// an open mine: MeshWorld counts space outside it as rock, the mapper clears no free space
/// outside it, and a flight that leaves it through an opening ends as `left_region`.
///
/// Lidar mount convention: the sensor spins about its own axis; that axis is tilted by
/// mount_tilt_deg from the UAV's vertical (+Z) towards its forward (+X) axis (0 = an upright
/// spinning lidar, 90 = spin axis forward). With mount_spin_rate_hz > 0 the whole tilted mount
/// turns about the UAV's vertical axis at that rate, sweeping the scan pattern around.

#include "rope/sim/mesh/mesh_options.h"
#include "rope/sim/mesh/mesh_world.h"

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace rope::sim {

struct LidarOptions {
  std::string preset;                ///< "os1-64", "os1-128" or "vlp-16"
  double mount_tilt_deg = 0.0;       ///< spin axis tilt from vertical towards forward, [0, 90]
  double mount_spin_rate_hz = 0.0;   ///< mount rotation about the vertical, >= 0
  double noise_sigma_m = 0.0;        ///< range noise sigma, >= 0
  double dropout_probability = 0.0;  ///< in [0, 1]
};

struct UavOptions {
  double radius_m = 0.0;         ///< > 0
  double safety_margin_m = 0.0;  ///< >= 0; obstacles are inflated by radius_m + safety_margin_m
  double speed_mps = 0.0;        ///< cruise speed while exploring, > 0
  double max_speed_mps = 0.0;    ///< >= speed_mps
  double max_accel_mps2 = 0.0;   ///< > 0
};

struct MapOptions {
  double resolution_m = 0.0;       ///< OctoMap leaf size, > 0
  bool unknown_is_blocked = true;  ///< unknown space counts as an obstacle for planning
  double max_clear_range_m = 0.0;  ///< no-return rays clear free space up to this range, > 0
  /// Returns beyond this range are not mapped (their rays clear up to it): the map follows the
  /// flown corridor in a cavern the lidar sees across. 0 (the field absent): no cap.
  double max_range_m = 0.0;
};

struct PlannerOptions {
  /// The delta_m of a scenario that says `delta_m: auto`, for the tools that plan at one
  /// fixed delta (rope_bench_fly, the regressions); rope_fly and rope_plan choose instead.
  static constexpr double kAutoFallbackDelta_m = 0.6;
  double delta_m = 0.0;  ///< RRT-Rope intermediate node spacing, > 0
  /// `delta_m: auto`: RRT-Rope chooses delta at every planning query, from
  /// the delta model (delta_model_file) or, without one, by running at a few candidate deltas
  /// and keeping the shortest path (planner/include/rope/planner/rrt_rope_auto.h); delta_m
  /// then holds kAutoFallbackDelta_m.
  bool delta_auto = false;
  /// The delta model that delta auto uses (rope/sim/scenario/delta_model.h), an existing file:
  /// `planner.delta_model` (relative to the scenario; `search`: none), else delta_model.json
  /// beside the scenario if there is one. Empty: delta auto searches at plan time.
  std::string delta_model_file;
  std::uint64_t seed = 0;     ///< planner random seed
  double time_limit_s = 0.0;  ///< > 0
  /// `planner.name` (optional): the planner the scenario's flights use, a name of the planner
  /// registry (rope/planner_ompl/planner_registry.h; the binaries check it, naming this field). For
  /// a world where the rope's first corridor is often not the shortest (env3's doors),
  /// `rrt-rope-escape` (restarts, the paper's Sec. VI continuation, taut corners). --planner
  /// overrides it.
  std::string name = "rrt-rope";
};

struct BestKnown {
  double cost_m = 0.0;  ///< best known return path length, > 0
  std::string how;      ///< how it was found
};

/// A loaded, validated scenario.
struct Scenario {
  std::string file;  ///< the yaml file, absolute
  std::string mesh;  ///< the mesh file, absolute
  Eigen::Vector3d home = Eigen::Vector3d::Zero();
  Eigen::Vector3d mission_end = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> route;
  LidarOptions lidar;
  UavOptions uav;
  MapOptions map;
  PlannerOptions planner;
  std::optional<BestKnown> best_known;
  MeshOptions mesh_options;                   ///< identity when the file has no mesh_options
  std::optional<Eigen::AlignedBox3d> region;  ///< unbounded sides are +-infinity

  /// Distance the UAV centre keeps from the rock: uav.radius_m + uav.safety_margin_m.
  [[nodiscard]] double clearance_m() const { return uav.radius_m + uav.safety_margin_m; }
};

/// Parses and checks a scenario file without opening its mesh (syntax, types, ranges, mesh file
/// existence only).
/// @throws InputError naming the file, the field (dotted path such as `uav.radius_m`, `route[2]`)
///         and the value, for unknown keys, missing fields, wrong types, NaN/inf, out-of-range
///         values, an unknown lidar preset or a missing mesh file.
[[nodiscard]] Scenario parseScenario(const std::string& yaml_path);

/// parseScenario, then checks the points against the world (checkScenario in scenario_check.h):
/// home, mission_end and every route point inside the mesh bounds, in free space, with clearance
/// >= clearance_m(); every route segment (home -> route -> mission_end) sweep-free for a sphere
/// of the same clearance_m().
/// @throws InputError as parseScenario, and when a point or segment fails: the error names the
///         first (field `home`, `mission_end`, `route[i]`) and its message lists all of them.
[[nodiscard]] Scenario loadScenario(const std::string& yaml_path, const MeshWorld& world);

/// Loads the scenario's mesh into a MeshWorld and checks the scenario against it.
[[nodiscard]] Scenario loadScenario(const std::string& yaml_path);

/// loadMesh(scenario.mesh), then applyMeshOptions with the scenario's mesh options and its home,
/// route and mission_end as the free points, then a MeshWorld with the scenario's region.
/// @throws InputError naming the scenario file and field `mesh` for a bad mesh.
[[nodiscard]] MeshWorld loadScenarioWorld(const Scenario& scenario,
                                          MeshOptionsReport* report = nullptr);

/// A scenario with its world, for callers that need both (the mesh is loaded once).
struct LoadedScenario {
  Scenario scenario;
  MeshWorld world;
  MeshOptionsReport mesh_report;  ///< what the mesh options did; warnings to print
};
/// parseScenario, then `edit` (command-line overrides of the mesh options or the region), then
/// loadScenarioWorld and checkScenario.
[[nodiscard]] LoadedScenario loadScenarioWithWorld(const std::string& yaml_path,
                                                   const std::function<void(Scenario&)>& edit = {});

}  // namespace rope::sim
