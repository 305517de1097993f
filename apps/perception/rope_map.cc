// rope_map: flies a scenario's exploration route, scanning and mapping; writes DIR/map.bt,
// DIR/cloud.pcd (accumulated, voxel-filtered) and DIR/map.json.
#include "cli_parse.h"

#include "rope/sim/core/atomic_file.h"
#include "mesh_flags.h"
#include "rope/sim/core/cli.h"
#include "rope/sim/perception/cloud.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/flight/explorer.h"
#include "rope/sim/core/limits.h"
#include "rope/sim/scenario/scenario.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

namespace {

using namespace rope::sim;

// map.json's figures of the exploration.
nlohmann::json mapJson(const Scenario& scenario, const ExplorerOptions& options,
                       const ExplorationStats& stats, const MapVolumes& volumes,
                       std::size_t cloud_points, double write_s, int threads) {
  nlohmann::json j;
  j["world"] = scenario.file;
  j["lidar"] = options.lidar.name;
  j["resolution_m"] = scenario.map.resolution_m;
  j["occupied_m3"] = volumes.occupied_m3;
  j["free_m3"] = volumes.free_m3;
  j["sweeps"] = stats.sweeps;
  j["rays"] = stats.rays;
  j["returns"] = stats.returns;
  j["route_length_m"] = stats.route_length_m;
  j["sim_time_s"] = stats.sim_time_s;
  j["wall_time_s"] = stats.wall_time_s;
  j["scan_wall_s"] = stats.scan_wall_s;
  j["map_wall_s"] = stats.map_wall_s;
  j["real_time_factor"] = stats.sim_time_s / stats.wall_time_s;
  j["write_wall_s"] = write_s;
  j["cloud_points"] = cloud_points;
  j["threads"] = threads;
  return j;
}

// The audit of the map against the true mesh (auditMap), into map.json.
void addAudit(nlohmann::json& j, const MapAudit& a) {
  j["unknown_m3"] = a.unknown_m3;
  j["cavity_m3"] = a.cavity_m3;
  j["surface_coverage"] = a.surface_coverage;
  j["surface_samples"] = a.surface_samples;
  j["free_in_rock_m3"] = a.free_in_rock_m3;
  j["free_in_rock_fraction"] = a.free_in_rock_fraction;
  j["free_outside_region_m3"] = a.free_outside_region_m3;
  j["free_leaves"] = a.free_leaves;
  j["free_leaves_crossing_wall"] = a.free_leaves_crossing_wall;
  j["free_leaves_crossing_wall_fraction"] =
      a.free_leaves > 0 ? static_cast<double>(a.free_leaves_crossing_wall) / a.free_leaves : 0.0;
}

}  // namespace

namespace {

// An empty map is no map: nothing was seen (a route outside the cavity, a lidar that never
// returns); say so rather than report 0 m^3 as a success.
void requireSomethingMapped(const rope::sim::MapVolumes& volumes, std::size_t cloud_points,
                            std::size_t sweeps) {
  using namespace rope::sim;
  if (!(volumes.occupied_m3 + volumes.free_m3 > 0.0) || cloud_points == 0) {
    throw JobFailure("the map is empty (" + numberText(volumes.occupied_m3) + " m^3 occupied, " +
                     numberText(volumes.free_m3) + " m^3 free, " + std::to_string(cloud_points) +
                     " cloud points after " + std::to_string(sweeps) + " sweeps)");
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rope::sim;
  CLI::App app{
      "Flies a scenario's exploration route (home -> route -> mission_end) at its speed, "
      "scans at the lidar's rate and maps every sweep. Writes DIR/map.bt, DIR/cloud.pcd "
      "and DIR/map.json; prints the figures on stdout."};
  std::string world_path, out_dir;
  int threads = 0;
  std::size_t max_sweeps = 0;
  std::size_t samples = 200'000;
  bool audit = true;
  app.add_option("--world", world_path, "scenario file (worlds/*.yaml)")->required();
  app.add_option("--out", out_dir, "output directory")->required();
  app.add_option("--threads", threads, ranged("worker threads (0: all cores)", limits::kThreads));
  app.add_option("--max-sweeps", max_sweeps, "stop after this many sweeps (0: the whole route)");
  app.add_option("--surface-samples", samples,
                 "mesh surface samples for surface_coverage, at most " +
                     std::to_string(limits::kMaxSurfaceSamples))
      ->capture_default_str();
  app.add_flag("!--no-audit", audit, "skip the audit against the true mesh");
  MeshFlags mesh_flags;
  mesh_flags.add(app);
  if (const auto code = parseCommandLine(app, argc, argv, "rope_map")) return *code;

  bool out_ready = false;
  const auto write_json = [&](const nlohmann::json& doc) {
    writeFileAtomically((std::filesystem::path(out_dir) / "map.json").string(),
                        [&](std::ostream& out) { out << doc.dump(2) << '\n'; });
  };
  // A run that fails after the output folder exists leaves a map.json saying why.
  const auto on_failure = [&](const std::string& message, int code) {
    if (!out_ready) return;
    write_json(
        {{"world", world_path}, {"success", false}, {"error", message}, {"exit_code", code}});
  };

  return runMain(
      "rope_map",
      [&] {
        const auto prepare = [&] {
          removeStaleOutputs(out_dir, {"map.bt", "cloud.pcd", "map.json"});
          out_ready = true;
        };
        if (std::error_code ec; std::filesystem::is_directory(out_dir, ec)) prepare();
        checkFlag(app, "--threads", threads, limits::kThreads);
        checkUnsignedFlag(app, "--max-sweeps");
        checkUnsignedFlag(app, "--surface-samples", limits::kMaxSurfaceSamples);
        LoadedScenario loaded = [&] {
          const Activity loading("loading the scenario " + world_path + " and its mesh");
          return loadScenarioWithWorld(world_path, [&](Scenario& s) { mesh_flags.apply(s); });
        }();
        printMeshWarnings("rope_map", loaded);
        const Scenario& scenario = loaded.scenario;
        ExplorerOptions options = explorerOptions(scenario);
        options.threads = threads;
        createOutputDir(out_dir);
        prepare();
        const std::filesystem::path dir(out_dir);
        Explorer explorer(loaded.world, options);
        CloudAccumulator cloud(scenario.map.resolution_m);
        ExplorationStats stats;
        {
          Progress progress("rope_map", 1.0);
          stats = explorer.run(
              {}, [&](double f) { progress.update(f, "flying"); }, max_sweeps,
              [&](const Sweep& s) { cloud.add(s); });
          progress.finish();
        }
        const MapVolumes volumes = mapVolumes(explorer.mapper().tree());
        const LidarCloud filtered = cloud.result();
        requireSomethingMapped(volumes, filtered.size(), stats.sweeps);
        const auto t0 = std::chrono::steady_clock::now();
        explorer.mapper().save((dir / "map.bt").string());
        savePcd(filtered, (dir / "cloud.pcd").string());
        const double write_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

        nlohmann::json j =
            mapJson(scenario, options, stats, volumes, filtered.size(), write_s, threads);
        if (audit) {
          addAudit(j, auditMap(explorer.mapper().tree(), loaded.world, samples, 1));
        } else {
          j["unknown_m3"] = nullptr;
          j["surface_coverage"] = nullptr;
        }
        j["success"] = true;
        write_json(j);
        for (const auto& [key, value] : j.items()) {
          std::printf("%s: %s\n", key.c_str(), value.dump().c_str());
        }
        return static_cast<int>(kExitOk);
      },
      on_failure);
}
