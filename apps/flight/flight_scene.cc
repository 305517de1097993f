#include "flight_scene.h"

#include "fly_format.h"
#include "fly_outputs.h"

#include "rope/render/gltf_scene.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>

namespace rope::sim {
namespace {

using fly::firstPlan;
using fly::vec3Json;

render::TriangleMesh renderMesh(const TriangleMesh& mesh) {
  render::TriangleMesh m;
  m.name = "stope";
  m.vertices = mesh.vertices;
  m.triangles = mesh.triangles;
  m.computeNormals();
  return m;
}

// The colour of the replans' paths in scene.glb and the viewer (not in the renders).
constexpr render::Color kReplan{1.00F, 0.55F, 0.10F};

// The octree's occupied leaves, one set per leaf size: pruned leaves are larger than the
// resolution. All are named "map" so that they toggle together.
void addMapVoxels(render::Scene& scene, const octomap::OcTree& tree) {
  std::map<double, render::VoxelSet> by_size;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    render::VoxelSet& v = by_size[it.getSize()];
    v.name = "map";
    v.size_m = it.getSize();
    const octomap::point3d c = it.getCoordinate();
    v.centers.emplace_back(c.x(), c.y(), c.z());
  }
  for (auto& [size, v] : by_size) scene.voxels.push_back(std::move(v));
}

// The first plan's two trees, its raw path and its rope path.
void addPlanLayers(render::Scene& scene, const PlanAttempt& plan) {
  render::LineSet a;
  a.name = "tree_a";
  a.segments = plan.tree_a_edges;
  a.color = render::colors::kTreeA;
  render::LineSet b;
  b.name = "tree_b";
  b.segments = plan.tree_b_edges;
  b.color = render::colors::kTreeB;
  if (!a.segments.empty()) scene.lines.push_back(std::move(a));
  if (!b.segments.empty()) scene.lines.push_back(std::move(b));
  if (plan.raw_path.size() >= 2) {
    render::Polyline raw;
    raw.name = "raw_path";
    raw.points = plan.raw_path;
    raw.color = render::colors::kRawPath;
    raw.width_px = 3.0F;
    scene.polylines.push_back(std::move(raw));
  }
  if (plan.result.path.size() >= 2) {
    render::Polyline rope;
    rope.name = "rope_path";
    rope.points = plan.result.path;
    rope.color = render::colors::kRopePath;
    rope.width_px = 5.0F;
    scene.polylines.push_back(std::move(rope));
  }
}

// Home (the return goal: the scenario's unless rope_fly was given --home) and mission end.
void addMarkers(render::Scene& scene, const FlyRun& run) {
  const double marker_m = std::max(0.4, run.scenario.uav.radius_m * 1.5);
  render::MarkerSet home;
  home.name = "home";
  const PlanAttempt* first = firstPlan(run.report);
  home.points = {first != nullptr ? first->goal : run.scenario.home};
  home.radius_m = marker_m;
  // Visible at any scale and through any wall: on a large mine a marker of radius_m is a speck.
  home.min_radius_px = 9.0F;
  home.on_top = true;
  home.color = render::colors::kHome;
  render::MarkerSet end;
  end.name = "mission_end";
  end.points = {run.scenario.mission_end};
  end.radius_m = marker_m;
  end.min_radius_px = 9.0F;
  end.on_top = true;
  end.color = render::colors::kMissionEnd;
  scene.markers.push_back(std::move(home));
  scene.markers.push_back(std::move(end));
}

// The events the viewer lists: mission end reached, each plan, and how the flight ended.
nlohmann::json glbEvents(const FlightReport& r) {
  nlohmann::json events = nlohmann::json::array();
  if (r.explore_time_s > 0.0) {
    events.push_back({{"t", r.explore_time_s}, {"what", "reached mission_end"}});
  }
  for (std::size_t i = 0; i < r.plans.size(); ++i) {
    const PlanAttempt& a = r.plans[i];
    const bool exact = a.result.status == planner::PlannerStatus::kExact;
    nlohmann::json e = {
        {"t", a.sim_time_s},
        {"what", i == 0 ? std::string("plan home") : "replan " + std::to_string(i)},
        {"status", planner::toString(a.result.status)},
        {"cost_m", exact ? nlohmann::json(a.result.stats.cost_m) : nlohmann::json(nullptr)},
        {"start", vec3Json(a.start)},
        {"goal", vec3Json(a.goal)}};
    if (i > 0 && a.result.path.size() >= 2) e["node"] = "replan_" + std::to_string(i);
    events.push_back(std::move(e));
  }
  if (r.stopped) {
    events.push_back(
        {{"t", r.flight_time_s}, {"what", "stopped, hovering"}, {"at", vec3Json(r.stopped_at)}});
  } else {
    events.push_back({{"t", r.flight_time_s},
                      {"what", r.success ? "landed at home" : "mission ended: " + r.failure}});
  }
  return events;
}

// The per-sample attributes of the trajectory: simulated time and clearance to the true mesh.
std::vector<render::GltfAttribute> trajectoryAttributes(const FlyRun& run) {
  const FlightReport& r = run.report;
  render::GltfAttribute time{"trajectory", "_TIME", {}};
  render::GltfAttribute clearance{"trajectory", "_CLEARANCE", {}};
  time.values.reserve(r.trajectory.size());
  clearance.values.reserve(r.trajectory.size());
  for (const TrajectorySample& t : r.trajectory) {
    time.values.push_back(static_cast<float>(t.time_s));
    // Capped at 1 km: a sample that far from every wall is free all the same.
    clearance.values.push_back(static_cast<float>(run.world.clearance_m(t.position, 1000.0)));
  }
  return {std::move(time), std::move(clearance)};
}

}  // namespace

