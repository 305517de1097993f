#include "rope/sim/scenario/scenario.h"

#include "rope/sim/scenario/delta_model.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/core/limits.h"
#include "rope/sim/scenario/scenario_check.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <set>
#include <sstream>

namespace rope::sim {
namespace {

namespace fs = std::filesystem;

std::string dump(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "";
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

// Reads one scenario file, remembering the file name for every error.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& value,
                         const std::string& problem) const {
    throw InputError(file_, field, value, problem);
  }

  void requireMap(const YAML::Node& n, const std::string& field) const {
    if (!n.IsMap()) fail(field, dump(n), "expected a mapping");
  }

  void onlyKeys(const YAML::Node& n, const std::string& prefix,
                const std::set<std::string>& allowed) const {
    for (const auto& kv : n) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : dump(kv.first);
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(prefix.empty() ? key : prefix + "." + key, dump(kv.second),
             "unknown key (expected one of: " + list + ")");
      }
    }
  }

  [[nodiscard]] YAML::Node get(const YAML::Node& parent, const std::string& key,
                               const std::string& field) const {
    const YAML::Node n = parent[key];
    if (!n.IsDefined() || n.IsNull()) fail(field, "", "missing field");
    return n;
  }

  [[nodiscard]] double number(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(field, dump(n), "expected a number");
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(field, dump(n), "expected a number");
    }
    if (!std::isfinite(v)) fail(field, dump(n), "must be finite");
    return v;
  }

  // A number in the documented range `r` (limits.h); the message quotes the YAML text.
  [[nodiscard]] double ranged(const YAML::Node& parent, const std::string& key,
                              const std::string& prefix, const Range& r) const {
    const std::string field = prefix + "." + key;
    const YAML::Node n = get(parent, key, field);
    const double v = number(n, field);
    checkRange(r, v, dump(n), file_, field);
    return v;
  }

  [[nodiscard]] Eigen::Vector3d point(const YAML::Node& n, const std::string& field) const {
    if (!n.IsSequence() || n.size() != 3) fail(field, dump(n), "expected [x, y, z]");
    Eigen::Vector3d p;
    for (std::size_t k = 0; k < 3; ++k) {
      const std::string f = field + "[" + std::to_string(k) + "]";
      p[static_cast<int>(k)] = number(n[k], f);
      checkRange(limits::kCoordinate_m, p[static_cast<int>(k)], dump(n[k]), file_, f);
    }
    return p;
  }

  [[nodiscard]] const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// The sections of a scenario file, each checked as it is read (parseScenario).

std::string parseMeshPath(const Reader& r, const YAML::Node& root, const fs::path& path) {
  std::error_code ec;
  const YAML::Node n = r.get(root, "mesh", "mesh");
  if (!n.IsScalar() || n.Scalar().empty()) r.fail("mesh", dump(n), "expected a file name");
  fs::path mesh = n.Scalar();
  if (mesh.is_relative()) mesh = path.parent_path() / mesh;
  mesh = mesh.lexically_normal();
  if (!fs::exists(mesh, ec) || fs::is_directory(mesh, ec)) {
    r.fail("mesh", n.Scalar(), "mesh file not found (looked for " + mesh.string() + ")");
  }
  return mesh.string();
}

std::vector<Eigen::Vector3d> parseRoute(const Reader& r, const YAML::Node& route) {
  std::vector<Eigen::Vector3d> points;
  if (!route.IsSequence()) r.fail("route", dump(route), "expected a list of [x, y, z]");
  if (route.size() > limits::kMaxRoutePoints) {
    r.fail("route", std::to_string(route.size()) + " points",
           "more than the limit of " + std::to_string(limits::kMaxRoutePoints) + " points");
  }
  for (std::size_t i = 0; i < route.size(); ++i) {
    points.push_back(r.point(route[i], "route[" + std::to_string(i) + "]"));
  }
  return points;
}

