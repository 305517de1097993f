// A flight that leaves the mine's free region through an opening ends as `left_region`, a named
// outcome with where and when it began, and is not counted as a contact: the UAV never meets the
// mesh. The world is the U-shaped drift of test_meshes.h, whose tunnel through the rock between
// the arms is open at both ends. Loaded from its file, the scenario flies round the U (the check
// refuses a leg through the tunnel, scenario_check_test); the flight here is given the straight
// leg through it, as a Scenario built in code (or a planner's mistake) could be, so that the
// ground-truth monitor is what stands between it and a silent success.
#include "rope/sim/flight.h"

#include "rope/planner/rrt_rope.h"
#include "rope/sim/cli.h"
#include "rope/sim/mesh.h"
#include "rope/sim/scenario.h"
#include "rope/sim/scenario_check.h"
#include "test_meshes.h"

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
         "lidar:\n  preset: vlp-16\n  mount_tilt_deg: 90\n  mount_spin_rate_hz: 1.0\n"
         "  noise_sigma_m: 0.0\n  dropout_probability: 0.0\n"
         "uav:\n  radius_m: 0.2\n  safety_margin_m: 0.15\n  speed_mps: 2.0\n"
         "  max_speed_mps: 2.0\n  max_accel_mps2: 2.0\n"
         "map:\n  resolution_m: 0.1\n  unknown_is_blocked: true\n  max_clear_range_m: 15\n"
         "planner:\n  delta_m: 0.3\n  seed: 3\n  time_limit_s: 5\n";
    y.close();
    return loadScenarioWithWorld("left_region_u.yaml");
  }();
  return loaded;
}

FlightReport fly(const Scenario& s, const MeshWorld& world) {
  planner::RrtRopeOptions o;
  o.delta_m = s.planner.delta_m;
  o.seed = s.planner.seed;
  planner::RrtRope rope(o);
  FlightOptions options;
  options.seed = 5;
  options.threads = 1;
  Flight flight(s, world, rope, options);
  return flight.run();
}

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
