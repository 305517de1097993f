#include "rope/sim/scenario/scenario.h"

#include "rope/sim/scenario/delta_model.h"
#include "rope/sim/core/errors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace rope::sim {
namespace {

const std::string kMesh = std::string(ROPE_SOURCE_DIR) + "/meshes/env2.ply";

std::string baseYaml() {
  return "mesh: " + kMesh + R"(
home: [12.5, 0, 25.5]
mission_end: [0.5, -0.5, 3.5]
route:
  - [8, 0, 25.5]
  - [2, 0, 24]
lidar:
  preset: os1-64
  mount_tilt_deg: 45
  mount_spin_rate_hz: 0.5
  noise_sigma_m: 0.01
  dropout_probability: 0.0
uav:
  radius_m: 0.4
  safety_margin_m: 0.2
  speed_mps: 1.5
  max_speed_mps: 2.0
  max_accel_mps2: 1.0
map:
  resolution_m: 0.2
  unknown_is_blocked: true
  max_clear_range_m: 20
planner:
  delta_m: 0.6
  seed: 7
  time_limit_s: 5
best_known:
  cost_m: 27.3
  how: "grid search"
)";
}

std::string write(const std::string& name, const std::string& text) {
  std::ofstream(name) << text;
  return name;
}

// Replaces the first occurrence of `from` (which must exist).
std::string edit(const std::string& from, const std::string& to) {
  std::string s = baseYaml();
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

const MeshWorld& env2() {
  static const MeshWorld world = MeshWorld::load(kMesh);
  return world;
}

// Loading `text` fails with an InputError naming the file, the field and the value.
void expectError(const std::string& name, const std::string& text, const std::string& field,
                 const std::string& value, const std::string& problem) {
  const std::string file = write(name + ".yaml", text);
  try {
    (void)loadScenario(file, env2());
    ADD_FAILURE() << name << ": no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), file) << what;
    EXPECT_EQ(e.field(), field) << what;
    EXPECT_NE(what.find(file), std::string::npos) << what;
    EXPECT_NE(what.find(value), std::string::npos) << name << ": " << what;
    EXPECT_NE(what.find(problem), std::string::npos) << name << ": " << what;
  }
}

TEST(Scenario, LoadsEveryField) {
  const std::string file = write("good.yaml", baseYaml());
  const Scenario s = loadScenario(file);
  EXPECT_EQ(s.mesh, kMesh);
  EXPECT_TRUE(std::filesystem::path(s.file).is_absolute());
  EXPECT_EQ(s.home, Eigen::Vector3d(12.5, 0, 25.5));
  EXPECT_EQ(s.mission_end, Eigen::Vector3d(0.5, -0.5, 3.5));
  ASSERT_EQ(s.route.size(), 2U);
  EXPECT_EQ(s.route[1], Eigen::Vector3d(2, 0, 24));
  EXPECT_EQ(s.lidar.preset, "os1-64");
  EXPECT_DOUBLE_EQ(s.lidar.mount_tilt_deg, 45.0);
  EXPECT_DOUBLE_EQ(s.lidar.mount_spin_rate_hz, 0.5);
  EXPECT_DOUBLE_EQ(s.lidar.noise_sigma_m, 0.01);
  EXPECT_DOUBLE_EQ(s.lidar.dropout_probability, 0.0);
  EXPECT_DOUBLE_EQ(s.uav.radius_m, 0.4);
  EXPECT_DOUBLE_EQ(s.uav.safety_margin_m, 0.2);
  EXPECT_DOUBLE_EQ(s.clearance_m(), 0.6);
  EXPECT_DOUBLE_EQ(s.uav.speed_mps, 1.5);
  EXPECT_DOUBLE_EQ(s.uav.max_speed_mps, 2.0);
  EXPECT_DOUBLE_EQ(s.uav.max_accel_mps2, 1.0);
  EXPECT_DOUBLE_EQ(s.map.resolution_m, 0.2);
  EXPECT_TRUE(s.map.unknown_is_blocked);
  EXPECT_DOUBLE_EQ(s.map.max_clear_range_m, 20.0);
  EXPECT_DOUBLE_EQ(s.planner.delta_m, 0.6);
  EXPECT_EQ(s.planner.seed, 7U);
  EXPECT_DOUBLE_EQ(s.planner.time_limit_s, 5.0);
  ASSERT_TRUE(s.best_known.has_value());
  EXPECT_DOUBLE_EQ(s.best_known->cost_m, 27.3);
  EXPECT_EQ(s.best_known->how, "grid search");

  // The same through the overload that takes the world, and with its world.
  const Scenario t = loadScenario(file, env2());
  EXPECT_EQ(t.route, s.route);
  const LoadedScenario both = loadScenarioWithWorld(file);
  EXPECT_EQ(both.world.mesh().triangles.size(), env2().mesh().triangles.size());
}

// `delta_m: auto`: the planner chooses delta at each query; numbers still
// parse as before, and anything else names the field.
TEST(Scenario, DeltaAutoAndBadDeltas) {
  const Scenario fixed = loadScenario(write("delta_fixed.yaml", baseYaml()), env2());
  EXPECT_FALSE(fixed.planner.delta_auto);
  EXPECT_DOUBLE_EQ(fixed.planner.delta_m, 0.6);
  const Scenario half =
      loadScenario(write("delta_half.yaml", edit("delta_m: 0.6", "delta_m: 0.45")), env2());
  EXPECT_FALSE(half.planner.delta_auto);
  EXPECT_DOUBLE_EQ(half.planner.delta_m, 0.45);
  const Scenario chosen =
      loadScenario(write("delta_auto.yaml", edit("delta_m: 0.6", "delta_m: auto")), env2());
  EXPECT_TRUE(chosen.planner.delta_auto);
  EXPECT_DOUBLE_EQ(chosen.planner.delta_m, PlannerOptions::kAutoFallbackDelta_m);
  EXPECT_EQ(chosen.planner.seed, 7U);

  expectError("delta_fast", edit("delta_m: 0.6", "delta_m: fast"), "planner.delta_m", "'fast'",
              "expected a number in [0.0001, 100] m or auto");
  expectError("delta_auto_caps", edit("delta_m: 0.6", "delta_m: AUTO"), "planner.delta_m", "'AUTO'",
              "or auto");
  expectError("delta_quoted_empty", edit("delta_m: 0.6", "delta_m: \"\""), "planner.delta_m", "",
              "or auto");
  expectError("delta_list", edit("delta_m: 0.6", "delta_m: [auto]"), "planner.delta_m", "[auto]",
              "expected a number or auto");
  expectError("delta_missing", edit("  delta_m: 0.6\n", ""), "planner.delta_m", "",
              "missing field");
  expectError("delta_nan", edit("delta_m: 0.6", "delta_m: .nan"), "planner.delta_m", ".nan",
              "must be finite");
  expectError("delta_zero", edit("delta_m: 0.6", "delta_m: 0"), "planner.delta_m", "'0'",
              "must be in [0.0001, 100] m");
}

// The delta model of delta auto: planner.delta_model (relative to the scenario, or search),
// else delta_model.json beside the scenario, else none (the search); readDeltaModel reads the
// file and names the file and the field of what is wrong in it.
TEST(Scenario, DeltaModelFile) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::absolute("delta_model_dir");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string model = R"({"format": "rope-delta-model", "version": 1, "fitted_from": {},
 "points": [{"world": "a", "distance_m": 20, "speed_mps": 2, "delta_m": 0.5, "g_t_s": 10.1},
            {"world": "b", "distance_m": 40, "speed_mps": 2, "delta_m": 0.9}]})";
  const std::string none = (dir / "none.yaml").string();
  EXPECT_EQ(loadScenario(write(none, baseYaml()), env2()).planner.delta_model_file, "");
  write((dir / "delta_model.json").string(), model);
  const Scenario beside = loadScenario(none, env2());
  EXPECT_EQ(beside.planner.delta_model_file, (dir / "delta_model.json").string());
  // Points without a planner are rrt-rope's.
  const planner::DeltaModel m = readDeltaModel(beside.planner.delta_model_file, "rrt-rope").model;
  ASSERT_EQ(m.points.size(), 2u);
  EXPECT_DOUBLE_EQ(m.points[1].distance_m, 40.0);
  EXPECT_DOUBLE_EQ(m.deltaFor(30.0, 2.0), 0.7);
  const auto with = [](const std::string& value) {
    return edit("  delta_m: 0.6\n", "  delta_m: auto\n  delta_model: " + value + "\n");
  };
  write((dir / "other.json").string(), model);
  EXPECT_EQ(loadScenario(write((dir / "named.yaml").string(), with("other.json")), env2())
                .planner.delta_model_file,
            (dir / "other.json").string());
  EXPECT_EQ(loadScenario(write((dir / "search.yaml").string(), with("search")), env2())
                .planner.delta_model_file,
            "");
  expectError((dir / "missing").string(), with("gone.json"), "planner.delta_model", "gone.json",
              "delta model file not found");
  expectError((dir / "list").string(), with("[a]"), "planner.delta_model", "[a]",
              "expected a file name or search");

  // The file's own errors name it and the field.
  const auto expectModelError = [&](const std::string& name, const std::string& text,
                                    const std::string& field, const std::string& problem) {
    const std::string file = (dir / name).string();
    if (!text.empty()) write(file, text);
    try {
      (void)readDeltaModel(file, "rrt-rope");
      ADD_FAILURE() << name << ": no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), file) << e.what();
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
    }
  };
  const auto point = [](const std::string& p) {
    return R"({"format": "rope-delta-model", "version": 1, "points": [)" + p + "]}";
  };
  expectModelError("absent.json", "", "", "not found");
  expectModelError("garbage.json", "{\"format\": [", "", "not valid JSON");
  expectModelError("list.json", "[1, 2]", "", "JSON object");
  expectModelError("format.json", R"({"format": "csv", "version": 1, "points": []})", "format",
                   "rope-delta-model");
  expectModelError("version.json", R"({"format": "rope-delta-model", "version": 2})", "version",
                   "expected 1");
  expectModelError("empty.json", point(""), "points", "non-empty");
  expectModelError("nan.json", point(R"({"distance_m": .nan, "speed_mps": 2, "delta_m": 1})"),
                   "points[0].distance_m", "finite number > 0");
  expectModelError("text.json", point(R"({"distance_m": 3, "speed_mps": "fast", "delta_m": 1})"),
                   "points[0].speed_mps", "finite number > 0");
  expectModelError("nodelta.json", point(R"({"distance_m": 3, "speed_mps": 2})"),
                   "points[0].delta_m", "missing field");
  expectModelError("huge.json", point(R"({"distance_m": 3, "speed_mps": 2, "delta_m": 1e9})"),
                   "points[0].delta_m", "must be in [0.0001, 100] m");
  expectModelError("twice.json", point(R"({"distance_m": 3, "speed_mps": 2, "delta_m": 1},
                            {"distance_m": 3, "speed_mps": 2, "delta_m": 2})"),
                   "points[1]", "the same planner, distance_m and speed_mps");
  expectModelError("planner.json",
                   point(R"({"planner": [1], "distance_m": 3, "speed_mps": 2, "delta_m": 1})"),
                   "points[0].planner", "expected a planner name");
  // Each planner's points apart: two planners may share a (distance, speed); a planner with no
  // point gets an empty model and the list of those the file has.
  write((dir / "two.json").string(),
        point(R"({"planner": "rrt-rope-escape", "distance_m": 3, "speed_mps": 2, "delta_m": 1},
                 {"distance_m": 3, "speed_mps": 2, "delta_m": 0.2})"));
  const auto escape = readDeltaModel((dir / "two.json").string(), "rrt-rope-escape");
  ASSERT_EQ(escape.model.points.size(), 1u);
  EXPECT_DOUBLE_EQ(escape.model.points[0].delta_m, 1.0);
  const auto rope = readDeltaModel((dir / "two.json").string(), "rrt-rope");
  ASSERT_EQ(rope.model.points.size(), 1u);
  EXPECT_DOUBLE_EQ(rope.model.points[0].delta_m, 0.2);
  const auto other = readDeltaModel((dir / "two.json").string(), "rrt-rope-informed");
  EXPECT_TRUE(other.model.empty());
  EXPECT_EQ(other.planners, "rrt-rope, rrt-rope-escape");
  fs::remove_all(dir);
}

