#include "fly_outputs.h"

#include "delta_json.h"
#include "meshes_readme.h"

#include "viewer_assets.h"

#include "rope/render/camera.h"
#include "rope/render/gltf_scene.h"
#include "rope/render/image.h"
#include "rope/render/renderer.h"
#include "rope/render/report.h"
#include "rope/sim/core/atomic_file.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/flight/explorer.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string_view>
#include <vector>

namespace rope::sim {
namespace {

std::string join(const std::string& dir, const std::string& name) {
  return (std::filesystem::path(dir) / name).string();
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

std::string xyz(const Eigen::Vector3d& p) {
  return fixed(p.x(), 2) + ", " + fixed(p.y(), 2) + ", " + fixed(p.z(), 2);
}

// The cells of a Markdown table row, trimmed ("| a | `b` |" -> {"a", "`b`"}).
std::vector<std::string> tableCells(std::string_view row) {
  std::vector<std::string> cells;
  const auto trim = [](std::string_view c) {
    const auto b = c.find_first_not_of(' ');
    if (b == std::string_view::npos) return std::string();
    return std::string(c.substr(b, c.find_last_not_of(' ') - b + 1));
  };
  row.remove_prefix(1);
  while (!row.empty()) {
    const auto bar = row.find('|');
    if (bar == std::string_view::npos) break;
    cells.push_back(trim(row.substr(0, bar)));
    row.remove_prefix(bar + 1);
  }
  return cells;
}

// Whether `path`'s last components are `tail`'s ("a/b/c.stl" ends with "b/c.stl", not "/c.stl").
bool pathEndsWith(const std::filesystem::path& path, const std::filesystem::path& tail) {
  std::vector<std::filesystem::path> p(path.begin(), path.end());
  std::vector<std::filesystem::path> t(tail.begin(), tail.end());
  if (t.empty() || t.size() > p.size()) return false;
  return std::equal(t.rbegin(), t.rend(), p.rbegin());
}

void writeCsv(const std::string& path, const std::string& header,
              const std::function<void(std::ostream&)>& rows) {
  writeFileAtomically(path, [&](std::ostream& out) {
    out << header << '\n' << std::setprecision(9);
    rows(out);
  });
}

// render::savePng through a temporary, its failures as OutputError.
void savePngAtomically(const render::Image& image, const std::string& path) {
  writeFileAtomicallyByName(path, [&](const std::string& temp) {
    try {
      render::savePng(image, temp);
    } catch (const std::exception& e) {
      throw OutputError(path, e.what());
    }
    return true;
  });
}

const PlanAttempt* firstPlan(const FlightReport& report) {
  return report.plans.empty() ? nullptr : &report.plans.front();
}

// The delta a plan used: the scenario's, or with delta auto the one its search chose (0: none).
double plannedDelta_m(const FlyRun& run, const PlanAttempt* plan) {
  if (!run.scenario.planner.delta_auto) return run.scenario.planner.delta_m;
  if (plan == nullptr || !plan->delta_selection || plan->delta_selection->chosen < 0) return 0.0;
  return plan->delta_selection->chosen_delta_m;
}

// "0.60 m", or with delta auto "auto: 0.30 m" (the first plan's choice) or "auto".
std::string deltaText(const FlyRun& run, const PlanAttempt* plan) {
  const double d = plannedDelta_m(run, plan);
  if (!run.scenario.planner.delta_auto) return fixed(d, 2) + " m";
  return d > 0.0 ? "auto: " + fixed(d, 2) + " m" : std::string("auto");
}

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

// The base64 of `bytes` (padded), written in chunks: the whole text never exists at once.
void writeBase64(std::ostream& out, const std::vector<std::uint8_t>& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::array<char, 16384> buf;  // a multiple of 4
  std::size_t n = 0;
  const auto flush = [&] {
    out.write(buf.data(), static_cast<std::streamsize>(n));
    n = 0;
  };
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    if (n == buf.size()) flush();
    const std::uint32_t v = static_cast<std::uint32_t>(bytes[i]) << 16 |
                            static_cast<std::uint32_t>(bytes[i + 1]) << 8 | bytes[i + 2];
    buf[n++] = kAlphabet[(v >> 18) & 63U];
    buf[n++] = kAlphabet[(v >> 12) & 63U];
    buf[n++] = kAlphabet[(v >> 6) & 63U];
    buf[n++] = kAlphabet[v & 63U];
  }
  if (i < bytes.size()) {
    if (n == buf.size()) flush();
    std::uint32_t v = static_cast<std::uint32_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<std::uint32_t>(bytes[i + 1]) << 8;
    buf[n++] = kAlphabet[(v >> 18) & 63U];
    buf[n++] = kAlphabet[(v >> 12) & 63U];
    buf[n++] = i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63U] : '=';
    buf[n++] = '=';
  }
  flush();
}

// Text that may sit inside a <script> element: "</" cannot close it ("<\/" means the same in JSON
// strings and JavaScript string literals). Written as it goes, not copied.
void writeScriptSafe(std::ostream& out, std::string_view text) {
  for (auto at = text.find("</"); at != std::string_view::npos; at = text.find("</")) {
    out.write(text.data(), static_cast<std::streamsize>(at));
    out.write("<\\/", 3);
    text.remove_prefix(at + 2);
  }
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

// The viewer template's markers, in page order.
constexpr std::array<std::string_view, 5> kViewerMarkers = {
    "@@ROPE_THREE_JS@@", "@@ROPE_GLTF_LOADER_JS@@", "@@ROPE_ORBIT_CONTROLS_JS@@",
    "@@ROPE_SCENE_GLB_BASE64@@", "@@ROPE_METRICS_JSON@@"};

// The template cut at its markers: text[i] comes before kViewerMarkers[i], text.back() after the
// last.
using ViewerPieces = std::array<std::string_view, kViewerMarkers.size() + 1>;

// The template's pieces; each marker is the first one after the marker before it.
// @throws std::logic_error when the template lacks a marker.
ViewerPieces viewerTemplate() {
  const std::string_view page = viewer_assets::pageTemplate();
  ViewerPieces text;
  std::size_t from = 0;
  for (std::size_t i = 0; i < kViewerMarkers.size(); ++i) {
    const auto at = page.find(kViewerMarkers[i], from);
    if (at == std::string_view::npos) {
      throw std::logic_error("viewer.html template lacks " + std::string(kViewerMarkers[i]));
    }
    text[i] = page.substr(from, at - from);
    from = at + kViewerMarkers[i].size();
  }
  text.back() = page.substr(from);
  return text;
}

// viewer.html streamed into `out`: the template's pieces and what goes at each marker, so that
// neither the page nor the base64 of the glb is held whole in memory.
void writeViewerHtml(std::ostream& out, const ViewerPieces& text,
                     const std::vector<std::uint8_t>& glb, const nlohmann::json& metrics) {
  const auto piece = [&](std::size_t i) {
    out.write(text[i].data(), static_cast<std::streamsize>(text[i].size()));
  };
  piece(0);
  writeScriptSafe(out, viewer_assets::threeJs());
  piece(1);
  writeScriptSafe(out, viewer_assets::gltfLoaderJs());
  piece(2);
  writeScriptSafe(out, viewer_assets::orbitControlsJs());
  piece(3);
  writeBase64(out, glb);
  piece(4);
  writeScriptSafe(out, metrics.dump());
  piece(5);
}

nlohmann::json vec3Json(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

void checkHomeOverride(const MeshWorld& world, const Scenario& scenario,
                       const Eigen::Vector3d& home) {
  const std::string value = xyz(home);
  if (!world.bounds().contains(home)) {
    throw InputError("", "--home", value, "is outside the mesh bounds");
  }
  if (!world.inFreeSpace(home)) throw InputError("", "--home", value, "is inside the rock");
  const double c = world.clearance_m(home);
  if (c < scenario.clearance_m()) {
    throw InputError("", "--home", value,
                     "is " + fixed(c, 3) + " m from the mesh, closer than the UAV radius plus "
                     "margin (" + fixed(scenario.clearance_m(), 3) + " m)");
  }
}

std::string meshCredit(const std::string& mesh_path, std::string_view readme) {
  const std::filesystem::path mesh = std::filesystem::path(mesh_path).lexically_normal();
  bool in_table = false;
  std::string_view text = readme;
  while (!text.empty()) {
    const auto eol = text.find('\n');
    const std::string_view line = text.substr(0, eol);
    text.remove_prefix(eol == std::string_view::npos ? text.size() : eol + 1);
    if (line.empty() || line.front() != '|') {
      in_table = false;
      continue;
    }
    const std::vector<std::string> cells = tableCells(line);
    if (!in_table) {
      in_table = cells == std::vector<std::string>{"file", "mesh", "author", "licence"};
      continue;
    }
    if (cells.size() != 4 || cells[0].rfind("---", 0) == 0) continue;
    std::string file = cells[0];
    if (file.size() >= 2 && file.front() == '`' && file.back() == '`') {
      file = file.substr(1, file.size() - 2);
    }
    if (pathEndsWith(mesh, std::filesystem::path(file).lexically_normal())) {
      return cells[1] + " (" + file + "), " + cells[2] + ", " + cells[3];
    }
  }
  return "";
}

std::string meshCredit(const std::string& mesh_path) {
  return meshCredit(mesh_path, generated::kMeshesReadme);
}

nlohmann::json flightMetrics(const FlyRun& run) {
  const FlightReport& r = run.report;
  const PlanAttempt* plan = firstPlan(r);
  const bool planned = plan != nullptr && plan->result.status == planner::PlannerStatus::kExact;
  nlohmann::json j;
  j["success"] = r.success;
  j["failure"] = r.failure;
  j["exit_code"] = r.exit_code;
  j["collisions"] = r.collisions;
  j["min_clearance_m"] = std::isfinite(r.min_clearance_m) ? r.min_clearance_m : -1.0;
  j["min_clearance_at"] = {r.min_clearance_at.x(), r.min_clearance_at.y(), r.min_clearance_at.z()};
  j["left_region"] = r.left_region;
  j["left_region_at"] = r.left_region_at
                            ? nlohmann::json::array({r.left_region_at->x(), r.left_region_at->y(),
                                                     r.left_region_at->z()})
                            : nlohmann::json(nullptr);
  j["left_region_time_s"] = r.left_region > 0 ? nlohmann::json(r.left_region_time_s)
                                              : nlohmann::json(nullptr);
  j["path_cost_m"] = planned ? plan->result.stats.cost_m : 0.0;
  j["path_cost_found_m"] = planned ? plan->result.stats.cost_found_m : 0.0;
  j["flown_length_m"] = r.return_length_m;
  j["explore_length_m"] = r.explore_length_m;
  j["flight_time_s"] = r.flight_time_s;
  j["explore_time_s"] = r.explore_time_s;
  j["wall_time_s"] = r.timing.wall_s;
  j["plan_find_s"] = plan ? plan->result.stats.find_s : 0.0;
  j["plan_shorten_s"] = plan ? plan->result.stats.shorten_s : 0.0;
  j["plan_status"] = plan ? planner::toString(plan->result.status) : "not planned";
  j["replans"] = r.replans;
  // A return abandoned in flight: braked along the path and hovering (a safe stop), and where.
  j["stopped"] = r.stopped;
  j["stopped_at"] = r.stopped ? nlohmann::json::array({r.stopped_at.x(), r.stopped_at.y(),
                                                        r.stopped_at.z()})
                              : nlohmann::json(nullptr);
  // Injected faults (FaultOptions): sweeps lost and phantom obstacles.
  j["sweeps_dropped"] = r.sweeps_dropped;
  j["phantoms"] = r.phantoms;
  j["margin_fallbacks"] = r.margin_fallbacks;
  j["seed"] = run.scenario.planner.seed;
  // delta_m: the delta of the first plan; with `delta: auto` the one its search chose (null
  // when it found no path), delta_auto true and each plan's search under plans[].delta_search.
  const bool delta_auto = run.scenario.planner.delta_auto;
  const double first_delta_m = plannedDelta_m(run, plan);
  j["delta_m"] = first_delta_m > 0.0 ? nlohmann::json(first_delta_m) : nlohmann::json(nullptr);
  j["delta_auto"] = delta_auto;
  // With delta auto: the delta model file it used (null: the search at plan time).
  j["delta_model"] = delta_auto && !run.scenario.planner.delta_model_file.empty()
                         ? nlohmann::json(run.scenario.planner.delta_model_file)
                         : nlohmann::json(nullptr);
  // g_t = c / v + t (Petit & Lussier Desbiens, SMC 2021, eq. 7) of the first plan: c its cost,
  // v the speed the return is flown at (uav.max_speed_mps), t the wall-clock time of its
  // solve() (with delta auto, every candidate's run; the planning map's update is not in it).
  j["plan_solve_s"] = plan ? plan->solve_s : 0.0;
  j["g_t_speed_mps"] = run.scenario.uav.max_speed_mps;
  j["g_t_s"] = planned ? nlohmann::json(plan->result.stats.cost_m / run.scenario.uav.max_speed_mps +
                                        plan->solve_s)
                       : nlohmann::json(nullptr);
  nlohmann::json plans = nlohmann::json::array();
  for (const PlanAttempt& a : r.plans) {
    const bool exact = a.result.status == planner::PlannerStatus::kExact;
    nlohmann::json p = {{"sim_time_s", a.sim_time_s},
                        {"status", planner::toString(a.result.status)},
                        {"cost_m", exact ? nlohmann::json(a.result.stats.cost_m) : nlohmann::json()},
                        {"solve_s", a.solve_s},
                        {"margin_m", a.margin_m}};
    const double d = plannedDelta_m(run, &a);
    p["delta_m"] = d > 0.0 ? nlohmann::json(d) : nlohmann::json(nullptr);
    if (a.delta_selection) p["delta_search"] = deltaSelectionJson(*a.delta_selection);
    plans.push_back(std::move(p));
  }
  j["plans"] = std::move(plans);
  j["planner"] = run.planner_name;
  j["world"] = std::filesystem::path(run.world_path).stem().string();
  j["world_file"] = run.scenario.file;
  if (const std::string credit = meshCredit(run.scenario.mesh); !credit.empty()) {
    j["mesh_credit"] = credit;
  }
  j["uav_radius_m"] = run.scenario.uav.radius_m;
  j["safety_margin_m"] = run.scenario.uav.safety_margin_m;
  if (run.scenario.best_known) {
    j["best_known_cost_m"] = run.scenario.best_known->cost_m;
    if (planned) {
      j["cost_above_best_known"] = plan->result.stats.cost_m / run.scenario.best_known->cost_m - 1.0;
    }
  }
  if (plan) {
    const auto& s = plan->result.stats;
    j["plan"] = {{"nodes_a", s.nodes_a},
                 {"nodes_b", s.nodes_b},
                 {"waypoints", s.waypoints},
                 {"waypoints_found", s.waypoints_found},
                 {"segment_checks", s.segment_checks},
                 {"point_checks", s.point_checks},
                 {"samples", s.samples}};
  }
  const octomap::OcTree& tree = run.flight.mapper().tree();
  const MapVolumes vol = mapVolumes(tree);
  j["map"] = {{"resolution_m", tree.getResolution()},
              {"occupied_m3", vol.occupied_m3},
              {"free_m3", vol.free_m3},
              {"free_outside_region_m3", freeOutsideRegion_m3(tree, run.world)},
              {"leaves", tree.getNumLeafNodes()},
              {"sweeps", r.sweeps},
              {"rays", r.rays}};
  j["timing_s"] = {{"lidar", r.timing.lidar_s},
                   {"mapping", r.timing.mapping_s},
                   {"planning_map", r.timing.planning_map_s},
                   {"planning", r.timing.planning_s},
                   {"truth", r.timing.truth_s},
                   {"mission", r.timing.wall_s}};
  j["real_time_factor"] = r.timing.wall_s > 0.0 ? r.flight_time_s / r.timing.wall_s : 0.0;
  return j;
}

render::Scene flightScene(const FlyRun& run, bool voxels) {
  render::Scene scene;
  scene.meshes.push_back(renderMesh(run.world.mesh()));
  if (voxels) {
    // One set per leaf size: pruned leaves are larger than the resolution. All are named "map" so
    // that they toggle together.
    const octomap::OcTree& tree = run.flight.mapper().tree();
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
  if (run.report.trajectory.size() >= 2) {
    render::Polyline flown;
    flown.name = "trajectory";
    flown.color = render::colors::kTrajectory;
    flown.width_px = 2.0F;
    flown.points.reserve(run.report.trajectory.size());
    for (const auto& s : run.report.trajectory) flown.points.push_back(s.position);
    scene.polylines.push_back(std::move(flown));
  }
  if (const PlanAttempt* plan = firstPlan(run.report)) {
    render::LineSet a;
    a.name = "tree_a";
    a.segments = plan->tree_a_edges;
    a.color = render::colors::kTreeA;
    render::LineSet b;
    b.name = "tree_b";
    b.segments = plan->tree_b_edges;
    b.color = render::colors::kTreeB;
    if (!a.segments.empty()) scene.lines.push_back(std::move(a));
    if (!b.segments.empty()) scene.lines.push_back(std::move(b));
    if (plan->raw_path.size() >= 2) {
      render::Polyline raw;
      raw.name = "raw_path";
      raw.points = plan->raw_path;
      raw.color = render::colors::kRawPath;
      raw.width_px = 3.0F;
      scene.polylines.push_back(std::move(raw));
    }
    if (plan->result.path.size() >= 2) {
      render::Polyline rope;
      rope.name = "rope_path";
      rope.points = plan->result.path;
      rope.color = render::colors::kRopePath;
      rope.width_px = 5.0F;
      scene.polylines.push_back(std::move(rope));
    }
  }
  const double marker_m = std::max(0.4, run.scenario.uav.radius_m * 1.5);
  render::MarkerSet home;
  home.name = "home";
  // The return goal (the scenario's home unless rope_fly was given --home).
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
  if (r.trajectory.size() >= 2) {
    render::GltfAttribute time{"trajectory", "_TIME", {}};
    render::GltfAttribute clearance{"trajectory", "_CLEARANCE", {}};
    time.values.reserve(r.trajectory.size());
    clearance.values.reserve(r.trajectory.size());
    for (const TrajectorySample& t : r.trajectory) {
      time.values.push_back(static_cast<float>(t.time_s));
      // Capped at 1 km: a sample that far from every wall is free all the same.
      clearance.values.push_back(static_cast<float>(run.world.clearance_m(t.position, 1000.0)));
    }
    options.attributes = {std::move(time), std::move(clearance)};
  }
  nlohmann::json events = nlohmann::json::array();
  if (r.explore_time_s > 0.0) {
    events.push_back({{"t", r.explore_time_s}, {"what", "reached mission_end"}});
  }
  for (std::size_t i = 0; i < r.plans.size(); ++i) {
    const PlanAttempt& a = r.plans[i];
    const bool exact = a.result.status == planner::PlannerStatus::kExact;
    nlohmann::json e = {{"t", a.sim_time_s},
                        {"what", i == 0 ? std::string("plan home")
                                        : "replan " + std::to_string(i)},
                        {"status", planner::toString(a.result.status)},
                        {"cost_m", exact ? nlohmann::json(a.result.stats.cost_m)
                                         : nlohmann::json(nullptr)},
                        {"start", vec3Json(a.start)},
                        {"goal", vec3Json(a.goal)}};
    if (i > 0 && a.result.path.size() >= 2) e["node"] = "replan_" + std::to_string(i);
    events.push_back(std::move(e));
  }
  if (r.stopped) {
    events.push_back({{"t", r.flight_time_s}, {"what", "stopped, hovering"},
                      {"at", vec3Json(r.stopped_at)}});
  } else {
    events.push_back({{"t", r.flight_time_s},
                      {"what", r.success ? "landed at home" : "mission ended: " + r.failure}});
  }
  const PlanAttempt* first = firstPlan(r);
  nlohmann::json extras = {
      {"rope_flight", 1},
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
      {"events", std::move(events)}};
  options.scene_extras_json = extras.dump();
  return render::encodeGlb(scene, options);
}

std::string viewerHtml(const std::vector<std::uint8_t>& glb, const nlohmann::json& metrics) {
  if (!viewer_assets::available()) return {};
  const auto text = viewerTemplate();
  std::ostringstream page;
  writeViewerHtml(page, text, glb, metrics);
  return std::move(page).str();
}

void writeFlightOutputs(const FlyRun& run, bool render_images) {
  const FlightReport& r = run.report;
  writeCsv(join(run.out_dir, "trajectory.csv"), "t,x,y,z", [&](std::ostream& out) {
    for (const auto& s : r.trajectory) {
      out << s.time_s << ',' << s.position.x() << ',' << s.position.y() << ',' << s.position.z()
          << '\n';
    }
  });
  const PlanAttempt* plan = firstPlan(r);
  const std::string path_csv = join(run.out_dir, "path.csv");
  if (plan != nullptr && plan->result.status == planner::PlannerStatus::kExact) {
    writeCsv(path_csv, "x,y,z", [&](std::ostream& out) {
      for (const auto& p : plan->result.path) out << p.x() << ',' << p.y() << ',' << p.z() << '\n';
    });
  } else {
    removeStaleOutputs(run.out_dir, {"path.csv"});
  }
  run.flight.mapper().save(join(run.out_dir, "map.bt"));

  if (!run.cloud.empty()) savePcd(run.cloud, join(run.out_dir, "cloud.pcd"));

  nlohmann::json metrics = flightMetrics(run);
  const auto write_metrics = [&] {
    writeFileAtomically(join(run.out_dir, "metrics.json"),
                        [&](std::ostream& out) { out << metrics.dump(2) << '\n'; });
  };
  write_metrics();

  {
    // In a scope of its own: the glb is freed before the renders.
    const std::vector<std::uint8_t> glb = flightGlb(run);
    writeFileAtomically(join(run.out_dir, "scene.glb"), [&](std::ostream& out) {
      out.write(reinterpret_cast<const char*>(glb.data()),
                static_cast<std::streamsize>(glb.size()));
    });
    if (viewer_assets::available()) {
      // Cut before the file is opened: a template lacking a marker leaves no viewer.html.
      const auto text = viewerTemplate();
      writeFileAtomically(join(run.out_dir, "viewer.html"),
                          [&](std::ostream& out) { writeViewerHtml(out, text, glb, metrics); });
    } else {
      removeStaleOutputs(run.out_dir, {"viewer.html"});
      std::cerr << "rope_fly: warning: no viewer.html: this build found no three.js "
                   "(libjs-three)\n";
    }
  }
  if (!render_images) return;

  const auto t0 = std::chrono::steady_clock::now();
  render::Renderer renderer;
  std::vector<render::ReportView> views;
  const FlightViews fv = flightViews(run, static_cast<double>(renderer.options().width_px) /
                                              renderer.options().height_px);
  // A public mesh is credited on every image that shows it (meshes/README.md).
  const std::string credit = meshCredit(run.scenario.mesh);
  for (const render::PlannedView& v : fv.plan.views) {
    render::Image image = renderer.render(fv.scene, v.camera);
    render::stampCredit(image, credit);
    savePngAtomically(image, join(run.out_dir, "render_" + v.slot + ".png"));
    views.push_back({v.caption, std::move(image)});
  }
  render::Image map_image = renderer.render(fv.map_scene, fv.plan.map.camera);
  render::stampCredit(map_image, credit);
  savePngAtomically(map_image, join(run.out_dir, "render_map.png"));
  views.push_back({fv.plan.map.caption, std::move(map_image)});

  std::vector<render::ReportLine> lines;
  const auto& j = metrics;
  lines.push_back({"world", j["world"].get<std::string>()});
  lines.push_back({"result", r.success ? "landed at home" : "FAILED (metrics.json: failure)"});
  lines.push_back({"planner", run.planner_name});
  lines.push_back({"seed", std::to_string(run.scenario.planner.seed)});
  lines.push_back({"delta", deltaText(run, firstPlan(r))});
  lines.push_back({"return path cost", fixed(j["path_cost_m"].get<double>(), 2) + " m"});
  if (j.contains("cost_above_best_known")) {
    lines.push_back({"above best known",
                     fixed(100.0 * j["cost_above_best_known"].get<double>(), 2) + " %"});
  }
  lines.push_back({"first path cost", fixed(j["path_cost_found_m"].get<double>(), 2) + " m"});
  lines.push_back({"find / shorten", fixed(1e3 * j["plan_find_s"].get<double>(), 2) + " / " +
                                         fixed(1e3 * j["plan_shorten_s"].get<double>(), 2) + " ms"});
  lines.push_back({"replans", std::to_string(r.replans)});
  lines.push_back({"min clearance", fixed(j["min_clearance_m"].get<double>(), 3) + " m (radius " +
                                        fixed(run.scenario.uav.radius_m, 2) + " m)"});
  lines.push_back({"contacts", std::to_string(r.collisions)});
  lines.push_back({"flown home", fixed(r.return_length_m, 2) + " m"});
  lines.push_back({"mission time", fixed(r.flight_time_s, 1) + " s simulated, " +
                                       fixed(r.timing.wall_s, 1) + " s wall"});
  lines.push_back({"map", fixed(j["map"]["resolution_m"].get<double>(), 2) + " m, " +
                              std::to_string(r.sweeps) + " sweeps"});
  const Eigen::Vector3d world_size = run.world.mesh().bounds().sizes();
  lines.push_back({"world shape", render::toString(fv.plan.shape) + ", " +
                                      fixed(world_size.x(), 0) + " x " +
                                      fixed(world_size.y(), 0) + " x " +
                                      fixed(world_size.z(), 0) + " m"});
  const double render_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The map insertion runs beside the lidar: the line says the two times overlap.
  lines.push_back(render::lidarMapWallLine(r.timing.lidar_s, r.timing.mapping_s));
  lines.push_back({"wall: plan / render",
                   fixed(r.timing.planning_s + r.timing.planning_map_s, 2) + " / " +
                       fixed(render_s, 1) + " s"});
  render::Report sheet;
  sheet.title = "rope: return to home, " + j["world"].get<std::string>();
  sheet.views = std::move(views);
  sheet.lines = std::move(lines);
  sheet.legend = render::fig4Legend();
  sheet.legend.push_back({"flown trajectory", render::colors::kTrajectory});
  render::Image report = render::composeReport(sheet);
  render::stampCredit(report, credit, 22.0);
  savePngAtomically(report, join(run.out_dir, "report.png"));
  metrics["timing_s"]["render"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_metrics();
}

void removeFlightOutputs(const std::string& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return;
  removeStaleOutputs(dir, {"metrics.json", "path.csv", "trajectory.csv", "map.bt", "cloud.pcd",
                           "render_side.png", "render_top.png", "render_oblique.png",
                           "render_map.png", "report.png", "scene.glb", "viewer.html"});
}

void writeFailureMetrics(const std::string& dir, const std::string& world_path,
                         const std::string& failure, int exit_code) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return;
  nlohmann::json j;
  j["success"] = false;
  j["failure"] = failure;
  j["exit_code"] = exit_code;
  j["world"] = std::filesystem::path(world_path).stem().string();
  j["world_file"] = world_path;
  writeFileAtomically(join(dir, "metrics.json"),
                      [&](std::ostream& out) { out << j.dump(2) << '\n'; });
}

void printSummary(const FlyRun& run, std::ostream& out) {
  const FlightReport& r = run.report;
  const nlohmann::json j = flightMetrics(run);
  out << "world " << j["world"].get<std::string>() << ", planner " << run.planner_name << ", seed "
      << run.scenario.planner.seed << ", delta " << deltaText(run, firstPlan(r)) << '\n';
  if (const std::string credit = meshCredit(run.scenario.mesh); !credit.empty()) {
    out << "mesh " << credit << '\n';
  }
  for (const PlanAttempt& a : r.plans) {
    if (!a.delta_selection) continue;
    out << (a.delta_selection->by_model ? "delta model at t = " : "delta search at t = ")
        << fixed(a.sim_time_s, 1) << " s:";
    for (const planner::DeltaCandidate& c : a.delta_selection->candidates) {
      out << ' ' << fixed(c.delta_m, 2) << " m ";
      if (!c.ran) {
        out << "not run;";
      } else if (c.status != planner::PlannerStatus::kExact) {
        out << planner::toString(c.status) << ';';
      } else {
        out << fixed(c.cost_m, 3) << " m in " << fixed(1e3 * c.time_s, 2) << " ms;";
      }
    }
    out << " chose " << (a.delta_selection->chosen >= 0
                             ? fixed(a.delta_selection->chosen_delta_m, 2) + " m"
                             : std::string("none"))
        << " (" << fixed(1e3 * a.solve_s, 2) << " ms in all)\n";
  }
  out << (r.success ? "success" : "FAILED: " + r.failure) << '\n';
  out << "return path cost " << fixed(j["path_cost_m"].get<double>(), 3) << " m, flown "
      << fixed(r.return_length_m, 3) << " m, replans " << r.replans << '\n';
  out << "find " << fixed(1e3 * j["plan_find_s"].get<double>(), 3) << " ms, shorten "
      << fixed(1e3 * j["plan_shorten_s"].get<double>(), 3) << " ms, solve "
      << fixed(1e3 * j["plan_solve_s"].get<double>(), 3) << " ms";
  if (!j["g_t_s"].is_null()) {
    out << ", g_t " << fixed(j["g_t_s"].get<double>(), 3) << " s (v "
        << fixed(run.scenario.uav.max_speed_mps, 2) << " m/s)";
  }
  out << '\n';
  out << "min clearance " << fixed(j["min_clearance_m"].get<double>(), 3) << " m, contacts "
      << r.collisions << ", left region " << r.left_region << '\n';
  out << "mission " << fixed(r.flight_time_s, 1) << " s simulated in " << fixed(r.timing.wall_s, 2)
      << " s wall (" << fixed(j["real_time_factor"].get<double>(), 2)
      << "x real time): lidar " << fixed(r.timing.lidar_s, 2) << " s, mapping "
      << fixed(r.timing.mapping_s, 2) << " s, planning map " << fixed(r.timing.planning_map_s, 2)
      << " s, planning " << fixed(r.timing.planning_s, 3) << " s, truth "
      << fixed(r.timing.truth_s, 2) << " s\n";
  out << "outputs in " << run.out_dir << '\n';
}

}  // namespace rope::sim
