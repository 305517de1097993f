// rope_plan: plans a path on a binary OctoMap with RRT-Rope or one of its peers, and writes
// DIR/path.csv (x,y,z) and DIR/plan.json.
#include "cli_parse.h"
#include "delta_json.h"

#include "rope/planner/ompl_peer.h"
#include "rope/planner/planner_registry.h"
#include "rope/planner/rrt_rope_auto.h"
#include "rope/sim/atomic_file.h"
#include "rope/sim/cli.h"
#include "rope/sim/errors.h"
#include "rope/sim/limits.h"
#include "rope/sim/planning_map.h"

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
  std::ostringstream s;
  s << p.x() << "," << p.y() << "," << p.z();
  return s.str();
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

}  // namespace

int main(int argc, char** argv) {
  using namespace rope::sim;
  CLI::App app{
      "Plans a collision-free path for a point UAV (obstacles inflated by radius + margin) on a "
      "binary OctoMap. Writes DIR/path.csv and DIR/plan.json; prints the figures on stdout."};
  std::string map_path;
  std::string start_text;
  std::string goal_text;
  double radius_m = 0.4;
  double margin_m = 0.2;
  std::string delta_text = "0.6";  // a number or auto
  double speed_mps = 2.0;
  std::uint64_t seed = 1;
  std::string planner_name = "rrt-rope";
  double time_limit_s = 5.0;
  std::string out_dir;
  bool unknown_free = false;
  std::string names;
  for (const auto& n : rope::planner::plannerNames()) names += (names.empty() ? "" : ", ") + n;
  app.add_option("--map", map_path, "binary OctoMap (.bt)")->required();
  app.add_option("--start", start_text, "start x,y,z in metres")->required();
  app.add_option("--goal", goal_text, "goal x,y,z in metres")->required();
  app.add_option("--radius", radius_m, ranged("UAV radius", limits::kRadius_m))
      ->capture_default_str();
  app.add_option("--margin", margin_m, ranged("safety margin", limits::kMargin_m))
      ->capture_default_str();
  app.add_option("--delta", delta_text,
                 ranged("RRT-Rope intermediate node spacing", limits::kDelta_m) +
                     ", or auto: RRT-Rope at a few candidate deltas, the shortest path kept "
                     "(planner/README.md)")
      ->check(numberOrAuto())
      ->capture_default_str();
  app.add_option("--speed", speed_mps,
                 ranged("UAV speed v of g_t = c / v + t in plan.json", limits::kSpeed_mps))
      ->capture_default_str();
  app.add_option("--seed", seed, "planner seed, an integer in [0, 2^64 - 1]")->capture_default_str();
  app.add_option("--planner", planner_name, "one of: " + names)->capture_default_str();
  app.add_option("--time-limit", time_limit_s,
                 ranged("deadline of the whole query from start-up, reading the map included "
                        "(the budget of the anytime OMPL planners)",
                        limits::kTimeLimit_s))
      ->capture_default_str();
  app.add_flag("--unknown-free", unknown_free, "treat unknown map space as free");
  app.add_option("--out", out_dir,
                 "output directory (path.csv and plan.json of an earlier run are replaced, or "
                 "removed when this run fails)")
      ->required();
  if (const auto code = parseCommandLine(app, argc, argv, "rope_plan")) return *code;

  bool out_ready = false;
  nlohmann::json j;  // plan.json, filled as the run goes
  const auto write_plan = [&](const nlohmann::json& doc) {
    writeFileAtomically((std::filesystem::path(out_dir) / "plan.json").string(),
                        [&](std::ostream& out) { out << doc.dump(2) << "\n"; });
  };
  // A run that fails after the output folder exists leaves a plan.json saying why.
  const auto on_failure = [&](const std::string& message, int code) {
    if (!out_ready) return;
    nlohmann::json doc = j;
    doc["status"] = "error";
    doc["error"] = message;
    doc["exit_code"] = code;
    write_plan(doc);
  };

  const auto started = std::chrono::steady_clock::now();
  return runMain("rope_plan", [&]() {
    // An earlier run's outputs go first, so that whatever fails below leaves none of them.
    if (std::error_code ec; std::filesystem::is_directory(out_dir, ec)) {
      removeStaleOutputs(out_dir, {"path.csv", "plan.json"});
      out_ready = true;
    }
    const Vec3 start = parseVec3(start_text, "--start");
    const Vec3 goal = parseVec3(goal_text, "--goal");
    const std::optional<double> delta_number =
        numberOrAutoValue(app, "--delta", delta_text, limits::kDelta_m);
    const bool delta_auto = !delta_number;
    const double delta_m = delta_number.value_or(0.6);
    checkFlag(app, "--speed", speed_mps, limits::kSpeed_mps);
    checkFlag(app, "--time-limit", time_limit_s, limits::kTimeLimit_s);
    checkFlag(app, "--radius", radius_m, limits::kRadius_m);
    checkFlag(app, "--margin", margin_m, limits::kMargin_m);
    checkUnsignedFlag(app, "--seed");
    std::unique_ptr<rope::planner::Planner> planner;
    try {
      rope::planner::PlannerConfig config{delta_m, seed};
      config.delta_auto = delta_auto;
      config.speed_mps = speed_mps;
      planner = rope::planner::makePlanner(planner_name, config);
    } catch (const std::invalid_argument&) {
      const auto known = rope::planner::plannerNames();
      if (std::find(known.begin(), known.end(), planner_name) == known.end()) {
        throw InputError("", "--planner", planner_name, "unknown planner (known: " + names + ")");
      }
      if (!delta_auto) throw;
      throw InputError("", "--delta", "auto",
                       "auto needs --planner rrt-rope, rrt-rope-paper, rrt-rope-informed or "
                       "rrt-rope-eps, not " + planner_name);
    }
    createOutputDir(out_dir);
    removeStaleOutputs(out_dir, {"path.csv", "plan.json"});
    out_ready = true;
    j["planner"] = planner_name;
    j["map"] = map_path;
    j["start"] = vec(start);
    j["goal"] = vec(goal);
    j["radius_m"] = radius_m;
    j["margin_m"] = margin_m;
    // With --delta auto: the chosen delta, set after the query.
    j["delta_m"] = delta_auto ? nlohmann::json() : nlohmann::json(delta_m);
    j["delta_auto"] = delta_auto;
    j["seed"] = seed;
    j["time_limit_s"] = time_limit_s;

    PlanningMapOptions map_options;
    map_options.radius_m = radius_m;
    map_options.margin_m = margin_m;
    map_options.unknown_is_blocked = !unknown_free;
    const auto map = [&] {
      const Activity loading("loading the OctoMap " + map_path + " into the planning map");
      return PlanningMap::load(map_path, map_options);
    }();
    const rope::planner::CollisionChecker& checker = *map;

    // The deadline counts from start-up: what reading the map took is not the planner's.
    const double used_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const auto termination =
        rope::planner::TerminationCondition::afterSeconds(std::max(time_limit_s - used_s, 1e-9));
    const rope::planner::PlanResult r = planner->solve(checker, start, goal, termination);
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
    j["map_resolution_m"] = map->resolution_m();
    const auto* chooser = dynamic_cast<const rope::planner::RrtRopeAuto*>(planner.get());
    if (chooser != nullptr) {
      const rope::planner::DeltaSelection& sel = chooser->lastSelection();
      j["delta_m"] = sel.chosen >= 0 ? nlohmann::json(sel.chosen_delta_m) : nlohmann::json();
      j["delta_search"] = deltaSelectionJson(sel);
    }
    // g_t = c / v + t (Petit & Lussier Desbiens, SMC 2021, eq. 7), t = find_s + shorten_s.
    j["speed_mps"] = speed_mps;
    j["g_t_s"] = r.status == PlannerStatus::kExact
                     ? nlohmann::json(s.cost_m / speed_mps + s.find_s + s.shorten_s)
                     : nlohmann::json();
    if (const auto ompl_seed = rope::planner::fixedOmplSeed()) j["ompl_global_seed"] = *ompl_seed;

    std::cout << "planner: " << planner_name << "\nstatus: " << j["status"].get<std::string>()
              << "\n";
    if (chooser != nullptr) {
      std::cout << "delta: auto, chose "
                << (j["delta_m"].is_null() ? std::string("none")
                                           : std::to_string(j["delta_m"].get<double>()))
                << " m of";
      for (const auto& c : chooser->lastSelection().candidates) std::cout << ' ' << c.delta_m;
      std::cout << "\n";
    }
    std::string error;
    int code = kExitOk;
    switch (r.status) {
      case PlannerStatus::kExact: break;
      case PlannerStatus::kInvalidStart:
        error = "--start " + text(start) + " " + whyInvalid(checker, start);
        code = kExitInvalidStart;
        break;
      case PlannerStatus::kInvalidGoal:
        error = "--goal " + text(goal) + " " + whyInvalid(checker, goal);
        code = kExitInvalidGoal;
        break;
      case PlannerStatus::kTimeout:
        error = "no path found within --time-limit " +
                (app.count("--time-limit") > 0 ? written(app, "--time-limit")
                                               : numberText(time_limit_s)) +
                " s";
        code = kExitNoPath;
        break;
      case PlannerStatus::kUncertified:
        error = "the path found failed the exact segment re-check";
        code = kExitFailure;
        break;
    }
    j["exit_code"] = code;
    if (code != kExitOk) {
      j["error"] = error;
      write_plan(j);
      std::cerr << "rope_plan: error: " << error << "\n";
      return code;
    }
    writeFileAtomically((std::filesystem::path(out_dir) / "path.csv").string(),
                        [&](std::ostream& csv) {
                          csv << "x,y,z\n"
                              << std::setprecision(std::numeric_limits<double>::max_digits10);
                          for (const auto& p : r.path) {
                            csv << p.x() << "," << p.y() << "," << p.z() << "\n";
                          }
                        });
    write_plan(j);
    std::cout << std::setprecision(6) << "cost_m: " << s.cost_m << "\ncost_found_m: "
              << s.cost_found_m << "\nfind_s: " << s.find_s << "\nshorten_s: " << s.shorten_s
              << "\nwaypoints: " << s.waypoints << "\nwaypoints_found: " << s.waypoints_found
              << "\nnodes_a: " << s.nodes_a << "\nnodes_b: " << s.nodes_b
              << "\nsegment_checks: " << s.segment_checks << "\npoint_checks: " << s.point_checks
              << "\nout: " << out_dir << "\n";
    return int{kExitOk};
  }, on_failure);
}