// `planner.name` (optional): the flights' planner; rrt-rope when absent. Only its shape is
// checked here (the binaries check it against the registry, FlyCli.ScenarioPlannerName).
TEST(Scenario, PlannerName) {
  const auto named = [](const std::string& name) {
    return edit("  delta_m: 0.6\n", "  delta_m: 0.6\n  name: " + name + "\n");
  };
  EXPECT_EQ(loadScenario(write("name_absent.yaml", baseYaml()), env2()).planner.name, "rrt-rope");
  EXPECT_EQ(loadScenario(write("name_escape.yaml", named("rrt-rope-escape")), env2()).planner.name,
            "rrt-rope-escape");
  const struct {
    const char* file;
    const char* yaml;
    const char* quoted;
  } bad[] = {{"name_empty", "\"\"", ""},
             {"name_list", "[rrt]", "[rrt]"},
             {"name_caps", "RRT Rope", "RRT Rope"}};
  for (const auto& b : bad) {
    expectError(b.file, named(b.yaml), "planner.name", b.quoted, "expected a planner name");
  }
}

TEST(Scenario, OptionalFieldsAndRelativeMesh) {
  std::filesystem::create_directories("sub/meshes");
  std::filesystem::copy_file(kMesh, "sub/meshes/w.ply",
                             std::filesystem::copy_options::overwrite_existing);
  std::string text = edit("mesh: " + kMesh, "mesh: meshes/w.ply");
  text = text.substr(0, text.find("best_known:"));
  // Without a route the UAV flies home -> mission_end straight: pick a mission end in sight.
  text.replace(text.find("mission_end: [0.5, -0.5, 3.5]"), 29, "mission_end: [5, 0, 25]");
  for (const std::string cut :
       {"  mount_spin_rate_hz: 0.5\n", "route:\n  - [8, 0, 25.5]\n  - [2, 0, 24]\n"}) {
    text.erase(text.find(cut), cut.size());
  }
  const std::string file = write("sub/relative.yaml", text);
  const Scenario s = loadScenario(file);
  EXPECT_EQ(s.mesh, std::filesystem::absolute("sub/meshes/w.ply").lexically_normal().string());
  EXPECT_TRUE(s.route.empty());
  EXPECT_DOUBLE_EQ(s.lidar.mount_spin_rate_hz, 0.0);
  EXPECT_FALSE(s.best_known.has_value());
  EXPECT_DOUBLE_EQ(s.map.max_range_m, 0.0);  // absent: no cap
}

