// rope_plan: plans a path on a binary OctoMap with RRT-Rope or one of its peers, and writes
// DIR/path.csv (x,y,z) and DIR/plan.json.
#include "cli_parse.h"
#include "delta_json.h"
#include "number_format.h"
#include "planner_flags.h"

#include "rope/planner_ompl/ompl_peer.h"
#include "rope/planner_ompl/planner_registry.h"
#include "rope/planner/rrt_rope_auto.h"
#include "rope/sim/core/atomic_file.h"
#include "rope/sim/core/cli.h"
#include "rope/sim/scenario/delta_model.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/core/limits.h"
#include "rope/sim/map/planning_map.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

namespace {

using rope::planner::PlannerStatus;
using rope::planner::Vec3;
using rope::sim::InputError;

std::string text(const Vec3& p) {
  using rope::sim::bench::streamed;
  return streamed(p.x()) + "," + streamed(p.y()) + "," + streamed(p.z());
}

nlohmann::json vec(const Vec3& p) { return {p.x(), p.y(), p.z()}; }

// Why an endpoint is invalid, in words.
std::string whyInvalid(const rope::planner::CollisionChecker& map, const Vec3& p) {
  if (!map.bounds().contains(p)) {
    return "is outside the map bounds [" + text(map.bounds().min_m) + "] - [" +
           text(map.bounds().max_m) + "]";
  }
  return "is in collision (within radius + margin of an obstacle, or in unknown space)";
}

// The command line.
struct Flags {
  std::string map_path;
  std::string start_text;
  std::string goal_text;
  double radius_m = 0.4;
  double margin_m = 0.2;
  std::string delta_text = "0.6";  // a number or auto
  std::string delta_model;         // with auto: a delta model file; empty: the search
  double speed_mps = 2.0;
  std::uint64_t seed = 1;
  std::string planner_name = "rrt-rope";
  double time_limit_s = 5.0;
  std::string out_dir;
  bool unknown_free = false;
};

void addFlags(CLI::App& app, Flags& f) {
  using namespace rope::sim;
  app.add_option("--map", f.map_path, "binary OctoMap (.bt)")->required();
  app.add_option("--start", f.start_text, "start x,y,z in metres")->required();
  app.add_option("--goal", f.goal_text, "goal x,y,z in metres")->required();
  app.add_option("--radius", f.radius_m, ranged("UAV radius", limits::kRadius_m))
      ->capture_default_str();
  app.add_option("--margin", f.margin_m, ranged("safety margin", limits::kMargin_m))
      ->capture_default_str();
  app.add_option("--delta", f.delta_text,
                 ranged("RRT-Rope intermediate node spacing", limits::kDelta_m) +
                     ", or auto: RRT-Rope at the delta of --delta-model for the query's "
                     "distance and --speed, or without one at a few candidate deltas, the "
                     "shortest path kept (docs/planners.md, delta: auto)")
      ->check(numberOrAuto())
      ->capture_default_str();
  app.add_option("--delta-model", f.delta_model,
                 "with --delta auto: a delta model file (rope_paper's delta_model.json, e.g. "
                 "worlds/delta_model.json); without it auto searches");
  app.add_option("--speed", f.speed_mps,
                 ranged("UAV speed v of g_t = c / v + t in plan.json", limits::kSpeed_mps))
      ->capture_default_str();
  app.add_option("--seed", f.seed, "planner seed, an integer in [0, 2^64 - 1]")
      ->capture_default_str();
  app.add_option("--planner", f.planner_name, "one of: " + rope::sim::plannerList())
      ->capture_default_str();
  app.add_option("--time-limit", f.time_limit_s,
                 ranged("deadline of the whole query from start-up, reading the map included "
                        "(the budget of the anytime OMPL planners)",
                        limits::kTimeLimit_s))
      ->capture_default_str();
  app.add_flag("--unknown-free", f.unknown_free, "treat unknown map space as free");
  app.add_option("--out", f.out_dir,
                 "output directory (path.csv and plan.json of an earlier run are replaced, or "
                 "removed when this run fails)")
      ->required();
}

// plan.json's figures of the query.
void addResult(nlohmann::json& j, const rope::planner::PlanResult& r,
               const rope::sim::PlanningMap& map, const rope::planner::RrtRopeAuto* chooser,
               double speed_mps) {
  const auto& s = r.stats;
  j["status"] = rope::planner::toString(r.status);
  j["cost_m"] = r.status == PlannerStatus::kExact ? s.cost_m : 0.0;
  j["cost_found_m"] = s.cost_found_m;
  j["find_s"] = s.find_s;
  j["shorten_s"] = s.shorten_s;
  j["total_s"] = s.find_s + s.shorten_s;
  j["waypoints"] = s.waypoints;
  j["waypoints_found"] = s.waypoints_found;
  j["nodes_a"] = s.nodes_a;
  j["nodes_b"] = s.nodes_b;
  j["nodes_a_found"] = s.nodes_a_found;
  j["nodes_b_found"] = s.nodes_b_found;
  j["segment_checks"] = s.segment_checks;
  j["shorten_segment_checks"] = s.shorten_segment_checks;
  j["point_checks"] = s.point_checks;
  j["samples"] = s.samples;
  j["iterations"] = s.iterations;
  j["shortcuts"] = s.shortcuts;
  j["shorten_passes"] = s.shorten_passes;
  j["map_resolution_m"] = map.resolution_m();
  if (chooser != nullptr) {
    const rope::planner::DeltaSelection& sel = chooser->lastSelection();
    j["delta_m"] = sel.chosen >= 0 ? nlohmann::json(sel.chosen_delta_m) : nlohmann::json();
    j["delta_search"] = rope::sim::deltaSelectionJson(sel);
  }
  // g_t = c / v + t (Petit & Lussier Desbiens, SMC 2021, eq. 7), t = find_s + shorten_s.
  j["speed_mps"] = speed_mps;
  j["g_t_s"] = r.status == PlannerStatus::kExact
                   ? nlohmann::json(s.cost_m / speed_mps + s.find_s + s.shorten_s)
                   : nlohmann::json();
  if (const auto ompl_seed = rope::planner::fixedOmplSeed()) j["ompl_global_seed"] = *ompl_seed;
}

// The exit code of a query's status and, when it failed, why (naming the flag).
std::pair<int, std::string> outcome(CLI::App& app, const Flags& f,
                                    const rope::planner::PlanResult& r,
                                    const rope::planner::CollisionChecker& checker,
                                    const Vec3& start, const Vec3& goal) {
  using namespace rope::sim;
  switch (r.status) {
    case PlannerStatus::kExact:
      break;
    case PlannerStatus::kInvalidStart:
      return {kExitInvalidStart, "--start " + text(start) + " " + whyInvalid(checker, start)};
    case PlannerStatus::kInvalidGoal:
      return {kExitInvalidGoal, "--goal " + text(goal) + " " + whyInvalid(checker, goal)};
    case PlannerStatus::kTimeout:
      return {kExitNoPath, "no path found within --time-limit " +
                               (app.count("--time-limit") > 0 ? written(app, "--time-limit")
                                                              : numberText(f.time_limit_s)) +
                               " s"};
    case PlannerStatus::kUncertified:
      return {kExitFailure, "the path found failed the exact segment re-check"};
  }
  return {kExitOk, ""};
}

// stdout: the planner, the status and, with delta auto, the candidates and the choice.
void printStatus(const std::string& planner_name, const nlohmann::json& j,
                 const rope::planner::RrtRopeAuto* chooser) {
  std::cout << "planner: " << planner_name << "\nstatus: " << j["status"].get<std::string>()
            << "\n";
  if (chooser == nullptr) return;
  std::cout << "delta: auto, chose "
            << (j["delta_m"].is_null() ? std::string("none")
                                       : std::to_string(j["delta_m"].get<double>()))
            << " m of";
  for (const auto& c : chooser->lastSelection().candidates) std::cout << ' ' << c.delta_m;
  std::cout << "\n";
}

// stdout: the figures of an exact query.
void printFigures(const rope::planner::PlannerStats& s, const std::string& out_dir) {
  std::cout << std::setprecision(6) << "cost_m: " << s.cost_m
            << "\ncost_found_m: " << s.cost_found_m << "\nfind_s: " << s.find_s
            << "\nshorten_s: " << s.shorten_s << "\nwaypoints: " << s.waypoints
            << "\nwaypoints_found: " << s.waypoints_found << "\nnodes_a: " << s.nodes_a
            << "\nnodes_b: " << s.nodes_b << "\nsegment_checks: " << s.segment_checks
            << "\npoint_checks: " << s.point_checks << "\nout: " << out_dir << "\n";
}

void writePathCsv(const std::string& file, const std::vector<Vec3>& path) {
  rope::sim::writeFileAtomically(file, [&](std::ostream& csv) {
    csv << "x,y,z\n" << std::setprecision(std::numeric_limits<double>::max_digits10);
    for (const auto& p : path) csv << p.x() << "," << p.y() << "," << p.z() << "\n";
  });
}

// --delta: a number, or auto (the number then 0.6, unused).
struct DeltaFlag {
  bool automatic = false;
  double delta_m = 0.6;
};
DeltaFlag deltaOf(CLI::App& app, const Flags& f) {
  const std::optional<double> number =
      rope::sim::numberOrAutoValue(app, "--delta", f.delta_text, rope::sim::limits::kDelta_m);
  return {!number, number.value_or(0.6)};
}

// The planner of the flags, the ranges of the numeric flags checked first; with --delta auto
// and --delta-model, the model's points for the planner.
std::unique_ptr<rope::planner::Planner> plannerOf(CLI::App& app, const Flags& f,
                                                  const DeltaFlag& d) {
  using namespace rope::sim;
  checkFlag(app, "--speed", f.speed_mps, limits::kSpeed_mps);
  checkFlag(app, "--time-limit", f.time_limit_s, limits::kTimeLimit_s);
  checkFlag(app, "--radius", f.radius_m, limits::kRadius_m);
  checkFlag(app, "--margin", f.margin_m, limits::kMargin_m);
  checkUnsignedFlag(app, "--seed");
  rope::planner::PlannerConfig config{d.delta_m, f.seed};
  config.delta_auto = d.automatic;
  config.speed_mps = f.speed_mps;
  if (!f.delta_model.empty()) {
    if (!d.automatic) {
      throw InputError("", "--delta-model", f.delta_model, "needs --delta auto");
    }
    auto [model, fitted] = readDeltaModel(f.delta_model, f.planner_name);
    if (model.empty()) {
      throw InputError(f.delta_model, "points", f.planner_name,
                       "no point for this planner (the model has: " + fitted + ")");
    }
    config.delta_model = std::move(model);
  }
  return makeFlagPlanner(f.planner_name, config, "", "--delta");
}

// plan.json's figures of the query as asked, before it runs.
nlohmann::json queryJson(const Flags& f, const Vec3& start, const Vec3& goal, const DeltaFlag& d) {
  nlohmann::json j;
  j["planner"] = f.planner_name;
  j["map"] = f.map_path;
  j["start"] = vec(start);
  j["goal"] = vec(goal);
  j["radius_m"] = f.radius_m;
  j["margin_m"] = f.margin_m;
  // With --delta auto: the chosen delta, set after the query.
  j["delta_m"] = d.automatic ? nlohmann::json() : nlohmann::json(d.delta_m);
  j["delta_auto"] = d.automatic;
  j["delta_model"] = f.delta_model.empty() ? nlohmann::json() : nlohmann::json(f.delta_model);
  j["seed"] = f.seed;
  j["time_limit_s"] = f.time_limit_s;
  return j;
}

// The planning map of --map, obstacles inflated by --radius + --margin.
std::unique_ptr<rope::sim::PlanningMap> loadMap(const Flags& f) {
  rope::sim::PlanningMapOptions map_options;
  map_options.radius_m = f.radius_m;
  map_options.margin_m = f.margin_m;
  map_options.unknown_is_blocked = !f.unknown_free;
  const rope::sim::Activity loading("loading the OctoMap " + f.map_path + " into the planning map");
  return rope::sim::PlanningMap::load(f.map_path, map_options);
}

// plan.json in `out_dir`, whole or not at all.
void writePlan(const std::string& out_dir, const nlohmann::json& doc) {
  rope::sim::writeFileAtomically((std::filesystem::path(out_dir) / "plan.json").string(),
                                 [&](std::ostream& out) { out << doc.dump(2) << "\n"; });
}

// The query of the flags, from the flags' checks to the outputs: fills `j` (plan.json) as it
// goes and sets `out_ready` once the output folder holds no earlier run's files. Returns the
// exit code.
int runQuery(CLI::App& app, const Flags& f, nlohmann::json& j, bool& out_ready,
             std::chrono::steady_clock::time_point started) {
  using namespace rope::sim;
  // An earlier run's outputs go first, so that whatever fails below leaves none of them.
  if (std::error_code ec; std::filesystem::is_directory(f.out_dir, ec)) {
    removeStaleOutputs(f.out_dir, {"path.csv", "plan.json"});
    out_ready = true;
  }
  const Vec3 start = parseVec3(f.start_text, "--start");
  const Vec3 goal = parseVec3(f.goal_text, "--goal");
  const DeltaFlag delta = deltaOf(app, f);
  const std::unique_ptr<rope::planner::Planner> planner = plannerOf(app, f, delta);
  createOutputDir(f.out_dir);
  removeStaleOutputs(f.out_dir, {"path.csv", "plan.json"});
  out_ready = true;
  j = queryJson(f, start, goal, delta);
  const auto map = loadMap(f);
  const rope::planner::CollisionChecker& checker = *map;

  // The deadline counts from start-up: what reading the map took is not the planner's.
  const double used_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const auto termination =
      rope::planner::TerminationCondition::afterSeconds(std::max(f.time_limit_s - used_s, 1e-9));
  const rope::planner::PlanResult r = planner->solve(checker, start, goal, termination);
  const auto* chooser = dynamic_cast<const rope::planner::RrtRopeAuto*>(planner.get());
  addResult(j, r, *map, chooser, f.speed_mps);

  printStatus(f.planner_name, j, chooser);
  const auto [code, error] = outcome(app, f, r, checker, start, goal);
  j["exit_code"] = code;
  if (code != kExitOk) {
    j["error"] = error;
    writePlan(f.out_dir, j);
    std::cerr << "rope_plan: error: " << error << "\n";
    return code;
  }
  writePathCsv((std::filesystem::path(f.out_dir) / "path.csv").string(), r.path);
  writePlan(f.out_dir, j);
  printFigures(r.stats, f.out_dir);
  return int{kExitOk};
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rope::sim;
  CLI::App app{
      "Plans a collision-free path for a point UAV (obstacles inflated by radius + margin) on a "
      "binary OctoMap. Writes DIR/path.csv and DIR/plan.json; prints the figures on stdout."};
  Flags f;
  addFlags(app, f);
  if (const auto code = parseCommandLine(app, argc, argv, "rope_plan")) return *code;

  bool out_ready = false;
  nlohmann::json j;  // plan.json, filled as the run goes
  // A run that fails after the output folder exists leaves a plan.json saying why.
  const auto on_failure = [&](const std::string& message, int code) {
    if (!out_ready) return;
    nlohmann::json doc = j;
    doc["status"] = "error";
    doc["error"] = message;
    doc["exit_code"] = code;
    writePlan(f.out_dir, doc);
  };
  const auto started = std::chrono::steady_clock::now();
  return runMain(
      "rope_plan", [&]() { return runQuery(app, f, j, out_ready, started); }, on_failure);
}
