// rope_fly: the closed-loop return-to-home scenario. Explores, maps, plans home with RRT-Rope on
// the live map, flies home while scanning, checks every step against the true mesh, and writes
// metrics.json, path.csv, trajectory.csv, map.bt, cloud.pcd, the renders and report.png in DIR.
#include "cli_parse.h"
#include "fly_outputs.h"

#include "rope/planner/planner_registry.h"
#include "rope/sim/atomic_file.h"
#include "mesh_flags.h"
#include "rope/sim/cli.h"
#include "rope/sim/errors.h"
#include "rope/sim/flight.h"
#include "rope/sim/limits.h"
#include "rope/sim/scenario.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

int main(int argc, char** argv) {
  using namespace rope::sim;
  CLI::App app{
      "Flies a stope scenario in closed loop: explore from home to mission_end while the lidar "
      "maps, plan home on the live map, fly home while scanning (replanning when the map blocks "
      "the path), every step checked against the true mesh. Writes metrics.json, path.csv, "
      "trajectory.csv, map.bt, cloud.pcd, render_*.png and report.png in --out."};
  std::string world_path;
  std::string out_dir;
  std::optional<std::uint64_t> seed;
  std::string planner_name = "rrt-rope";
  std::string delta_text;  // a number or auto
  std::optional<double> time_limit_s;
  std::string home_text;
  int threads = 0;
  bool no_render = false;
  double dt_s = 0.05;
  std::string names;
  for (const auto& n : rope::planner::plannerNames()) names += (names.empty() ? "" : ", ") + n;
  app.add_option("--world", world_path, "scenario file (worlds/*.yaml)")->required();
  app.add_option("--out", out_dir,
                 "output directory (the outputs of an earlier run there are replaced, or removed "
                 "when this run fails)")
      ->required();
  app.add_option("--seed", seed,
                 "seed of the planner and the lidar noise, an integer in [0, 2^64 - 1] (default: "
                 "scenario's)");
  app.add_option("--planner", planner_name, "one of: " + names)->capture_default_str();
  app.add_option("--delta", delta_text,
                 ranged("RRT-Rope node spacing (default: scenario's)", limits::kDelta_m) +
                     ", or auto: RRT-Rope at a few candidate deltas at every query, the "
                     "shortest path kept (planner/README.md)")
      ->check(numberOrAuto());
  app.add_option("--time-limit", time_limit_s,
                 ranged("planning deadline per query (default: scenario's)", limits::kTimeLimit_s));
  app.add_option("--home", home_text,
                 "return to x,y,z instead of the scenario's home (take-off stays at home)");
  app.add_option("--threads", threads,
                 ranged("lidar and mapping threads, 0 = all cores", limits::kThreads))
      ->capture_default_str();
  app.add_option("--dt", dt_s, ranged("control step in simulated seconds", limits::kControlDt_s))
      ->capture_default_str();
  app.add_flag("--no-render", no_render, "skip the renders and report.png");
  MeshFlags mesh_flags;
  mesh_flags.add(app);
  if (const auto code = parseCommandLine(app, argc, argv, "rope_fly")) return *code;

  // A run that fails before its flight ends leaves a metrics.json saying why.
  bool flown = false;
  const auto on_failure = [&](const std::string& message, int code) {
    if (!flown) writeFailureMetrics(out_dir, world_path, message, code);
  };

  return runMain("rope_fly", [&]() {
    removeFlightOutputs(out_dir);
    checkUnsignedFlag(app, "--seed");
    const std::optional<double> delta_m =
        delta_text.empty() ? std::nullopt
                           : numberOrAutoValue(app, "--delta", delta_text, limits::kDelta_m);
    checkFlag(app, "--time-limit", time_limit_s.value_or(0.0), limits::kTimeLimit_s);
    checkFlag(app, "--threads", threads, limits::kThreads);
    checkFlag(app, "--dt", dt_s, limits::kControlDt_s);
    LoadedScenario loaded = [&] {
      const Activity loading("loading the scenario " + world_path + " and its mesh");
      return loadScenarioWithWorld(world_path, [&](Scenario& s) { mesh_flags.apply(s); });
    }();
    printMeshWarnings("rope_fly", loaded);
    Scenario& scenario = loaded.scenario;
    const MeshWorld& world = loaded.world;
    if (seed) scenario.planner.seed = *seed;
    if (!delta_text.empty()) {  // the flag overrides the scenario's number or auto
      scenario.planner.delta_auto = !delta_m;
      scenario.planner.delta_m = delta_m.value_or(PlannerOptions::kAutoFallbackDelta_m);
    }
    if (time_limit_s) scenario.planner.time_limit_s = *time_limit_s;
    std::optional<Eigen::Vector3d> return_goal;
    if (!home_text.empty()) {
      return_goal = parseVec3(home_text, "--home");
      checkHomeOverride(world, scenario, *return_goal);
    }
    std::unique_ptr<rope::planner::Planner> planner;
    try {
      rope::planner::PlannerConfig config{scenario.planner.delta_m, scenario.planner.seed};
      config.delta_auto = scenario.planner.delta_auto;
      config.speed_mps = scenario.uav.max_speed_mps;  // the return leg's speed
      planner = rope::planner::makePlanner(planner_name, config);
    } catch (const std::invalid_argument&) {
      const auto known = rope::planner::plannerNames();
      if (std::find(known.begin(), known.end(), planner_name) == known.end()) {
        throw InputError("", "--planner", planner_name, "unknown planner (known: " + names + ")");
      }
      if (!scenario.planner.delta_auto) throw;
      // A known planner that cannot choose its delta.
      const bool from_flag = !delta_text.empty();
      throw InputError(from_flag ? "" : scenario.file, from_flag ? "--delta" : "planner.delta_m",
                       "auto",
                       "auto needs --planner rrt-rope, rrt-rope-paper, rrt-rope-informed or "
                       "rrt-rope-eps, not " + planner_name);
    }
    createOutputDir(out_dir);

    FlightOptions options;
    options.seed = scenario.planner.seed;
    options.plan_time_limit_s = scenario.planner.time_limit_s;
    options.control_dt_s = dt_s;
    options.threads = threads;
    options.return_goal = return_goal;
    Flight flight(scenario, world, *planner, options);

    FlightReport report;
    CloudAccumulator cloud(scenario.map.resolution_m);
    {
      Progress progress("rope_fly " + std::filesystem::path(world_path).stem().string(), 1.0);
      std::string phase;
      report = flight.run([&](const FlightProgress& p) {
        // Exploration is the first half of the bar, the return the second.
        const double overall = p.phase == "explore" ? 0.5 * p.fraction
                               : p.phase == "return" ? 0.5 + 0.5 * p.fraction
                               : p.phase == "done"   ? 1.0
                                                     : 0.5;
        char note[96];
        std::snprintf(note, sizeof note, "%s, t = %.1f s simulated", p.phase.c_str(), p.sim_time_s);
        progress.update(overall, note);
      }, [&](const Sweep& sweep) { cloud.add(sweep); });
    }

    const LidarCloud accumulated = cloud.result();
    FlyRun run{scenario, world,  *planner,    flight,
               report,   accumulated, out_dir, planner_name, world_path};
    flown = true;  // from here on metrics.json is the flight's own
    try {
      writeFlightOutputs(run, !no_render);
    } catch (const std::exception& e) {
      // An output could not be written: the flight's metrics.json says so when it still can.
      nlohmann::json metrics = flightMetrics(run);
      metrics["success"] = false;
      metrics["failure"] = e.what();
      metrics["exit_code"] = int{kExitOutput};
      try {
        writeFileAtomically((std::filesystem::path(out_dir) / "metrics.json").string(),
                            [&](std::ostream& out) { out << metrics.dump(2) << '\n'; });
      } catch (const std::exception&) {
        // metrics.json itself is what failed: the error line is all there is.
      }
      throw;
    }
    printSummary(run, std::cout);
    if (!report.success) {
      std::cerr << "rope_fly: error: " << report.failure << '\n';
    }
    return report.exit_code;
  }, on_failure);
}