TEST(Scenario, MapMaxRange) {
  const std::string capped =
      edit("max_clear_range_m: 20", "max_clear_range_m: 20\n  max_range_m: 30");
  EXPECT_DOUBLE_EQ(loadScenario(write("max_range.yaml", capped)).map.max_range_m, 30.0);
  expectError("max_range_negative",
              edit("max_clear_range_m: 20", "max_clear_range_m: 20\n  max_range_m: -1"),
              "map.max_range_m", "-1", "must be in");
  expectError("max_range_inf",
              edit("max_clear_range_m: 20", "max_clear_range_m: 20\n  max_range_m: .inf"),
              "map.max_range_m", ".inf", "must be finite");
}

TEST(Scenario, FileErrors) {
  try {
    (void)loadScenario("missing.yaml");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.yaml: scenario file not found"),
              std::string::npos)
        << e.what();
  }
  expectError("bad_syntax", "home: [1, 2\nmesh: x\n", "", "", "not valid YAML");
  expectError("not_a_map", "- 1\n- 2\n", "", "", "expected a mapping");
  expectError("empty", "", "", "", "expected a mapping");
  expectError("missing_mesh", edit("mesh: " + kMesh, "mesh: nowhere.ply"), "mesh", "nowhere.ply",
              "mesh file not found");
  write("broken_mesh.ply", "ply\nnonsense\n");
  try {
    (void)loadScenario(write("broken_mesh.yaml", edit("mesh: " + kMesh, "mesh: broken_mesh.ply")));
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "mesh");
    EXPECT_NE(std::string(e.what()).find("broken_mesh.yaml"), std::string::npos) << e.what();
  }
}

