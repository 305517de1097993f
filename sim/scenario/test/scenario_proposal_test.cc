#include "rope/sim/scenario/scenario_proposal.h"

#include "rope/sim/core/errors.h"
#include "rope/sim/scenario/scenario.h"
#include "rope/sim/scenario/scenario_check.h"
#include "rope/sim/testing/test_meshes.h"

#include <gtest/gtest.h>

#include <string>

namespace rope::sim {
namespace {

// A closed tunnel 20 m long, 3 m wide and 3 m tall: its two ends are the farthest pair.
TEST(ScenarioProposal, LongBoxEndsAreFarthestApart) {
  TriangleMesh m;
  addBox(m, {0, 0, 0}, {20, 3, 3}, true);
  const MeshWorld world(m);
  ProposalOptions o;
  o.clearance_m = 0.6;
  o.extra_clearance_m = 0.3;
  o.cell_m = 0.25;
  const MissionProposal p = proposeMission(world, o);
  EXPECT_EQ(p.components, 1U);  // the grid spans the mesh bounds: no outside cell
  EXPECT_DOUBLE_EQ(p.free_fraction, 1.0);
  // The usable cells span x in [0.9, 19.1]: the ends are about 18 m apart.
  EXPECT_GT((p.home - p.mission_end).norm(), 17.5);
  EXPECT_GE(world.clearance_m(p.home), 0.9 - 1e-9);
  EXPECT_GE(world.clearance_m(p.mission_end), 0.9 - 1e-9);
  EXPECT_GE(p.home.z(), p.mission_end.z());
  // A straight tunnel needs no waypoint.
  EXPECT_TRUE(p.route.empty());
  EXPECT_NEAR(p.route_length_m, (p.home - p.mission_end).norm(), 1e-9);
}

TEST(ScenarioProposal, ProposalOnACommittedWorldPassesTheCheck) {
  const MeshWorld world = MeshWorld::load(std::string(ROPE_SOURCE_DIR) + "/meshes/env2.ply");
  Scenario s = parseScenario(std::string(ROPE_SOURCE_DIR) + "/worlds/env2.yaml");
  ProposalOptions o;
  o.clearance_m = 0.6;
  o.map_resolution_m = s.map.resolution_m;
  const MissionProposal p = proposeMission(world, o);
  EXPECT_GT(p.free_fraction, 0.9);
  EXPECT_GT((p.home - p.mission_end).norm(), 15.0);  // env2 is a 30 m stope
  s.home = p.home;
  s.mission_end = p.mission_end;
  s.route = p.route;
  const ScenarioCheck c = checkScenario(s, world);
  EXPECT_TRUE(c.ok()) << c.problems.front().field << ": " << c.problems.front().problem;
  for (const auto& g : c.segments) EXPECT_GE(g.clearance_m, 0.6 + 0.15 - 1e-9);
  // Deterministic.
  const MissionProposal q = proposeMission(world, o);
  EXPECT_EQ(q.home, p.home);
  EXPECT_EQ(q.mission_end, p.mission_end);
  EXPECT_EQ(q.route, p.route);
}

TEST(ScenarioProposal, InsideOutMeshGivesTheSameMission) {
  // Free space is |winding number| > 1/2, so triangles facing the rock bound the same cavity.
  TriangleMesh in, out;
  addBox(in, {0, 0, 0}, {20, 3, 3}, true);
  addBox(out, {0, 0, 0}, {20, 3, 3}, false);
  ProposalOptions o;
  o.cell_m = 0.25;
  const MissionProposal a = proposeMission(MeshWorld(in), o);
  const MissionProposal b = proposeMission(MeshWorld(out), o);
  EXPECT_EQ(a.home, b.home);
  EXPECT_EQ(a.mission_end, b.mission_end);
  EXPECT_DOUBLE_EQ(b.free_fraction, 1.0);
}

TEST(ScenarioProposal, NoFreeRegionIsRefusedWithAHint) {
  // No region of the grid lies in free space (an `inside` test that says so everywhere).
  TriangleMesh m;
  addBox(m, {0, 0, 0}, {20, 3, 3}, true);
  const MeshWorld world(m);
  ProposalOptions o;
  o.cell_m = 0.25;
  try {
    (void)proposeMission(world, o, [](const Eigen::Vector3d&) { return false; });
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rope_mesh inspect"), std::string::npos) << e.what();
  }
}

TEST(ScenarioProposal, TooNarrowAndBadOptions) {
  TriangleMesh m;
  addBox(m, {0, 0, 0}, {20, 1, 1}, true);  // 1 m wide: no centre keeps 0.9 m
  const MeshWorld world(m);
  ProposalOptions o;
  o.cell_m = 0.1;
  EXPECT_THROW((void)proposeMission(world, o), InputError);
  o.cell_m = 0.0;
  EXPECT_THROW((void)proposeMission(world, o), InputError);
  o.cell_m = 0.5;
  o.extra_clearance_m = -1.0;
  EXPECT_THROW((void)proposeMission(world, o), InputError);
}

TEST(ScenarioProposal, LargeBoundsAreCoarsenedWithAWarning) {
  TriangleMesh m;
  addBox(m, {0, 0, 0}, {200, 5, 5}, true);
  const MeshWorld world(m);
  ProposalOptions o;
  o.cell_m = 0.1;
  o.max_cells = 200'000;
  const MissionProposal p = proposeMission(world, o);
  EXPECT_GT(p.cell_m, 0.1);
  ASSERT_FALSE(p.warnings.empty());
  EXPECT_NE(p.warnings.front().find("coarsened"), std::string::npos);
  EXPECT_GT((p.home - p.mission_end).norm(), 195.0);
}

}  // namespace
}  // namespace rope::sim