LidarOptions parseLidar(const Reader& r, const YAML::Node& root) {
  LidarOptions o;
  const YAML::Node lidar = r.get(root, "lidar", "lidar");
  r.requireMap(lidar, "lidar");
  r.onlyKeys(
      lidar, "lidar",
      {"preset", "mount_tilt_deg", "mount_spin_rate_hz", "noise_sigma_m", "dropout_probability"});
  const YAML::Node preset = r.get(lidar, "preset", "lidar.preset");
  const std::vector<std::string> names = {"os1-64", "os1-128", "vlp-16"};  // lidar.h presets
  if (!preset.IsScalar() || std::find(names.begin(), names.end(), preset.Scalar()) == names.end()) {
    std::string list;
    for (const auto& p : names) list += (list.empty() ? "" : ", ") + p;
    r.fail("lidar.preset", dump(preset), "unknown lidar preset (expected one of: " + list + ")");
  }
  o.preset = preset.Scalar();
  const YAML::Node tilt = r.get(lidar, "mount_tilt_deg", "lidar.mount_tilt_deg");
  o.mount_tilt_deg = r.number(tilt, "lidar.mount_tilt_deg");
  if (o.mount_tilt_deg < 0.0 || o.mount_tilt_deg > 90.0) {
    r.fail("lidar.mount_tilt_deg", dump(tilt), "must be in [0, 90] degrees");
  }
  if (lidar["mount_spin_rate_hz"].IsDefined()) {
    o.mount_spin_rate_hz = r.ranged(lidar, "mount_spin_rate_hz", "lidar", limits::kSpinRate_hz);
  }
  o.noise_sigma_m = r.ranged(lidar, "noise_sigma_m", "lidar", limits::kNoiseSigma_m);
  const YAML::Node drop = r.get(lidar, "dropout_probability", "lidar.dropout_probability");
  o.dropout_probability = r.number(drop, "lidar.dropout_probability");
  if (o.dropout_probability < 0.0 || o.dropout_probability > 1.0) {
    r.fail("lidar.dropout_probability", dump(drop), "must be a probability in [0, 1]");
  }
  return o;
}

UavOptions parseUav(const Reader& r, const YAML::Node& root) {
  UavOptions o;
  const YAML::Node uav = r.get(root, "uav", "uav");
  r.requireMap(uav, "uav");
  r.onlyKeys(uav, "uav",
             {"radius_m", "safety_margin_m", "speed_mps", "max_speed_mps", "max_accel_mps2"});
  o.radius_m = r.ranged(uav, "radius_m", "uav", limits::kRadius_m);
  o.safety_margin_m = r.ranged(uav, "safety_margin_m", "uav", limits::kMargin_m);
  o.speed_mps = r.ranged(uav, "speed_mps", "uav", limits::kSpeed_mps);
  o.max_speed_mps = r.ranged(uav, "max_speed_mps", "uav", limits::kSpeed_mps);
  if (o.max_speed_mps < o.speed_mps) {
    r.fail("uav.max_speed_mps", dump(uav["max_speed_mps"]),
           "must not be below uav.speed_mps (" + dump(uav["speed_mps"]) + ")");
  }
  o.max_accel_mps2 = r.ranged(uav, "max_accel_mps2", "uav", limits::kAccel_mps2);
  return o;
}

MapOptions parseMap(const Reader& r, const YAML::Node& root) {
  MapOptions o;
  const YAML::Node map = r.get(root, "map", "map");
  r.requireMap(map, "map");
  r.onlyKeys(map, "map",
             {"resolution_m", "unknown_is_blocked", "max_clear_range_m", "max_range_m"});
  o.resolution_m = r.ranged(map, "resolution_m", "map", limits::kMapResolution_m);
  const YAML::Node blocked = r.get(map, "unknown_is_blocked", "map.unknown_is_blocked");
  try {
    if (!blocked.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "not a scalar");
    o.unknown_is_blocked = blocked.as<bool>();
  } catch (const YAML::Exception&) {
    r.fail("map.unknown_is_blocked", dump(blocked), "expected true or false");
  }
  o.max_clear_range_m = r.ranged(map, "max_clear_range_m", "map", limits::kClearRange_m);
  if (map["max_range_m"].IsDefined()) {
    o.max_range_m = r.ranged(map, "max_range_m", "map", limits::kMaxRange_m);
  }
  return o;
}

