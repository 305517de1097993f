// Checks every committed world: the mesh, the scenario's points and route, and the shortest
// return path measured on the true mesh.
#include "rope/sim/scenario/delta_model.h"
#include "rope/sim/mesh/grid_path.h"
#include "rope/sim/mesh/mesh.h"
#include "rope/sim/mesh/mesh_world.h"
#include "rope/sim/scenario/scenario.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace rope::sim {
namespace {

struct WorldCase {
  std::string name;
  double min_return_m;  // expected range of the shortest return path (paper's Env. 1-3)
  double max_return_m;
  double cell_m;  // grid cell of the shortest-path search
};

std::string yamlPath(const std::string& name) {
  return std::string(ROPE_SOURCE_DIR) + "/worlds/" + name + ".yaml";
}

class Worlds : public ::testing::TestWithParam<WorldCase> {};

TEST_P(Worlds, MeshIsClosedAndFacesTheCavity) {
  const auto& c = GetParam();
  const TriangleMesh mesh = loadMesh(std::string(ROPE_SOURCE_DIR) + "/meshes/" + c.name + ".ply");
  const MeshTopology topo = analyseTopology(mesh);
  EXPECT_TRUE(topo.closed()) << "boundary " << topo.boundary_edges << ", non-manifold "
                             << topo.nonmanifold_edges << ", inconsistent "
                             << topo.inconsistent_edges << ", degenerate "
                             << topo.degenerate_triangles;
  EXPECT_EQ(topo.edges * 2, mesh.triangles.size() * 3);
  EXPECT_GT(enclosedVolume_m3(mesh), 100.0);  // positive: triangles face the cavity
}

TEST_P(Worlds, ScenarioPointsRouteAndShortestReturn) {
  const auto& c = GetParam();
  const LoadedScenario loaded = loadScenarioWithWorld(yamlPath(c.name));
  const Scenario& s = loaded.scenario;
  const MeshWorld& world = loaded.world;
  const double clearance = s.clearance_m();
  for (const auto& p : {s.home, s.mission_end}) {
    EXPECT_TRUE(world.inFreeSpace(p)) << p.transpose();
    EXPECT_GE(world.clearance_m(p), clearance) << p.transpose();
  }
  // The exploration route is sweep-free with the full clearance (the loader checks the radius).
  std::vector<Eigen::Vector3d> flight{s.home};
  flight.insert(flight.end(), s.route.begin(), s.route.end());
  flight.push_back(s.mission_end);
  for (std::size_t i = 0; i + 1 < flight.size(); ++i) {
    EXPECT_TRUE(world.sphereSweepFree(flight[i], flight[i + 1], clearance))
        << c.name << " segment " << i << ": " << flight[i].transpose() << " -> "
        << flight[i + 1].transpose() << " (segment clearance "
        << world.segmentClearance_m(flight[i], flight[i + 1]) << " m)";
  }

  const GridPath path = shortestPath(world, s.mission_end, s.home, clearance, c.cell_m);
  ASSERT_TRUE(path.found);
  std::printf(
      "[ world    ] %s: shortest return %.2f m (grid %.2f m, cell %.2f m, %zu points, "
      "straight line %.2f m, %zu cells expanded)\n",
      c.name.c_str(), path.length_m, path.grid_length_m, c.cell_m, path.points.size(),
      (s.home - s.mission_end).norm(), path.expanded_cells);
  for (std::size_t i = 0; i + 1 < path.points.size(); ++i) {
    ASSERT_TRUE(world.sphereSweepFree(path.points[i], path.points[i + 1], clearance)) << i;
  }
  EXPECT_LE(path.length_m, path.grid_length_m + 1e-9);
  EXPECT_GE(path.length_m, (s.home - s.mission_end).norm() - 1e-9);
  EXPECT_GE(path.length_m, c.min_return_m);
  EXPECT_LE(path.length_m, c.max_return_m);
}

// Every committed scenario finds worlds/delta_model.json beside it, and the model has points for
// the planner the scenario flies (delta: auto uses them).
TEST_P(Worlds, TheDeltaModelCoversTheScenariosPlanner) {
  const Scenario s = parseScenario(yamlPath(GetParam().name));
  ASSERT_EQ(s.planner.delta_model_file,
            std::filesystem::path(std::string(ROPE_SOURCE_DIR) + "/worlds/delta_model.json")
                .lexically_normal()
                .string());
  const DeltaModelFile m = readDeltaModel(s.planner.delta_model_file, s.planner.name);
  EXPECT_FALSE(m.model.empty()) << s.planner.name << " (the model has: " << m.planners << ")";
  for (const auto& p : m.model.points) {
    EXPECT_GE(p.delta_m, 0.05) << s.planner.name;
    EXPECT_LE(p.delta_m, 2.05) << s.planner.name;
  }
}

// Ranges: the paper's Sec. V-A for env1-3; the depth worlds grow with their depth.
INSTANTIATE_TEST_SUITE_P(Committed, Worlds,
                         ::testing::Values(WorldCase{"env1", 30.0, 40.0, 0.25},
                                           WorldCase{"env2", 20.0, 30.0, 0.25},
                                           WorldCase{"env3", 40.0, 50.0, 0.25},
                                           WorldCase{"stope-depth-30", 20.0, 30.0, 0.25},
                                           WorldCase{"stope-depth-60", 50.0, 60.0, 0.3},
                                           WorldCase{"stope-depth-120", 110.0, 125.0, 0.4},
                                           WorldCase{"stope-depth-200", 190.0, 205.0, 0.5}),
                         [](const auto& info) {
                           std::string n = info.param.name;
                           for (auto& ch : n) {
                             if (ch == '-') ch = '_';
                           }
                           return n;
                         });

}  // namespace
}  // namespace rope::sim