TEST(Scenario, UnknownKeysAtEveryLevel) {
  expectError("unknown_top", baseYaml() + "colour: red\n", "colour", "red", "unknown key");
  expectError("unknown_lidar", edit("  preset: os1-64\n", "  preset: os1-64\n  fov_deg: 90\n"),
              "lidar.fov_deg", "90", "unknown key");
  expectError("unknown_uav", edit("  radius_m: 0.4\n", "  radius_m: 0.4\n  wingspan_m: 1\n"),
              "uav.wingspan_m", "1", "unknown key");
  expectError("unknown_map", edit("  resolution_m: 0.2\n", "  resolution_m: 0.2\n  depth: 16\n"),
              "map.depth", "16", "unknown key");
  expectError("unknown_planner", edit("  delta_m: 0.6\n", "  delta_m: 0.6\n  goal_bias: 0.1\n"),
              "planner.goal_bias", "0.1", "unknown key");
  expectError("unknown_best", edit("  how: \"grid search\"\n", "  how: x\n  when: today\n"),
              "best_known.when", "today", "unknown key");
}

TEST(Scenario, MissingFields) {
  expectError("no_home", edit("home: [12.5, 0, 25.5]\n", ""), "home", "", "missing field");
  expectError("no_lidar_section",
              edit("lidar:\n  preset: os1-64\n  mount_tilt_deg: 45\n  mount_spin_rate_hz: 0.5\n"
                   "  noise_sigma_m: 0.01\n  dropout_probability: 0.0\n",
                   ""),
              "lidar", "", "missing field");
  expectError("no_speed", edit("  speed_mps: 1.5\n", ""), "uav.speed_mps", "", "missing field");
  expectError("no_resolution", edit("  resolution_m: 0.2\n", ""), "map.resolution_m", "",
              "missing field");
  expectError("no_seed", edit("  seed: 7\n", ""), "planner.seed", "", "missing field");
  expectError("no_preset", edit("  preset: os1-64\n", ""), "lidar.preset", "", "missing field");
  expectError("no_how", edit("  how: \"grid search\"\n", ""), "best_known.how", "",
              "missing field");
}

