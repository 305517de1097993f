#include "rope/sim/scenario.h"

#include "rope/sim/errors.h"
#include "rope/sim/limits.h"
#include "rope/sim/scenario_check.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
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
  r.onlyKeys(root, "", {"mesh", "home", "mission_end", "route", "lidar", "uav", "map", "planner",
                        "best_known"});

  Scenario s;
  s.file = path.lexically_normal().string();
  {
    const YAML::Node n = r.get(root, "mesh", "mesh");
    if (!n.IsScalar() || n.Scalar().empty()) r.fail("mesh", dump(n), "expected a file name");
    fs::path mesh = n.Scalar();
    if (mesh.is_relative()) mesh = path.parent_path() / mesh;
    mesh = mesh.lexically_normal();
    if (!fs::exists(mesh, ec) || fs::is_directory(mesh, ec)) {
      r.fail("mesh", n.Scalar(), "mesh file not found (looked for " + mesh.string() + ")");
    }
    s.mesh = mesh.string();
  }
  s.home = r.point(r.get(root, "home", "home"), "home");
  s.mission_end = r.point(r.get(root, "mission_end", "mission_end"), "mission_end");
  if (const YAML::Node route = root["route"]; route.IsDefined() && !route.IsNull()) {
    if (!route.IsSequence()) r.fail("route", dump(route), "expected a list of [x, y, z]");
    if (route.size() > limits::kMaxRoutePoints) {
      r.fail("route", std::to_string(route.size()) + " points",
             "more than the limit of " + std::to_string(limits::kMaxRoutePoints) + " points");
    }
    for (std::size_t i = 0; i < route.size(); ++i) {
      s.route.push_back(r.point(route[i], "route[" + std::to_string(i) + "]"));
    }
  }

  {
    const YAML::Node lidar = r.get(root, "lidar", "lidar");
    r.requireMap(lidar, "lidar");
    r.onlyKeys(lidar, "lidar", {"preset", "mount_tilt_deg", "mount_spin_rate_hz", "noise_sigma_m",
                                "dropout_probability"});
    const YAML::Node preset = r.get(lidar, "preset", "lidar.preset");
    const std::vector<std::string> names = {"os1-64", "os1-128", "vlp-16"};  // lidar.h presets
    if (!preset.IsScalar() ||
        std::find(names.begin(), names.end(), preset.Scalar()) == names.end()) {
      std::string list;
      for (const auto& p : names) list += (list.empty() ? "" : ", ") + p;
      r.fail("lidar.preset", dump(preset), "unknown lidar preset (expected one of: " + list + ")");
    }
    s.lidar.preset = preset.Scalar();
    const YAML::Node tilt = r.get(lidar, "mount_tilt_deg", "lidar.mount_tilt_deg");
    s.lidar.mount_tilt_deg = r.number(tilt, "lidar.mount_tilt_deg");
    if (s.lidar.mount_tilt_deg < 0.0 || s.lidar.mount_tilt_deg > 90.0) {
      r.fail("lidar.mount_tilt_deg", dump(tilt), "must be in [0, 90] degrees");
    }
    if (lidar["mount_spin_rate_hz"].IsDefined()) {
      s.lidar.mount_spin_rate_hz =
          r.ranged(lidar, "mount_spin_rate_hz", "lidar", limits::kSpinRate_hz);
    }
    s.lidar.noise_sigma_m = r.ranged(lidar, "noise_sigma_m", "lidar", limits::kNoiseSigma_m);
    const YAML::Node drop = r.get(lidar, "dropout_probability", "lidar.dropout_probability");
    s.lidar.dropout_probability = r.number(drop, "lidar.dropout_probability");
    if (s.lidar.dropout_probability < 0.0 || s.lidar.dropout_probability > 1.0) {
      r.fail("lidar.dropout_probability", dump(drop), "must be a probability in [0, 1]");
    }
  }
  {
    const YAML::Node uav = r.get(root, "uav", "uav");
    r.requireMap(uav, "uav");
    r.onlyKeys(uav, "uav", {"radius_m", "safety_margin_m", "speed_mps", "max_speed_mps",
                            "max_accel_mps2"});
    s.uav.radius_m = r.ranged(uav, "radius_m", "uav", limits::kRadius_m);
    s.uav.safety_margin_m = r.ranged(uav, "safety_margin_m", "uav", limits::kMargin_m);
    s.uav.speed_mps = r.ranged(uav, "speed_mps", "uav", limits::kSpeed_mps);
    s.uav.max_speed_mps = r.ranged(uav, "max_speed_mps", "uav", limits::kSpeed_mps);
    if (s.uav.max_speed_mps < s.uav.speed_mps) {
      r.fail("uav.max_speed_mps", dump(uav["max_speed_mps"]),
             "must not be below uav.speed_mps (" + dump(uav["speed_mps"]) + ")");
    }
    s.uav.max_accel_mps2 = r.ranged(uav, "max_accel_mps2", "uav", limits::kAccel_mps2);
  }
  {
    const YAML::Node map = r.get(root, "map", "map");
    r.requireMap(map, "map");
    r.onlyKeys(map, "map", {"resolution_m", "unknown_is_blocked", "max_clear_range_m"});
    s.map.resolution_m = r.ranged(map, "resolution_m", "map", limits::kMapResolution_m);
    const YAML::Node blocked = r.get(map, "unknown_is_blocked", "map.unknown_is_blocked");
    try {
      if (!blocked.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "not a scalar");
      s.map.unknown_is_blocked = blocked.as<bool>();
    } catch (const YAML::Exception&) {
      r.fail("map.unknown_is_blocked", dump(blocked), "expected true or false");
    }
    s.map.max_clear_range_m = r.ranged(map, "max_clear_range_m", "map", limits::kClearRange_m);
  }
  {
    const YAML::Node planner = r.get(root, "planner", "planner");
    r.requireMap(planner, "planner");
    r.onlyKeys(planner, "planner", {"delta_m", "seed", "time_limit_s"});
    s.planner.delta_m = r.ranged(planner, "delta_m", "planner", limits::kDelta_m);
    const YAML::Node seed = r.get(planner, "seed", "planner.seed");
    try {
      if (!seed.IsScalar() || seed.Scalar().find_first_not_of("0123456789") != std::string::npos) {
        throw YAML::Exception(YAML::Mark::null_mark(), "not an unsigned integer");
      }
      s.planner.seed = seed.as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      r.fail("planner.seed", dump(seed), "expected a non-negative integer");
    }
    s.planner.time_limit_s = r.ranged(planner, "time_limit_s", "planner", limits::kTimeLimit_s);
  }
  if (const YAML::Node best = root["best_known"]; best.IsDefined() && !best.IsNull()) {
    r.requireMap(best, "best_known");
    r.onlyKeys(best, "best_known", {"cost_m", "how"});
    BestKnown b;
    b.cost_m = r.ranged(best, "cost_m", "best_known", limits::kCost_m);
    const YAML::Node how = r.get(best, "how", "best_known.how");
    if (!how.IsScalar()) r.fail("best_known.how", dump(how), "expected text");
    b.how = how.Scalar();
    s.best_known = b;
  }
  return s;
}

Scenario loadScenario(const std::string& yaml_path, const MeshWorld& world) {
  Scenario s = parseScenario(yaml_path);
  const ScenarioCheck check = checkScenario(s, world);
  if (!check.ok()) throw scenarioProblemsError(yaml_path, check.problems);
  return s;
}

Scenario loadScenario(const std::string& yaml_path) {
  return loadScenarioWithWorld(yaml_path).scenario;
}

MeshWorld loadScenarioWorld(const Scenario& parsed) {
  try {
    return MeshWorld::load(parsed.mesh);
  } catch (const InputError& e) {
    throw InputError(parsed.file, "mesh", parsed.mesh, std::string("bad mesh: ") + e.what());
  }
}

LoadedScenario loadScenarioWithWorld(const std::string& yaml_path) {
  Scenario parsed = parseScenario(yaml_path);
  MeshWorld world = loadScenarioWorld(parsed);
  Scenario s = loadScenario(yaml_path, world);
  return LoadedScenario{std::move(s), std::move(world)};
}

}  // namespace rope::sim
