// rope_fly: the closed-loop return-to-home scenario. Explores, maps, plans home with RRT-Rope on
// the live map, flies home while scanning, checks every step against the true mesh, and writes
// metrics.json, path.csv, trajectory.csv, map.bt, cloud.pcd, the renders and report.png in DIR.
#include "cli_parse.h"
#include "fault_flags.h"
#include "fly_outputs.h"
#include "planner_flags.h"

#include "rope/planner_ompl/planner_registry.h"
#include "rope/sim/core/atomic_file.h"
#include "mesh_flags.h"
#include "rope/sim/core/cli.h"
#include "rope/sim/scenario/delta_model.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/flight/flight.h"
#include "rope/sim/core/limits.h"
#include "rope/sim/scenario/scenario.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

namespace {

using namespace rope::sim;

// The command line.
struct Flags {
  std::string world_path;
  std::string out_dir;
  std::optional<std::uint64_t> seed;
  std::string planner_name;  // empty: the scenario's planner.name
  std::string delta_text;    // a number or auto
  std::string delta_model;   // a file or search; empty: the scenario's
  std::optional<double> time_limit_s;
  std::string home_text;
  int threads = 0;
  bool no_render = false;
  double dt_s = 0.05;
  std::vector<std::string> fault_specs;  // --fault NAME=VALUE
  MeshFlags mesh_flags;
};

void addFlags(CLI::App& app, Flags& f) {
  app.add_option("--world", f.world_path, "scenario file (worlds/*.yaml)")->required();
  app.add_option("--out", f.out_dir,
                 "output directory (the outputs of an earlier run there are replaced, or removed "
                 "when this run fails)")
      ->required();
  app.add_option("--seed", f.seed,
                 "seed of the planner and the lidar noise, an integer in [0, 2^64 - 1] (default: "
                 "scenario's)");
  app.add_option("--planner", f.planner_name,
                 "the planner (default: the scenario's planner.name, rrt-rope when it names none), "
                 "one of: " +
                     plannerList());
  app.add_option("--delta", f.delta_text,
                 ranged("RRT-Rope node spacing (default: scenario's)", limits::kDelta_m) +
                     ", or auto: RRT-Rope at the delta model's delta for each query's distance "
                     "and the return speed, or without a model at a few candidate deltas, the "
                     "shortest path kept (docs/planners.md, delta: auto)")
      ->check(numberOrAuto());
  app.add_option("--delta-model", f.delta_model,
                 "with auto: the delta model file (rope_paper's delta_model.json), or search "
                 "(default: the scenario's planner.delta_model, else delta_model.json beside the "
                 "scenario, else search)");
  app.add_option("--time-limit", f.time_limit_s,
                 ranged("planning deadline per query (default: scenario's)", limits::kTimeLimit_s));
  app.add_option("--home", f.home_text,
                 "return to x,y,z instead of the scenario's home (take-off stays at home)");
  app.add_option("--threads", f.threads,
                 ranged("lidar and mapping threads, 0 = all cores", limits::kThreads))
      ->capture_default_str();
  app.add_option("--dt", f.dt_s, ranged("control step in simulated seconds", limits::kControlDt_s))
      ->capture_default_str();
  app.add_flag("--no-render", f.no_render, "skip the renders and report.png");
  addFaultFlag(app, f.fault_specs);
  f.mesh_flags.add(app);
}

// The flags that override the scenario (--seed, --planner, --delta, --time-limit), and the
// return goal of --home.
// `delta_m`: --delta's number, or nothing for auto (read only when --delta was given).
std::optional<Eigen::Vector3d> applyFlags(const Flags& f, const std::optional<double>& delta_m,
                                          LoadedScenario& loaded) {
  Scenario& scenario = loaded.scenario;
  if (f.seed) scenario.planner.seed = *f.seed;
  if (!f.planner_name.empty()) scenario.planner.name = f.planner_name;
  if (!f.delta_text.empty()) {  // the flag overrides the scenario's number or auto
    scenario.planner.delta_auto = !delta_m;
    scenario.planner.delta_m = delta_m.value_or(PlannerOptions::kAutoFallbackDelta_m);
  }
  if (f.time_limit_s) scenario.planner.time_limit_s = *f.time_limit_s;
  if (!f.delta_model.empty()) {
    scenario.planner.delta_model_file = f.delta_model == "search" ? "" : f.delta_model;
  }
  std::optional<Eigen::Vector3d> return_goal;
  if (!f.home_text.empty()) {
    return_goal = parseVec3(f.home_text, "--home");
    checkHomeOverride(loaded.world, scenario, *return_goal);
  }
  return return_goal;
}

// With delta auto, the delta model's points for the scenario's planner. A model without any for
// that planner is not used (it was fitted on another planner's times): the query searches, which
// is said on stderr, and the scenario no longer names the file (metrics.json's delta_model).
rope::planner::DeltaModel deltaModelOf(Scenario& scenario) {
  if (!scenario.planner.delta_auto || scenario.planner.delta_model_file.empty()) return {};
  const auto [model, fitted] =
      readDeltaModel(scenario.planner.delta_model_file, scenario.planner.name);
  if (model.empty()) {
    std::cerr << "rope_fly: delta auto: " << scenario.planner.delta_model_file
              << " has no points for the planner " << scenario.planner.name
              << " (it has: " << fitted << "); searching at each query instead\n";
    scenario.planner.delta_model_file.clear();
  }
  return model;
}

// The planner of --planner with the scenario's settings; a usage error names the flag or the
// scenario field that is wrong.
std::unique_ptr<rope::planner::Planner> plannerOf(const Flags& f, const Scenario& scenario,
                                                  const rope::planner::DeltaModel& model) {
  rope::planner::PlannerConfig config{scenario.planner.delta_m, scenario.planner.seed};
  config.delta_auto = scenario.planner.delta_auto;
  config.speed_mps = scenario.uav.max_speed_mps;  // the return leg's speed
  config.delta_model = model;
  const bool delta_flag = !f.delta_text.empty();
  const bool name_flag = !f.planner_name.empty();
  return makeFlagPlanner(scenario.planner.name, config, delta_flag ? "" : scenario.file,
                         delta_flag ? "--delta" : "planner.delta_m", name_flag ? "" : scenario.file,
                         name_flag ? "--planner" : "planner.name");
}

// Flies the mission with a progress bar (the mission's fraction: simulated time over its
// planned time, forward only), accumulating every mapped sweep into the cloud.
FlightReport flyWithProgress(Flight& flight, const std::string& world_path,
                             CloudAccumulator& cloud) {
  Progress progress("rope_fly " + std::filesystem::path(world_path).stem().string(), 1.0);
  return flight.run(
      [&](const FlightProgress& p) {
        char note[128];
        std::snprintf(note, sizeof note, "%s, t = %.1f of about %.1f s simulated", p.phase.c_str(),
                      p.sim_time_s, p.sim_time_s + p.remaining_s);
        progress.update(p.mission_fraction, note);
      },
      [&](const Sweep& sweep) { cloud.add(sweep); });
}

// Writes the flight's outputs; when one cannot be written, the flight's metrics.json says so
// (when it still can) and the error goes on.
void writeOutputs(const FlyRun& run, bool render_images) {
  try {
    writeFlightOutputs(run, render_images);
  } catch (const std::exception& e) {
    nlohmann::json metrics = flightMetrics(run);
    metrics["success"] = false;
    metrics["failure"] = e.what();
    metrics["exit_code"] = int{kExitOutput};
    try {
      writeFileAtomically((std::filesystem::path(run.out_dir) / "metrics.json").string(),
                          [&](std::ostream& out) { out << metrics.dump(2) << '\n'; });
    } catch (const std::exception&) {
      // metrics.json itself is what failed: the error line is all there is.
    }
    throw;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Flies a stope scenario in closed loop: explore from home to mission_end while the lidar "
      "maps, plan home on the live map, fly home while scanning (replanning when the map blocks "
      "the path), every step checked against the true mesh. Writes metrics.json, path.csv, "
      "trajectory.csv, map.bt, cloud.pcd, render_*.png and report.png in --out."};
  Flags f;
  addFlags(app, f);
  if (const auto code = parseCommandLine(app, argc, argv, "rope_fly")) return *code;

  // A run that fails before its flight ends leaves a metrics.json saying why.
  bool flown = false;
  const auto on_failure = [&](const std::string& message, int code) {
    if (!flown) writeFailureMetrics(f.out_dir, f.world_path, message, code);
  };

  return runMain(
      "rope_fly",
      [&]() {
        removeFlightOutputs(f.out_dir);
        checkUnsignedFlag(app, "--seed");
        const std::optional<double> delta_m =
            f.delta_text.empty()
                ? std::nullopt
                : numberOrAutoValue(app, "--delta", f.delta_text, limits::kDelta_m);
        checkFlag(app, "--time-limit", f.time_limit_s.value_or(0.0), limits::kTimeLimit_s);
        checkFlag(app, "--threads", f.threads, limits::kThreads);
        checkFlag(app, "--dt", f.dt_s, limits::kControlDt_s);
        const FaultOptions faults = parseFaults(f.fault_specs);
        LoadedScenario loaded = [&] {
          const Activity loading("loading the scenario " + f.world_path + " and its mesh");
          return loadScenarioWithWorld(f.world_path, [&](Scenario& s) { f.mesh_flags.apply(s); });
        }();
        printMeshWarnings("rope_fly", loaded);
        const std::optional<Eigen::Vector3d> return_goal = applyFlags(f, delta_m, loaded);
        // The planner without a model first: a planner that cannot choose its delta is refused
        // before the model is read.
        std::unique_ptr<rope::planner::Planner> planner = plannerOf(f, loaded.scenario, {});
        if (const rope::planner::DeltaModel model = deltaModelOf(loaded.scenario); !model.empty()) {
          planner = plannerOf(f, loaded.scenario, model);
        }
        const Scenario& scenario = loaded.scenario;
        const MeshWorld& world = loaded.world;
        createOutputDir(f.out_dir);

        FlightOptions options;
        options.seed = scenario.planner.seed;
        options.plan_time_limit_s = scenario.planner.time_limit_s;
        options.control_dt_s = f.dt_s;
        options.threads = f.threads;
        options.return_goal = return_goal;
        options.faults = faults;
        Flight flight(scenario, world, *planner, options);
        CloudAccumulator cloud(scenario.map.resolution_m);
        const FlightReport report = flyWithProgress(flight, f.world_path, cloud);

        const LidarCloud accumulated = cloud.result();
        FlyRun run{scenario,    world,       *planner,  flight,
                   report,      accumulated, f.out_dir, scenario.planner.name,
                   f.world_path};
        run.faults = faults;
        flown = true;  // from here on metrics.json is the flight's own
        writeOutputs(run, !f.no_render);
        printSummary(run, std::cout);
        if (!report.success) std::cerr << "rope_fly: error: " << report.failure << '\n';
        return report.exit_code;
      },
      on_failure);
}