TEST(Scenario, WrongTypesAndNonFinite) {
  expectError("radius_text", edit("radius_m: 0.4", "radius_m: big"), "uav.radius_m", "big",
              "expected a number");
  expectError("radius_list", edit("radius_m: 0.4", "radius_m: [1, 2]"), "uav.radius_m", "1",
              "expected a number");
  expectError("radius_nan", edit("radius_m: 0.4", "radius_m: .nan"), "uav.radius_m", ".nan",
              "must be finite");
  expectError("range_inf", edit("max_clear_range_m: 20", "max_clear_range_m: .inf"),
              "map.max_clear_range_m", ".inf", "must be finite");
  expectError("home_short", edit("home: [12.5, 0, 25.5]", "home: [12.5, 0]"), "home", "12.5",
              "expected [x, y, z]");
  expectError("home_text", edit("home: [12.5, 0, 25.5]", "home: [12.5, zero, 25.5]"), "home[1]",
              "zero", "expected a number");
  expectError("end_nan", edit("mission_end: [0.5, -0.5, 3.5]", "mission_end: [.nan, -0.5, 3.5]"),
              "mission_end[0]", ".nan", "must be finite");
  expectError("route_scalar", edit("route:\n  - [8, 0, 25.5]\n  - [2, 0, 24]\n", "route: 3\n"),
              "route", "3", "expected a list");
  expectError("route_point", edit("  - [2, 0, 24]\n", "  - [2, 0]\n"), "route[1]", "2",
              "expected [x, y, z]");
  expectError("blocked_text", edit("unknown_is_blocked: true", "unknown_is_blocked: maybe"),
              "map.unknown_is_blocked", "maybe", "expected true or false");
  expectError("seed_negative", edit("seed: 7", "seed: -3"), "planner.seed", "-3",
              "non-negative integer");
  expectError("seed_fraction", edit("seed: 7", "seed: 1.5"), "planner.seed", "1.5",
              "non-negative integer");
  expectError("uav_scalar",
              edit("uav:\n  radius_m: 0.4\n  safety_margin_m: 0.2\n  speed_mps: 1.5\n"
                   "  max_speed_mps: 2.0\n  max_accel_mps2: 1.0\n",
                   "uav: fast\n"),
              "uav", "fast", "expected a mapping");
}