PlannerOptions parsePlanner(const Reader& r, const YAML::Node& root,
                            const fs::path& scenario_path) {
  PlannerOptions o;
  const YAML::Node planner = r.get(root, "planner", "planner");
  r.requireMap(planner, "planner");
  r.onlyKeys(planner, "planner", {"delta_m", "seed", "time_limit_s", "name", "delta_model"});
  // A number, or `auto`: RRT-Rope picks delta at each query (PlannerOptions::delta_auto).
  const YAML::Node delta = r.get(planner, "delta_m", "planner.delta_m");
  if (delta.IsScalar() && delta.Scalar() == "auto") {
    o.delta_auto = true;
    o.delta_m = PlannerOptions::kAutoFallbackDelta_m;
  } else {
    if (!delta.IsScalar()) r.fail("planner.delta_m", dump(delta), "expected a number or auto");
    double v = 0.0;
    try {
      v = delta.as<double>();
    } catch (const YAML::Exception&) {
      r.fail("planner.delta_m", dump(delta),
             "expected a number in " + limits::kDelta_m.text() + " or auto");
    }
    if (!std::isfinite(v)) r.fail("planner.delta_m", dump(delta), "must be finite");
    checkRange(limits::kDelta_m, v, dump(delta), r.file(), "planner.delta_m");
    o.delta_m = v;
  }
  const YAML::Node seed = r.get(planner, "seed", "planner.seed");
  try {
    if (!seed.IsScalar() || seed.Scalar().find_first_not_of("0123456789") != std::string::npos) {
      throw YAML::Exception(YAML::Mark::null_mark(), "not an unsigned integer");
    }
    o.seed = seed.as<std::uint64_t>();
  } catch (const YAML::Exception&) {
    r.fail("planner.seed", dump(seed), "expected a non-negative integer");
  }
  o.time_limit_s = r.ranged(planner, "time_limit_s", "planner", limits::kTimeLimit_s);
  // The name's shape only: whether the registry knows it is the binaries' check (rope::sim does
  // not link the registry).
  const YAML::Node name = planner["name"];
  if (name.IsDefined()) {
    constexpr const char* kNameChars = "abcdefghijklmnopqrstuvwxyz0123456789-";
    if (!name.IsScalar() || name.Scalar().empty() ||
        name.Scalar().find_first_not_of(kNameChars) != std::string::npos) {
      r.fail("planner.name", dump(name),
             "expected a planner name such as rrt-rope (rope_fly --help lists them)");
    }
    o.name = name.Scalar();
  }
  // The model of delta auto: planner.delta_model (a file, relative to the scenario, or
  // `search`), else delta_model.json beside the scenario when there is one, else the search.
  // Its contents are read when a query chooses its delta (readDeltaModel names this file).
  const YAML::Node model = planner["delta_model"];
  std::error_code ec;
  if (model.IsDefined() && !model.IsNull()) {
    if (!model.IsScalar() || model.Scalar().empty()) {
      r.fail("planner.delta_model", dump(model), "expected a file name or search");
    }
    if (model.Scalar() != "search") {
      fs::path f = model.Scalar();
      if (f.is_relative()) f = scenario_path.parent_path() / f;
      f = f.lexically_normal();
      if (!fs::exists(f, ec) || fs::is_directory(f, ec)) {
        r.fail("planner.delta_model", model.Scalar(),
               "delta model file not found (looked for " + f.string() + ")");
      }
      o.delta_model_file = f.string();
    }
  } else if (const fs::path beside = scenario_path.parent_path() / kDeltaModelFileName;
             fs::exists(beside, ec) && !fs::is_directory(beside, ec)) {
    o.delta_model_file = beside.lexically_normal().string();
  }
  return o;
}

BestKnown parseBestKnown(const Reader& r, const YAML::Node& best) {
  r.requireMap(best, "best_known");
  r.onlyKeys(best, "best_known", {"cost_m", "how"});
  BestKnown b;
  b.cost_m = r.ranged(best, "cost_m", "best_known", limits::kCost_m);
  const YAML::Node how = r.get(best, "how", "best_known.how");
  if (!how.IsScalar()) r.fail("best_known.how", dump(how), "expected text");
  b.how = how.Scalar();
  return b;
}