render::Scene flightScene(const FlyRun& run, bool voxels) {
  render::Scene scene;
  scene.meshes.push_back(renderMesh(run.world.mesh()));
  if (voxels) addMapVoxels(scene, run.flight.mapper().tree());
  if (run.report.trajectory.size() >= 2) {
    render::Polyline flown;
    flown.name = "trajectory";
    flown.color = render::colors::kTrajectory;
    flown.width_px = 2.0F;
    flown.points.reserve(run.report.trajectory.size());
    for (const auto& s : run.report.trajectory) flown.points.push_back(s.position);
    scene.polylines.push_back(std::move(flown));
  }
  if (const PlanAttempt* plan = firstPlan(run.report)) addPlanLayers(scene, *plan);
  addMarkers(scene, run);
  return scene;
}

FlightViews flightViews(const FlyRun& run, double aspect) {
  FlightViews v;
  v.scene = flightScene(run, false);
  v.map_scene = flightScene(run, true);
  render::Box mission;
  for (const auto& l : v.scene.lines) mission.extend(l.bounds());
  for (const auto& l : v.scene.polylines) mission.extend(l.bounds());
  for (const auto& l : v.scene.markers) mission.extend(l.bounds());
  render::Box mapped;
  for (const auto& l : v.map_scene.voxels) mapped.extend(l.bounds());
  render::ViewPlanOptions options;
  options.aspect = aspect;
  v.plan = render::planViews(v.scene.meshes.front().bounds(), mission, mapped, options);
  for (auto& m : v.scene.meshes) m.crop = v.plan.crop;
  v.map_scene.setVisible("stope", false);
  v.map_scene.cut_plane = v.plan.map_cut_plane;
  if (v.plan.map_cut_plane && !mapped.empty()) {
    // Seen from the top, height is what tells a floor from a wall: one ramp for every leaf size.
    for (auto& l : v.map_scene.voxels) {
      l.colorByHeight({0.16F, 0.26F, 0.55F}, {0.62F, 0.86F, 1.0F}, mapped.min.z(), mapped.max.z());
    }
  }
  return v;
}

std::vector<std::uint8_t> flightGlb(const FlyRun& run) {
  render::Scene scene = flightScene(run, true);
  // The names the glTF file and the viewer use.
  for (auto& m : scene.meshes) {
    if (m.name == "stope") m.name = "mesh";
  }
  for (auto& p : scene.polylines) {
    if (p.name == "raw_path") p.name = "first_path";
  }
  const FlightReport& r = run.report;
  for (std::size_t i = 1; i < r.plans.size(); ++i) {
    if (r.plans[i].result.path.size() < 2) continue;
    render::Polyline replan;
    replan.name = "replan_" + std::to_string(i);
    replan.points = r.plans[i].result.path;
    replan.color = kReplan;
    scene.polylines.push_back(std::move(replan));
  }
  render::GltfOptions options;
  options.generator = "rope_fly (rope::render glTF writer)";
  if (r.trajectory.size() >= 2) options.attributes = trajectoryAttributes(run);
  const PlanAttempt* first = firstPlan(r);
  nlohmann::json extras = {{"rope_flight", 1},
                           {"world", std::filesystem::path(run.world_path).stem().string()},
                           {"home", vec3Json(first != nullptr ? first->goal : run.scenario.home)},
                           {"mission_end", vec3Json(run.scenario.mission_end)},
                           {"explore_time_s", r.explore_time_s},
                           {"flight_time_s", r.flight_time_s},
                           {"min_clearance_m", r.min_clearance_m},
                           {"min_clearance_at", vec3Json(r.min_clearance_at)},
                           {"uav_radius_m", run.scenario.uav.radius_m},
                           {"safety_margin_m", run.scenario.uav.safety_margin_m},
                           {"map_resolution_m", run.flight.mapper().tree().getResolution()},
                           {"events", glbEvents(r)}};
  options.scene_extras_json = extras.dump();
  return render::encodeGlb(scene, options);
}

}  // namespace rope::sim
