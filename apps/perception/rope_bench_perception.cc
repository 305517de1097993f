// rope_bench_perception: speed of the perception chain on a scenario world (env2 by default),
// each figure side by side with its baseline, as medians over repeats:
//   (a) rays per second of one OS1-64 and one OS1-128 sweep: single-thread btCollisionWorld::rayTest
//       versus Lidar::scan on all cores;
//   (b) ms per OS1-64 sweep of map insertion at 0.1 m and 0.2 m: OcTree::insertPointCloud versus
//       Mapper::insert, with the agreement of the occupied voxels;
//   (c) the rope_map flight: wall time over simulated time.
// Ends with one JSON log line holding the parameters and the figures.
#include "cli_parse.h"
#include "rope/sim/core/cli.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/flight/explorer.h"
#include "rope/sim/scenario/scenario.h"

#include <BulletCollision/CollisionDispatch/btCollisionWorld.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <octomap/OcTree.h>
#include <tbb/info.h>

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <functional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace {

using namespace rope::sim;
using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double timeIt(const std::function<void()>& f) {
  const auto t0 = Clock::now();
  f();
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// CPU time of the calling thread: for single-thread runs, unaffected by other processes.
double threadCpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
// CPU time of the whole process (every thread).
double processCpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double cpuTimeIt(const std::function<void()>& f) {
  const double t0 = threadCpu_s();
  f();
  return threadCpu_s() - t0;
}

std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

std::set<std::tuple<int, int, int>> occupiedKeys(const octomap::OcTree& t) {
  std::set<std::tuple<int, int, int>> s;
  const double h = t.getResolution();
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) {
    if (!t.isNodeOccupied(*it)) continue;
    const int span = 1 << (t.getTreeDepth() - it.getDepth());
    const double off = 0.5 * it.getSize() - 0.5 * h;
    const octomap::point3d c = it.getCoordinate();
    const octomap::OcTreeKey k = t.coordToKey(c.x() - off, c.y() - off, c.z() - off);
    for (int z = 0; z < span; ++z)
      for (int y = 0; y < span; ++y)
        for (int x = 0; x < span; ++x) s.insert({k[0] + x, k[1] + y, k[2] + z});
  }
  return s;
}

// (a) Lidar rays per second on one sweep at the pose `still`, against Bullet's rayTest.
void benchRays(const MeshWorld& world, const ExplorerOptions& base, const PoseAtTime& still,
               int repeats, nlohmann::json& log) {
  std::printf("\n(a) lidar rays per second, one sweep (median of %d)\n", repeats);
  std::printf("  %-8s %8s %16s %16s %16s %8s %12s\n", "preset", "rays", "rayTest 1 thr",
              "ours 1 thr", "ours all cores", "speedup", "max |dr| mm");
  for (const std::string preset : {"os1-64", "os1-128"}) {
    LidarSpec spec = lidarPreset(preset);  // no noise: ranges are compared with the baseline's
    const Lidar lidar(spec, base.mount, base.seed);
    Sweep ours;
    std::vector<double> t_ours, t_base, t_one, c_one, c_base;
    for (int r = 0; r < repeats; ++r) {
      t_ours.push_back(timeIt([&] { ours = lidar.scan(world.shape(), still, 0.0, 0, 0); }));
      t_one.push_back(timeIt([&] { (void)lidar.scan(world.shape(), still, 0.0, 0, 1); }));
      c_one.push_back(cpuTimeIt([&] { (void)lidar.scan(world.shape(), still, 0.0, 0, 1); }));
    }
    std::vector<float> base_range(ours.rays());
    const btCollisionWorld& cw = world.collisionWorld();
    for (int r = 0; r < repeats; ++r) {
      const double cpu0 = threadCpu_s();
      t_base.push_back(timeIt([&] {
        for (std::size_t i = 0; i < ours.rays(); ++i) {
          const Eigen::Vector3f o = ours.origin(i);
          const Eigen::Vector3f e = o + static_cast<float>(spec.max_range_m) * ours.directions[i];
          const btVector3 from(o.x(), o.y(), o.z()), to(e.x(), e.y(), e.z());
          btCollisionWorld::ClosestRayResultCallback cb(from, to);
          cw.rayTest(from, to, cb);
          base_range[i] = cb.hasHit()
                              ? cb.m_closestHitFraction * static_cast<float>(spec.max_range_m)
                              : std::nanf("");
        }
      }));
      c_base.push_back(threadCpu_s() - cpu0);
    }
    double worst = 0.0;
    for (std::size_t i = 0; i < ours.rays(); ++i) {
      if (ours.hasReturn(i) && !std::isnan(base_range[i])) {
        worst = std::max(worst, std::abs(static_cast<double>(ours.ranges_m[i]) - base_range[i]));
      }
    }
    const double rays = static_cast<double>(ours.rays());
    const double ours_rps = rays / median(t_ours), base_rps = rays / median(t_base);
    const double one_rps = rays / median(t_one);
    std::printf("  %-8s %8zu %14.2fM %14.2fM %14.2fM %7.2fx %12.3f\n", preset.c_str(), ours.rays(),
                base_rps / 1e6, one_rps / 1e6, ours_rps / 1e6, ours_rps / base_rps, 1e3 * worst);
    std::printf("  %-8s single-thread CPU time per ray: rayTest %.0f ns, ours %.0f ns\n", "",
                1e9 * median(c_base) / rays, 1e9 * median(c_one) / rays);
    log["cpu_ns_per_ray"][preset] = {{"raytest", 1e9 * median(c_base) / rays},
                                     {"ours", 1e9 * median(c_one) / rays}};
    log["rays_per_s"][preset] = {{"raytest_1_thread", base_rps},
                                 {"ours", ours_rps},
                                 {"ours_1_thread", one_rps},
                                 {"speedup", ours_rps / base_rps},
                                 {"max_range_diff_m", worst}};
  }
}

// (b) Map insertion of one OS1-64 sweep (with the scenario's noise) into an empty map, against
// OcTree::insertPointCloud.
void benchInsertion(const MeshWorld& world, const ExplorerOptions& base, const PoseAtTime& still,
                    int repeats, nlohmann::json& log) {
  LidarSpec spec64 = base.lidar;
  {
    const LidarSpec p = lidarPreset("os1-64");
    spec64.beam_elevation_deg = p.beam_elevation_deg;
    spec64.columns = p.columns;
    spec64.max_range_m = p.max_range_m;
  }
  const Sweep sweep = Lidar(spec64, base.mount, base.seed).scan(world.shape(), still, 0.0, 0);
  octomap::Pointcloud cloud;
  for (std::size_t i = 0; i < sweep.rays(); ++i) {
    if (!sweep.hasReturn(i)) continue;
    const Eigen::Vector3f p = sweep.point(i);
    cloud.push_back(p.x(), p.y(), p.z());
  }
  const octomap::point3d origin(sweep.origins[0].x(), sweep.origins[0].y(), sweep.origins[0].z());
  std::printf(
      "\n(b) map insertion, one OS1-64 sweep (%zu returns) into an empty map (median of %d)\n",
      cloud.size(), repeats);
  std::printf("  %-6s %22s %14s %8s %18s %18s\n", "res m", "insertPointCloud ms", "ours ms",
              "speedup", "occupied agree %", "CPU ms base/ours");
  for (const double res : {0.1, 0.2}) {
    std::vector<double> t_base, t_ours, c_base, c_ours;
    std::unique_ptr<octomap::OcTree> plain;
    std::unique_ptr<Mapper> mapper;
    for (int r = 0; r < repeats; ++r) {
      plain = std::make_unique<octomap::OcTree>(res);
      double cpu0 = processCpu_s();
      t_base.push_back(timeIt([&] { plain->insertPointCloud(cloud, origin); }));
      c_base.push_back(processCpu_s() - cpu0);
      MapperOptions o = base.map;
      o.resolution_m = res;
      mapper = std::make_unique<Mapper>(o);
      cpu0 = processCpu_s();
      t_ours.push_back(timeIt([&] { mapper->insert(sweep); }));
      c_ours.push_back(processCpu_s() - cpu0);
    }
    const auto a = occupiedKeys(*plain), b = occupiedKeys(mapper->tree());
    std::size_t common = 0;
    for (const auto& k : a) common += b.count(k);
    const double agree = 100.0 * common / static_cast<double>(a.size() + b.size() - common);
    std::printf("  %-6.1f %22.1f %14.1f %7.2fx %18.2f %9.0f / %.0f\n", res, 1e3 * median(t_base),
                1e3 * median(t_ours), median(t_base) / median(t_ours), agree, 1e3 * median(c_base),
                1e3 * median(c_ours));
    char key[16];
    std::snprintf(key, sizeof key, "%.1f", res);
    log["insert_ms"][key] = {{"insertPointCloud", 1e3 * median(t_base)},
                             {"ours", 1e3 * median(t_ours)},
                             {"speedup", median(t_base) / median(t_ours)},
                             {"cpu_ms_insertPointCloud", 1e3 * median(c_base)},
                             {"cpu_ms_ours", 1e3 * median(c_ours)},
                             {"occupied_agreement_pct", agree},
                             {"occupied_voxels_plain", a.size()},
                             {"occupied_voxels_ours", b.size()}};
  }
}

// (c) The mapping flight of rope_map (its first 40 sweeps with --quick).
void benchFlight(const MeshWorld& world, const Scenario& scenario, const ExplorerOptions& base,
                 const std::string& world_path, bool quick, nlohmann::json& log) {
  const std::size_t max_sweeps = quick ? 40 : 0;
  std::printf("\n(c) rope_map flight on %s at %.2f m%s\n", world_path.c_str(),
              scenario.map.resolution_m, quick ? " (first 40 sweeps)" : "");
  Explorer explorer(world, base);
  ExplorationStats s;
  const double flight_cpu0 = processCpu_s();
  {
    Progress progress("flight", 1.0);
    s = explorer.run(
        {}, [&](double f) { progress.update(f); }, max_sweeps);
  }
  const double flight_cpu = processCpu_s() - flight_cpu0;
  std::printf(
      "  sweeps %zu, simulated %.1f s, wall %.1f s (scan %.1f s, map %.1f s): %.2fx real time\n",
      s.sweeps, s.sim_time_s, s.wall_time_s, s.scan_wall_s, s.map_wall_s,
      s.sim_time_s / s.wall_time_s);
  std::printf("  CPU time %.1f s (all threads): simulated time over CPU time %.2f\n", flight_cpu,
              s.sim_time_s / flight_cpu);
  log["flight"] = {
      {"sweeps", s.sweeps},           {"sim_time_s", s.sim_time_s},
      {"wall_time_s", s.wall_time_s}, {"scan_wall_s", s.scan_wall_s},
      {"map_wall_s", s.map_wall_s},   {"real_time_factor", s.sim_time_s / s.wall_time_s},
      {"cpu_s", flight_cpu}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Perception benchmark: lidar rays/s, map insertion ms/sweep and the mapping "
      "flight's real-time factor, each against its baseline (medians)."};
  std::string world_path = std::string(ROPE_SOURCE_DIR) + "/worlds/env2.yaml";
  bool quick = false;
  int repeats = 7;
  app.add_option("--world", world_path, "scenario file (default worlds/env2.yaml)");
  app.add_flag("--quick", quick, "short run: 3 repeats, 40 sweeps of the route");
  app.add_option("--repeats", repeats, "repeats per figure, in [1, 1000]");
  if (const auto code = rope::sim::parseCommandLine(app, argc, argv, "rope_bench_perception")) {
    return *code;
  }
  if (quick) repeats = std::min(repeats, 3);

  return runMain("rope_bench_perception", [&] {
    rope::sim::checkFlag(app, "--repeats", repeats, rope::sim::Range{1.0, 1000.0, ""});
    nlohmann::json log;
    log["world"] = world_path;
    log["repeats"] = repeats;
    log["quick"] = quick;
    log["cores"] = tbb::info::default_concurrency();
    log["load_before"] = loadAverage();
    std::printf("load average before: %s; cores: %d\n", loadAverage().c_str(),
                tbb::info::default_concurrency());
    LoadedScenario loaded = loadScenarioWithWorld(world_path);
    const Scenario& scenario = loaded.scenario;
    const MeshWorld& world = loaded.world;
    const ExplorerOptions base = explorerOptions(scenario);
    // A pose in the middle of the route, level, facing +x.
    const Eigen::Vector3d at = scenario.route.empty() ? 0.5 * (scenario.home + scenario.mission_end)
                                                      : scenario.route[scenario.route.size() / 2];
    Eigen::Isometry3d body = Eigen::Isometry3d::Identity();
    body.translation() = at;
    const PoseAtTime still = [&](double) { return body; };
    std::printf("world: %s (%zu triangles), pose %.2f,%.2f,%.2f\n", world_path.c_str(),
                world.mesh().triangles.size(), at.x(), at.y(), at.z());

    benchRays(world, base, still, repeats, log);
    benchInsertion(world, base, still, repeats, log);
    benchFlight(world, scenario, base, world_path, quick, log);
    log["load_after"] = loadAverage();
    std::printf("\nload average after: %s\n", loadAverage().c_str());
    std::printf("log: %s\n", log.dump().c_str());
    return static_cast<int>(kExitOk);
  });
}
