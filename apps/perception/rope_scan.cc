// rope_scan: one lidar sweep from a pose in a scenario's world; writes DIR/scan.pcd and prints the
// ray count, the returns and the rays per second.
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

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>

int main(int argc, char** argv) {
  using namespace rope::sim;
  CLI::App app{
      "Casts one lidar sweep in a scenario's world and writes DIR/scan.pcd (x, y, z, range, "
      "ring; world frame, binary PCD)."};
  std::string world_path, pose_text, preset, out_dir;
  int threads = 0;
  app.add_option("--world", world_path, "scenario file (worlds/*.yaml)")->required();
  app.add_option("--pose", pose_text, "UAV position x,y,z[,yaw_deg] in metres (default: home)");
  app.add_option("--lidar", preset,
                 "lidar preset: os1-64, os1-128, vlp-16 (default: the scenario's)");
  app.add_option("--out", out_dir, "output directory")->required();
  app.add_option("--threads", threads, ranged("worker threads (0: all cores)", limits::kThreads));
  MeshFlags mesh_flags;
  mesh_flags.add(app);
  if (const auto code = parseCommandLine(app, argc, argv, "rope_scan")) return *code;

  return runMain("rope_scan", [&] {
    if (std::error_code ec; std::filesystem::is_directory(out_dir, ec)) {
      removeStaleOutputs(out_dir, {"scan.pcd"});
    }
    checkFlag(app, "--threads", threads, limits::kThreads);
    LoadedScenario loaded = [&] {
      const Activity loading("loading the scenario " + world_path + " and its mesh");
      return loadScenarioWithWorld(world_path, [&](Scenario& s) { mesh_flags.apply(s); });
    }();
    printMeshWarnings("rope_scan", loaded);
    const Scenario& scenario = loaded.scenario;
    const MeshWorld& world = loaded.world;
    ExplorerOptions options = explorerOptions(scenario);
    if (!preset.empty()) {
      const LidarSpec chosen = lidarPreset(preset);
      options.lidar.beam_elevation_deg = chosen.beam_elevation_deg;
      options.lidar.columns = chosen.columns;
      options.lidar.rate_hz = chosen.rate_hz;
      options.lidar.min_range_m = chosen.min_range_m;
      options.lidar.max_range_m = chosen.max_range_m;
      options.lidar.name = chosen.name;
    }
    Eigen::Vector3d position = scenario.home;
    double yaw_deg = 0.0;
    if (!pose_text.empty()) {
      const auto v = parseDoubles(pose_text, "--pose", 3, 4);
      position = {v[0], v[1], v[2]};
      if (v.size() == 4) yaw_deg = v[3];
      if (std::abs(yaw_deg) > 360.0) {
        throw InputError("", "--pose", pose_text, "yaw_deg must be in [-360, 360] degrees");
      }
      if (!world.bounds().contains(position)) {
        throw InputError("", "--pose", pose_text, "outside the world's bounds");
      }
      if (!world.inFreeSpace(position)) {
        throw InputError("", "--pose", pose_text, "inside the rock, not in the cavity");
      }
    }
    createOutputDir(out_dir);
    const Lidar lidar(options.lidar, options.mount, options.seed);
    Eigen::Isometry3d body = Eigen::Isometry3d::Identity();
    body.translation() = position;
    body.linear() = Eigen::AngleAxisd(yaw_deg * std::numbers::pi / 180.0, Eigen::Vector3d::UnitZ())
                        .toRotationMatrix();
    const auto t0 = std::chrono::steady_clock::now();
    // As in a flight: no ray leaves the mine through a hole in its mesh.
    const RayBound bound = [&world](const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                    double end_m,
                                    bool met) { return world.freeRayLength(o, d, end_m, met); };
    const Sweep sweep = lidar.scan(
        world.shape(), [&](double) { return body; }, 0.0, 0, threads, bound);
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::string pcd = (std::filesystem::path(out_dir) / "scan.pcd").string();
    savePcd(toCloud(sweep), pcd);
    std::printf("lidar: %s (%d beams x %d columns)\n", lidar.spec().name.c_str(), sweep.beams,
                sweep.columns);
    std::printf("rays: %zu\n", sweep.rays());
    std::printf("hits: %zu\n", sweep.returns());
    std::printf("scan_ms: %.2f\n", 1e3 * wall_s);
    std::printf("rays_per_s: %.0f\n", static_cast<double>(sweep.rays()) / wall_s);
    std::printf("wrote: %s\n", pcd.c_str());
    return static_cast<int>(kExitOk);
  });
}