TEST(Scenario, OutOfRangeValues) {
  expectError("radius_zero", edit("radius_m: 0.4", "radius_m: 0"), "uav.radius_m", "0",
              "must be in");
  expectError("margin_negative", edit("safety_margin_m: 0.2", "safety_margin_m: -0.1"),
              "uav.safety_margin_m", "-0.1", "must be in");
  expectError("speed_negative", edit("speed_mps: 1.5", "speed_mps: -1"), "uav.speed_mps", "-1",
              "must be in");
  expectError("max_below_cruise", edit("max_speed_mps: 2.0", "max_speed_mps: 1.0"),
              "uav.max_speed_mps", "1", "must not be below uav.speed_mps");
  expectError("accel_zero", edit("max_accel_mps2: 1.0", "max_accel_mps2: 0"), "uav.max_accel_mps2",
              "0", "must be in");
  expectError("resolution_zero", edit("resolution_m: 0.2", "resolution_m: 0"), "map.resolution_m",
              "0", "must be in");
  expectError("delta_negative", edit("delta_m: 0.6", "delta_m: -0.6"), "planner.delta_m", "-0.6",
              "must be in");
  expectError("time_zero", edit("time_limit_s: 5", "time_limit_s: 0"), "planner.time_limit_s", "0",
              "must be in");
  expectError("dropout_high", edit("dropout_probability: 0.0", "dropout_probability: 1.5"),
              "lidar.dropout_probability", "1.5", "probability in [0, 1]");
  expectError("dropout_low", edit("dropout_probability: 0.0", "dropout_probability: -0.1"),
              "lidar.dropout_probability", "-0.1", "probability in [0, 1]");
  expectError("noise_negative", edit("noise_sigma_m: 0.01", "noise_sigma_m: -0.01"),
              "lidar.noise_sigma_m", "-0.01", "must be in");
  expectError("tilt_high", edit("mount_tilt_deg: 45", "mount_tilt_deg: 120"),
              "lidar.mount_tilt_deg", "120", "[0, 90]");
  expectError("spin_negative", edit("mount_spin_rate_hz: 0.5", "mount_spin_rate_hz: -2"),
              "lidar.mount_spin_rate_hz", "-2", "must be in");
  expectError("preset", edit("preset: os1-64", "preset: hdl-64"), "lidar.preset", "hdl-64",
              "unknown lidar preset");
  expectError("best_cost", edit("cost_m: 27.3", "cost_m: -1"), "best_known.cost_m", "-1",
              "must be in");
  // The documented ranges (limits.h), quoting the text as written in the file.
  expectError("resolution_huge", edit("resolution_m: 0.2", "resolution_m: 1e300"),
              "map.resolution_m", "'1e300'", "must be in [0.01, 10] m");
  expectError("resolution_tiny", edit("resolution_m: 0.2", "resolution_m: 1e-6"),
              "map.resolution_m", "'1e-6'", "must be in [0.01, 10] m");
  expectError("speed_crawl", edit("speed_mps: 1.5", "speed_mps: 1e-9"), "uav.speed_mps", "'1e-9'",
              "must be in [0.01, 100] m/s");
  expectError("delta_tiny", edit("delta_m: 0.6", "delta_m: 1e-30"), "planner.delta_m", "'1e-30'",
              "must be in [0.0001, 100] m");
  expectError("time_huge", edit("time_limit_s: 5", "time_limit_s: 1e10"), "planner.time_limit_s",
              "'1e10'", "(0, 1e+06] s");
  expectError("seed_wrap", edit("seed: 7", "seed: -1"), "planner.seed", "'-1'",
              "non-negative integer");
  expectError("home_far", edit("home: [12.5, 0, 25.5]", "home: [12.5, 0, 1e300]"), "home[2]",
              "'1e300'", "must be in");
  expectError("spin_fast", edit("mount_spin_rate_hz: 0.5", "mount_spin_rate_hz: 1e9"),
              "lidar.mount_spin_rate_hz", "'1e9'", "must be in");
  std::string route = "route:\n";
  for (int i = 0; i < 10'001; ++i) route += "  - [8, 0, 25.5]\n";
  expectError("route_long", edit("route:\n  - [8, 0, 25.5]\n  - [2, 0, 24]\n", route), "route",
              "10001 points", "limit of 10000");
}

TEST(Scenario, PointsAgainstTheMesh) {
  expectError("home_outside", edit("home: [12.5, 0, 25.5]", "home: [12.5, 0, 95]"), "home",
              "[12.5, 0, 95]", "outside the mesh bounds");
  expectError("home_rock", edit("home: [12.5, 0, 25.5]", "home: [15, 6, 5]"), "home", "[15, 6, 5]",
              "inside the rock");
  // A free point 0.3 m above the floor: closer than radius + margin = 0.6 m.
  const auto hit = env2().castRay({0.5, -0.5, 3.5}, {0.5, -0.5, -5.0});
  ASSERT_TRUE(hit);
  const Eigen::Vector3d low = hit->point + Eigen::Vector3d(0, 0, 0.3);
  ASSERT_TRUE(env2().inFreeSpace(low));
  std::ostringstream p;
  p << "[" << low.x() << ", " << low.y() << ", " << low.z() << "]";
  expectError("end_close", edit("mission_end: [0.5, -0.5, 3.5]", "mission_end: " + p.str()),
              "mission_end", p.str(), "closer than the 0.956");
  expectError("route_rock", edit("  - [2, 0, 24]\n", "  - [15, 6, 5]\n"), "route[1]", "[15, 6, 5]",
              "inside the rock");
  // Both ends are fine, the straight segment from the drift down into the stope cuts the rock.
  expectError("route_segment", edit("  - [8, 0, 25.5]\n  - [2, 0, 24]\n", "  - [0, 0, 10]\n"),
              "route[0]", "[0, 0, 10]", "segment home -> route[0] is not collision-free");
}

TEST(Scenario, MeshOptionsAndRegion) {
  const std::string text = baseYaml() + R"(mesh_options:
  up_axis: -y
  flip_winding: auto
  scale: 0.5
  transform: {rotation_rpy_deg: [0, 0, 90], translation_m: [1, 2, 3]}
  min_component_triangles: 20
  min_component_size_m: 1.5
  encloses: rock
region:
  min: [-10, -20, -30]
  floor_z: 1
  ceiling_z: 28
)";
  const Scenario s = parseScenario(write("options.yaml", text));
  EXPECT_EQ(s.mesh_options.up_axis, UpAxis::kMinusY);
  EXPECT_EQ(s.mesh_options.flip_winding, FlipWinding::kAuto);
  EXPECT_DOUBLE_EQ(s.mesh_options.scale, 0.5);
  EXPECT_EQ(s.mesh_options.rotation_rpy_deg, Eigen::Vector3d(0, 0, 90));
  EXPECT_EQ(s.mesh_options.translation_m, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(s.mesh_options.min_component_triangles, 20u);
  EXPECT_DOUBLE_EQ(s.mesh_options.min_component_size_m, 1.5);
  EXPECT_EQ(s.mesh_options.encloses, MeshEncloses::kRock);
  ASSERT_TRUE(s.region.has_value());
  EXPECT_EQ(s.region->min(), Eigen::Vector3d(-10, -20, 1));
  EXPECT_EQ(s.region->max().z(), 28.0);
  EXPECT_TRUE(std::isinf(s.region->max().x()));
  // Without the blocks: identity options, no region.
  const Scenario plain = parseScenario(write("plain.yaml", baseYaml()));
  EXPECT_TRUE(plain.mesh_options.identity());
  EXPECT_FALSE(plain.region.has_value());
}

TEST(Scenario, MeshOptionAndRegionErrorsNameTheField) {
  const auto bad = [](const std::string& name, const std::string& block, const std::string& field,
                      const std::string& problem) {
    const std::string file = write(name + ".yaml", baseYaml() + block);
    try {
      (void)parseScenario(file);
      ADD_FAILURE() << name << ": no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), file) << e.what();
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
    }
  };
  bad("up", "mesh_options: {up_axis: w}\n", "mesh_options.up_axis", "x, y, z");
  bad("flip", "mesh_options: {flip_winding: maybe}\n", "mesh_options.flip_winding", "auto");
  bad("scale", "mesh_options: {scale: -1}\n", "mesh_options.scale", "must be in (0, 10000]");
  bad("key", "mesh_options: {rotate: 1}\n", "mesh_options.rotate", "unknown key");
  bad("count", "mesh_options: {min_component_triangles: -3}\n",
      "mesh_options.min_component_triangles", "non-negative integer");
  bad("encl", "mesh_options: {encloses: air}\n", "mesh_options.encloses", "free_space or rock");
  bad("empty", "region: {floor_z: 5, ceiling_z: 2}\n", "region", "empty along z");
  bad("rkey", "region: {top: 3}\n", "region.top", "unknown key");
}

TEST(Scenario, TheWorldGetsTheRegionAndTheOptions) {
  // env2 with a region whose ceiling is below home: home is then outside the free space.
  const std::string text = baseYaml() + "region: {ceiling_z: 20}\n";
  const std::string file = write("low_ceiling.yaml", text);
  try {
    (void)loadScenarioWithWorld(file);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "home") << e.what();
    EXPECT_NE(std::string(e.what()).find("outside the region"), std::string::npos) << e.what();
  }
  // The command-line edit hook: flip the winding; free space holds either way (|w| > 1/2), and
  // the report says the mesh was flipped.
  const LoadedScenario flipped =
      loadScenarioWithWorld(write("flip.yaml", baseYaml()),
                            [](Scenario& s) { s.mesh_options.flip_winding = FlipWinding::kTrue; });
  EXPECT_TRUE(flipped.mesh_report.flipped);
  EXPECT_FALSE(flipped.mesh_report.warnings.empty());  // it faced the free space before
  EXPECT_LT(flipped.world.windingNumber(flipped.scenario.home), -0.5);
  const LoadedScenario region =
      loadScenarioWithWorld(write("region.yaml", baseYaml() + "region: {floor_z: 2}\n"));
  EXPECT_TRUE(region.world.hasRegion());
  EXPECT_FALSE(region.world.inFreeSpace(Eigen::Vector3d(0.5, -0.5, 1.5)));
}

}  // namespace
}  // namespace rope::sim