MeshOptions parseMeshOptions(const Reader& r, const YAML::Node& mo) {
  MeshOptions options;
  r.requireMap(mo, "mesh_options");
  r.onlyKeys(mo, "mesh_options",
             {"up_axis", "flip_winding", "scale", "transform", "min_component_triangles",
              "min_component_size_m", "encloses"});
  MeshOptions& o = options;
  if (const YAML::Node n = mo["up_axis"]; n.IsDefined()) {
    if (!n.IsScalar()) r.fail("mesh_options.up_axis", dump(n), "expected x, y, z, -x, -y or -z");
    o.up_axis = parseUpAxis(n.Scalar(), r.file(), "mesh_options.up_axis");
  }
  if (const YAML::Node n = mo["flip_winding"]; n.IsDefined()) {
    if (!n.IsScalar()) r.fail("mesh_options.flip_winding", dump(n), "expected auto, true or false");
    o.flip_winding = parseFlipWinding(n.Scalar(), r.file(), "mesh_options.flip_winding");
  }
  if (mo["scale"].IsDefined()) o.scale = r.ranged(mo, "scale", "mesh_options", limits::kMeshScale);
  if (const YAML::Node t = mo["transform"]; t.IsDefined() && !t.IsNull()) {
    r.requireMap(t, "mesh_options.transform");
    r.onlyKeys(t, "mesh_options.transform", {"rotation_rpy_deg", "translation_m"});
    if (t["rotation_rpy_deg"].IsDefined()) {
      o.rotation_rpy_deg =
          r.point(t["rotation_rpy_deg"], "mesh_options.transform.rotation_rpy_deg");
    }
    if (t["translation_m"].IsDefined()) {
      o.translation_m = r.point(t["translation_m"], "mesh_options.transform.translation_m");
    }
  }
  if (const YAML::Node n = mo["min_component_triangles"]; n.IsDefined()) {
    const std::string field = "mesh_options.min_component_triangles";
    if (!n.IsScalar() || n.Scalar().empty() ||
        n.Scalar().find_first_not_of("0123456789") != std::string::npos || n.Scalar().size() > 12) {
      r.fail(field, dump(n), "expected a non-negative integer");
    }
    o.min_component_triangles = std::stoull(n.Scalar());
  }
  if (const YAML::Node n = mo["encloses"]; n.IsDefined()) {
    if (!n.IsScalar()) r.fail("mesh_options.encloses", dump(n), "expected free_space or rock");
    o.encloses = parseMeshEncloses(n.Scalar(), r.file(), "mesh_options.encloses");
  }
  if (mo["min_component_size_m"].IsDefined()) {
    o.min_component_size_m =
        r.ranged(mo, "min_component_size_m", "mesh_options", limits::kComponentSize_m);
  }
  o.validate(r.file());
  return options;
}

Eigen::AlignedBox3d parseRegion(const Reader& r, const YAML::Node& reg) {
  r.requireMap(reg, "region");
  r.onlyKeys(reg, "region", {"min", "max", "floor_z", "ceiling_z"});
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::AlignedBox3d box(Eigen::Vector3d::Constant(-inf), Eigen::Vector3d::Constant(inf));
  if (reg["min"].IsDefined()) box.min() = r.point(reg["min"], "region.min");
  if (reg["max"].IsDefined()) box.max() = r.point(reg["max"], "region.max");
  if (reg["floor_z"].IsDefined()) {
    box.min().z() = std::max(box.min().z(), r.number(reg["floor_z"], "region.floor_z"));
  }
  if (reg["ceiling_z"].IsDefined()) {
    box.max().z() = std::min(box.max().z(), r.number(reg["ceiling_z"], "region.ceiling_z"));
  }
  if (reg.size() == 0) r.fail("region", dump(reg), "expected min, max, floor_z or ceiling_z");
  for (int k = 0; k < 3; ++k) {
    if (!(box.min()[k] < box.max()[k])) {
      r.fail("region", dump(reg),
             std::string("the region is empty along ") + static_cast<char>('x' + k) + " (min " +
                 numberText(box.min()[k]) + " >= max " + numberText(box.max()[k]) + ")");
    }
  }
  return box;
}

}  // namespace

