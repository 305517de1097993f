#include "rope/sim/flight/explorer.h"

#include "rope/sim/core/errors.h"
#include "rope/sim/map/planning_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>

namespace rope::sim {
namespace {

std::string world(const std::string& name) {
  return std::string(ROPE_SOURCE_DIR) + "/worlds/" + name + ".yaml";
}

// Mapping env2 with the scenario's own settings (rope_map's library path) meets the map bars.
TEST(Explorer, Env2MapCoversTheSurfaceAndKeepsFreeSpaceOutOfTheRock) {
  LoadedScenario s = loadScenarioWithWorld(world("env2"));
  // The scenario's flight, lidar and map resolution, with half the columns per revolution to keep
  // the test short (rope_map itself, with all 1024, is measured in the report).
  ExplorerOptions o = explorerOptions(s.scenario);
  o.lidar.columns /= 2;
  Explorer explorer(s.world, o);
  const ExplorationStats stats = explorer.run();
  EXPECT_GT(stats.sweeps, 50u);
  EXPECT_NEAR(stats.sim_time_s, stats.sweeps * 0.1, 0.1 + 1e-9);
  const MapAudit a = auditMap(explorer.mapper().tree(), s.world, 100'000, 1);
  std::printf(
      "env2 at %.2f m: %zu sweeps, surface coverage %.2f%%, free volume in rock %.3f%% "
      "(%.2f of %.1f m3), free leaves crossing the wall %.2f%% (%zu of %zu)\n",
      s.scenario.map.resolution_m, stats.sweeps, 100 * a.surface_coverage,
      100 * a.free_in_rock_fraction, a.free_in_rock_m3, a.free_m3,
      100.0 * a.free_leaves_crossing_wall / a.free_leaves, a.free_leaves_crossing_wall,
      a.free_leaves);
  EXPECT_GE(a.surface_coverage, 0.95);
  EXPECT_LE(a.free_in_rock_fraction, 0.005);
  EXPECT_GT(a.free_m3, 0.5 * a.cavity_m3);
}

// After mapping, the planning map never calls free a point closer than the UAV radius to the true
// mesh: dense samples in the band next to the walls, and uniform samples in the bounds.
void expectPlanningMapSafe(const std::string& name, std::size_t max_sweeps) {
  LoadedScenario s = loadScenarioWithWorld(world(name));
  ExplorerOptions o = explorerOptions(s.scenario);
  o.lidar.columns /= 2;  // lighter; the planning map's guarantee does not depend on the density
  Explorer explorer(s.world, o);
  (void)explorer.run({}, {}, max_sweeps);
  PlanningMapOptions po;
  po.radius_m = s.scenario.uav.radius_m;
  po.margin_m = s.scenario.uav.safety_margin_m;
  po.unknown_is_blocked = s.scenario.map.unknown_is_blocked;
  const PlanningMap map(explorer.mapper().tree(), po);
  const TriangleMesh& mesh = s.world.mesh();
  std::size_t near_wall = 0, free_near_wall = 0, free_uniform = 0;
  double closest = 1e9;
  // Walk the triangles in a fixed stride, stepping off each along its free-side normal.
  const std::size_t stride = std::max<std::size_t>(1, mesh.triangles.size() / 40'000);
  for (std::size_t t = 0; t < mesh.triangles.size(); t += stride) {
    const Eigen::Vector3d a = mesh.vertices[mesh.triangles[t][0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[mesh.triangles[t][1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[mesh.triangles[t][2]].cast<double>();
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    const Eigen::Vector3d centre = (a + b + c) / 3.0;
    for (const double d : {0.05, 0.2, 0.35, 0.45, 0.6, 0.8, 1.0, 1.3}) {
      const Eigen::Vector3d q = centre + d * n;
      ++near_wall;
      if (!map.isFree(q)) continue;
      ++free_near_wall;
      const double clearance = s.world.clearance_m(q);
      closest = std::min(closest, clearance);
      ASSERT_GE(clearance, po.radius_m) << name << " at " << q.transpose();
      ASSERT_TRUE(s.world.inFreeSpace(q)) << name << " at " << q.transpose();
    }
  }
  const planner::Bounds bounds = map.bounds();
  for (int i = 0; i < 20'000; ++i) {
    const Eigen::Vector3d f((i * 0.6180339887) - std::floor(i * 0.6180339887),
                            (i * 0.7548776662) - std::floor(i * 0.7548776662),
                            (i * 0.5698402910) - std::floor(i * 0.5698402910));
    const Eigen::Vector3d q = bounds.min_m + f.cwiseProduct(bounds.size_m());
    if (!map.isFree(q)) continue;
    ++free_uniform;
    ASSERT_GE(s.world.clearance_m(q), po.radius_m) << name << " at " << q.transpose();
    ASSERT_TRUE(s.world.inFreeSpace(q)) << name << " at " << q.transpose();
  }
  std::printf(
      "%s: %zu of %zu near-wall samples free (closest to the mesh %.3f m), %zu uniform "
      "samples free\n",
      name.c_str(), free_near_wall, near_wall, closest, free_uniform);
  EXPECT_GT(free_near_wall, near_wall / 50);  // not vacuous
  EXPECT_GT(free_uniform, 100u);
}

TEST(Explorer, PlanningMapSafeOnEnv1) { expectPlanningMapSafe("env1", 120); }
TEST(Explorer, PlanningMapSafeOnEnv2) { expectPlanningMapSafe("env2", 120); }
TEST(Explorer, PlanningMapSafeOnEnv3) { expectPlanningMapSafe("env3", 120); }

// The planning map brought up to date from the mapper's record of updated blocks, every few
// sweeps of a real flight, is the map rebuilt from scratch, cell for cell.
TEST(Explorer, PlanningMapUpdatedFromTheMapperMatchesARebuild) {
  LoadedScenario s = loadScenarioWithWorld(world("env1"));
  ExplorerOptions o = explorerOptions(s.scenario);
  o.lidar.columns /= 4;
  Explorer explorer(s.world, o);
  PlanningMapOptions po;
  po.radius_m = s.scenario.uav.radius_m;
  po.margin_m = s.scenario.uav.safety_margin_m;
  std::unique_ptr<PlanningMap> live;
  std::uint64_t seen = 0;
  int compared = 0;
  std::size_t changed = 0, read = 0;
  const auto compare = [&](const Sweep&) {
    const Mapper& mapper = explorer.mapper();
    if (mapper.inserts() % 8 != 0) return;
    if (!live) {
      live = std::make_unique<PlanningMap>(mapper.tree(), po);
    } else {
      live->update(mapper.tree(), mapper.blocksUpdatedSince(seen));
      changed += live->stats().blocks_changed;
      read += live->stats().blocks_read;
    }
    seen = mapper.inserts();
    const PlanningMap scratch(mapper.tree(), po);
    ASSERT_EQ(live->bounds().min_m, scratch.bounds().min_m);
    ASSERT_EQ(live->bounds().max_m, scratch.bounds().max_m);
    const octomap::OcTree& tree = mapper.tree();
    const double h = tree.getResolution();
    const planner::Bounds b = scratch.bounds();
    const octomap::OcTreeKey lo =
        tree.coordToKey(b.min_m.x() + 0.5 * h, b.min_m.y() + 0.5 * h, b.min_m.z() + 0.5 * h);
    const octomap::OcTreeKey hi =
        tree.coordToKey(b.max_m.x() - 0.5 * h, b.max_m.y() - 0.5 * h, b.max_m.z() - 0.5 * h);
    for (int z = lo[2] - 1; z <= hi[2] + 1; ++z) {
      for (int y = lo[1] - 1; y <= hi[1] + 1; ++y) {
        for (int x = lo[0] - 1; x <= hi[0] + 1; ++x) {
          const octomap::OcTreeKey k(x, y, z);
          ASSERT_EQ(live->cellDistance_m(k), scratch.cellDistance_m(k))
              << x << " " << y << " " << z;
        }
      }
    }
    ++compared;
  };
  (void)explorer.run(compare, {}, 48);
  EXPECT_EQ(compared, 6);
  std::printf("env1, 48 sweeps: the updates read %zu blocks, of which %zu changed\n", read,
              changed);
  EXPECT_GT(changed, 0u);
}

TEST(Explorer, SameMapWhateverTheThreadCount) {
  LoadedScenario s = loadScenarioWithWorld(world("env2"));
  std::string bytes[2];
  for (int k = 0; k < 2; ++k) {
    ExplorerOptions o = explorerOptions(s.scenario);
    o.threads = k + 1;
    Explorer explorer(s.world, o);
    (void)explorer.run({}, {}, 8);
    std::ostringstream out;
    explorer.mapper().tree().writeBinaryConst(out);
    bytes[k] = out.str();
  }
  EXPECT_EQ(bytes[0], bytes[1]);
}

TEST(Explorer, BadOptionsThrow) {
  LoadedScenario s = loadScenarioWithWorld(world("env2"));
  Scenario bad = s.scenario;
  bad.lidar.preset = "hdl-64";
  EXPECT_THROW((void)explorerOptions(bad), InputError);
  ExplorerOptions o = explorerOptions(s.scenario);
  o.waypoints.resize(1);
  EXPECT_THROW(Explorer(s.world, o), InputError);
  o = explorerOptions(s.scenario);
  o.map.resolution_m = 0.0;
  EXPECT_THROW(Explorer(s.world, o), InputError);
}

}  // namespace
}  // namespace rope::sim
