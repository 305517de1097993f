#include "rope/sim/scenario/scenario_check.h"

#include "rope/sim/core/errors.h"
#include "rope/sim/scenario/scenario.h"
#include "rope/sim/testing/test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

namespace rope::sim {
namespace {

const std::string kWorld = std::string(ROPE_SOURCE_DIR) + "/worlds/env2.yaml";

const MeshWorld& env2() {
  static const MeshWorld world = MeshWorld::load(std::string(ROPE_SOURCE_DIR) + "/meshes/env2.ply");
  return world;
}

TEST(ScenarioCheck, CommittedWorldPassesWithEveryPointAndLeg) {
  const Scenario s = parseScenario(kWorld);
  const ScenarioCheck c = checkScenario(s, env2());
  EXPECT_TRUE(c.ok()) << (c.problems.empty() ? "" : c.problems.front().problem);
  EXPECT_DOUBLE_EQ(c.required_clearance_m, 0.6);
  // home and mission_end keep the map's voxels more: sqrt(3) + 0.05 of 0.2 m.
  EXPECT_NEAR(c.required_point_clearance_m, 0.6 + (std::sqrt(3.0) + 0.05) * 0.2, 1e-12);
  ASSERT_EQ(c.points.size(), s.route.size() + 2);
  EXPECT_EQ(c.points.front().field, "home");
  EXPECT_EQ(c.points.back().field, "mission_end");
  ASSERT_EQ(c.segments.size(), c.points.size() - 1);
  for (const auto& p : c.points) {
    EXPECT_TRUE(p.in_bounds && p.in_free_space) << p.field;
    EXPECT_GE(p.clearance_m, 0.6) << p.field;
    EXPECT_NEAR(p.clearance_m,
                std::min(env2().clearance_m(p.point), 4.0 * c.required_point_clearance_m), 1e-9)
        << p.field;
  }
  for (const auto& g : c.segments) {
    EXPECT_TRUE(g.free) << g.from << " -> " << g.to;
    EXPECT_GE(g.clearance_m, 0.6) << g.from << " -> " << g.to;
  }
}

TEST(ScenarioCheck, ListsEveryProblemAtOnce) {
  Scenario s = parseScenario(kWorld);
  s.home = {100, 0, 0};      // outside the bounds (and too close: the distance is capped)
  s.route[1] = {0, 0, -50};  // outside, below the stope
  s.mission_end = {0.5, -0.5, 3.5};
  const ScenarioCheck c = checkScenario(s, env2());
  ASSERT_FALSE(c.ok());
  int home = 0;
  int route1 = 0;
  int legs = 0;
  for (const auto& p : c.problems) {
    home += p.field == "home";
    route1 += p.field == "route[1]";
    legs += p.problem.find("segment") != std::string::npos;
  }
  EXPECT_GE(home, 1);
  EXPECT_GE(route1, 1);
  EXPECT_GE(legs, 2);  // at least the legs into and out of route[1]
  const InputError e = scenarioProblemsError("x.yaml", c.problems);
  EXPECT_EQ(e.field(), c.problems.front().field);
  const std::string what = e.what();
  EXPECT_NE(what.find("more:"), std::string::npos) << what;
  EXPECT_NE(what.find("route[1]"), std::string::npos) << what;
}

TEST(ScenarioCheck, LegsNeedRadiusPlusMarginNotRadiusAlone) {
  // A room with a pillar: the leg passes the pillar 0.5 m away, between the radius (0.4 m) and
  // radius + margin (0.6 m); both of its ends keep 2 m.
  TriangleMesh m;
  addBox(m, {0, 0, 0}, {10, 6, 4}, true);
  addBox(m, {4.5, 2.5, 0.5}, {5.5, 3.5, 3.5}, false);
  const MeshWorld room(m);
  Scenario s = parseScenario(kWorld);
  s.home = {2, 2, 2};
  s.route.clear();
  s.mission_end = {8, 2, 2};
  const ScenarioCheck c = checkScenario(s, room);
  ASSERT_EQ(c.segments.size(), 1U);
  EXPECT_NEAR(c.segments[0].clearance_m, 0.5, 1e-6);
  EXPECT_FALSE(c.segments[0].free);
  ASSERT_EQ(c.problems.size(), 1U);
  EXPECT_EQ(c.problems.front().field, "mission_end");
  EXPECT_NE(c.problems.front().problem.find("uav.safety_margin_m"), std::string::npos);
  // With the margin dropped the same leg passes.
  s.uav.safety_margin_m = 0.05;
  EXPECT_TRUE(checkScenario(s, room).ok());
}

TEST(ScenarioCheck, ALegThroughAnOpeningIsReportedWhereItLeaves) {
  // home -> mission_end straight through the tunnel between the U's arms: 1 m from the mesh all
  // the way (no triangle in the way), but the tunnel is rock. Round the U it is fine.
  const MeshWorld u(uDriftWithATunnel());
  Scenario s = parseScenario(kWorld);
  s.home = {1, 2, 2};
  s.route.clear();
  s.mission_end = {11, 2, 2};
  const ScenarioCheck direct = checkScenario(s, u);
  ASSERT_EQ(direct.segments.size(), 1U);
  EXPECT_NEAR(direct.segments[0].clearance_m, 1.0, 1e-6);
  EXPECT_FALSE(direct.segments[0].free);
  ASSERT_EQ(direct.problems.size(), 1U);
  const ScenarioProblem& p = direct.problems.front();
  EXPECT_EQ(p.field, "mission_end");
  EXPECT_NE(p.problem.find("leaves the free space at [2."), std::string::npos) << p.problem;
  EXPECT_NE(p.problem.find("opening"), std::string::npos) << p.problem;
  s.route = {{1, 6.5, 2}, {11, 6.5, 2}};
  const ScenarioCheck around = checkScenario(s, u);
  EXPECT_TRUE(around.ok()) << around.problems.front().problem;
}

}  // namespace
}  // namespace rope::sim