Scenario parseScenario(const std::string& yaml_path) {
  std::error_code ec;
  const fs::path path = fs::absolute(yaml_path, ec);
  const Reader r(yaml_path);
  if (!fs::exists(path, ec)) r.fail("", "", "scenario file not found");
  if (fs::is_directory(path, ec)) r.fail("", "", "scenario path is a directory");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::BadFile&) {
    r.fail("", "", "scenario file cannot be opened for reading");
  } catch (const YAML::Exception& e) {
    r.fail("", "", std::string("not valid YAML: ") + e.what());
  }
  if (!root.IsMap()) r.fail("", dump(root), "expected a mapping at the top level");
  r.onlyKeys(root, "",
             {"mesh", "home", "mission_end", "route", "lidar", "uav", "map", "planner",
              "best_known", "mesh_options", "region"});

  Scenario s;
  s.file = path.lexically_normal().string();
  s.mesh = parseMeshPath(r, root, path);
  s.home = r.point(r.get(root, "home", "home"), "home");
  s.mission_end = r.point(r.get(root, "mission_end", "mission_end"), "mission_end");
  if (const YAML::Node route = root["route"]; route.IsDefined() && !route.IsNull()) {
    s.route = parseRoute(r, route);
  }
  s.lidar = parseLidar(r, root);
  s.uav = parseUav(r, root);
  s.map = parseMap(r, root);
  s.planner = parsePlanner(r, root, path);
  if (const YAML::Node best = root["best_known"]; best.IsDefined() && !best.IsNull()) {
    s.best_known = parseBestKnown(r, best);
  }
  if (const YAML::Node mo = root["mesh_options"]; mo.IsDefined() && !mo.IsNull()) {
    s.mesh_options = parseMeshOptions(r, mo);
  }
  if (const YAML::Node reg = root["region"]; reg.IsDefined() && !reg.IsNull()) {
    s.region = parseRegion(r, reg);
  }
  return s;
}

namespace {

// checkScenario (scenario_check.h), every problem in one error naming `file` (the scenario file as
// the caller named it).
Scenario checkAgainst(Scenario s, const MeshWorld& world, const std::string& file) {
  const ScenarioCheck check = checkScenario(s, world);
  if (!check.ok()) throw scenarioProblemsError(file, check.problems);
  return s;
}

// loadScenarioWorld, with errors naming `file`.
MeshWorld worldOf(const Scenario& s, MeshOptionsReport* report, const std::string& file) {
  try {
    std::vector<Eigen::Vector3d> free_points{s.home};
    free_points.insert(free_points.end(), s.route.begin(), s.route.end());
    free_points.push_back(s.mission_end);
    TriangleMesh mesh = loadMesh(s.mesh);
    if (!s.mesh_options.identity()) {
      mesh = applyMeshOptions(std::move(mesh), s.mesh_options, free_points, report, file);
    } else if (report != nullptr) {
      // Nothing to apply; still say whether the mesh needs an option.
      (void)applyMeshOptions(mesh, s.mesh_options, free_points, report, file);
    }
    return MeshWorld(std::move(mesh), s.region, s.mesh_options.encloses);
  } catch (const InputError& e) {
    if (e.file() == file) throw;
    throw InputError(file, "mesh", s.mesh, std::string("bad mesh: ") + e.what());
  }
}

}  // namespace

Scenario loadScenario(const std::string& yaml_path, const MeshWorld& world) {
  return checkAgainst(parseScenario(yaml_path), world, yaml_path);
}

MeshWorld loadScenarioWorld(const Scenario& scenario, MeshOptionsReport* report) {
  return worldOf(scenario, report, scenario.file);
}

Scenario loadScenario(const std::string& yaml_path) {
  return loadScenarioWithWorld(yaml_path).scenario;
}

LoadedScenario loadScenarioWithWorld(const std::string& yaml_path,
                                     const std::function<void(Scenario&)>& edit) {
  Scenario parsed = parseScenario(yaml_path);
  if (edit) edit(parsed);
  MeshOptionsReport report;
  MeshWorld world = worldOf(parsed, &report, yaml_path);
  Scenario s = [&] {
    try {
      return checkAgainst(std::move(parsed), world, yaml_path);
    } catch (const InputError& e) {
      if (report.warnings.empty()) throw;
      // A point refused in a mesh the options warn about: say so in the same message.
      std::string hint;
      for (const auto& w : report.warnings) hint += (hint.empty() ? "" : "; ") + w;
      std::string problem = e.what();
      for (const std::string& part : {e.file(), e.field()}) {
        if (!part.empty() && problem.rfind(part + ": ", 0) == 0) problem.erase(0, part.size() + 2);
      }
      const std::string got = " (got '" + e.value() + "')";
      if (!e.value().empty() && problem.size() >= got.size() &&
          problem.compare(problem.size() - got.size(), got.size(), got) == 0) {
        problem.erase(problem.size() - got.size());
      }
      throw InputError(e.file(), e.field(), e.value(),
                       problem + " [the mesh options warn: " + hint + "]");
    }
  }();
  return LoadedScenario{std::move(s), std::move(world), std::move(report)};
}

}  // namespace rope::sim
