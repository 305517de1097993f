// A flight that leaves the mine's free region through an opening ends as `left_region`, a named
// outcome with where and when it began, and is not counted as a contact: the UAV never meets the
// mesh. The world is the U-shaped drift of test_meshes.h, whose tunnel through the rock between
// the arms is open at both ends. Loaded from its file, the scenario flies round the U (the check
// refuses a leg through the tunnel, scenario_check_test); the flight here is given the straight
// leg through it, as a Scenario built in code (or a planner's mistake) could be, so that the
// ground-truth monitor is what stands between it and a silent success.
#include "rope/sim/flight/flight.h"

#include "rope/sim/core/cli.h"
#include "rope/sim/mesh/mesh.h"
#include "rope/sim/scenario/scenario.h"
#include "rope/sim/scenario/scenario_check.h"
#include "rope/sim/testing/room_flight.h"
#include "rope/sim/testing/test_meshes.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace rope::sim {
namespace {

const LoadedScenario& uDrift() {
  static const LoadedScenario loaded = [] {
    savePly(uDriftWithATunnel(), "left_region_u.ply");
    std::ofstream y("left_region_u.yaml");
    y << "mesh: left_region_u.ply\n"
         "home: [1, 2, 2]\nmission_end: [11, 2, 2]\n"
         "route:\n  - [1, 6.5, 2]\n  - [11, 6.5, 2]\n"
      << test::roomFlightSettingsYaml();
    y.close();
    return loadScenarioWithWorld("left_region_u.yaml");
  }();
  return loaded;
}

FlightReport fly(const Scenario& s, const MeshWorld& world) { return test::flyRoom(s, world); }

TEST(FlightLeftRegion, TheScenarioAsWrittenFliesRoundTheU) {
  const FlightReport r = fly(uDrift().scenario, uDrift().world);
  EXPECT_TRUE(r.success) << r.failure;
  EXPECT_EQ(r.collisions, 0);
  EXPECT_EQ(r.left_region, 0);
  EXPECT_FALSE(r.left_region_at.has_value());
}

TEST(FlightLeftRegion, ALegThroughAnOpeningEndsAsLeftRegionNotContact) {
  const LoadedScenario& u = uDrift();
  Scenario s = u.scenario;
  s.route.clear();  // home -> mission_end through the tunnel
  ASSERT_FALSE(checkScenario(s, u.world).ok());
  const FlightReport r = fly(s, u.world);

  EXPECT_EQ(r.collisions, 0) << r.failure;
  EXPECT_GE(r.min_clearance_m, 0.9);  // the tunnel is 5 x 4 m: 1 m from its walls at the axis
  ASSERT_GE(r.left_region, 1) << "success " << r.success << ", failure: " << r.failure;
  ASSERT_TRUE(r.left_region_at.has_value());
  EXPECT_GT(r.left_region_at->x(), 1.8);  // at the tunnel's first mouth, on the way out
  EXPECT_LT(r.left_region_at->x(), 2.4);
  EXPECT_NEAR(r.left_region_at->y(), 2.0, 1e-6);
  EXPECT_GT(r.left_region_time_s, 0.0);
  EXPECT_LE(r.left_region_time_s, r.explore_time_s);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.exit_code, kExitFailure);
  EXPECT_NE(r.failure.find("left the mine's free region"), std::string::npos) << r.failure;
  // The monitor counted what is really out of the free space, and all of it clear of the mesh.
  int outside = 0;
  for (const auto& sample : r.trajectory) {
    if (u.world.inFreeSpace(sample.position)) continue;
    ++outside;
    EXPECT_GE(u.world.clearance_m(sample.position), 0.9) << sample.position.transpose();
  }
  EXPECT_GT(outside, 0);
}

}  // namespace
}  // namespace rope::sim
