// Faults in flight (FaultOptions): lost sweeps in bursts, heavy noise, late sweeps, and a map
// update that blocks the path mid-segment. Each flight must land without contact or stop
// safely (brake, hover, say why); the ground-truth monitor checks every step.
#include "rope/sim/flight.h"

#include "rope/sim/cli.h"
#include "rope/sim/errors.h"
#include "rope/sim/mesh.h"
#include "rope/sim/scenario.h"
#include "room_flight.h"
#include "test_meshes.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

namespace rope::sim {
namespace {

namespace fs = std::filesystem;

// A 12 x 8 x 4 m room with a pillar, and the scenario of tests/fly_cli_test.cc.
const LoadedScenario& room() {
  static const LoadedScenario loaded = [] {
    TriangleMesh m;
    addBox(m, {0, 0, 0}, {12, 8, 4}, true);
    addBox(m, {5, 2, 0.6}, {7, 6, 3.4}, false);
    savePly(m, "faults_room.ply");
    std::ofstream y("faults_room.yaml");
    y << "mesh: faults_room.ply\n"
         "home: [1, 4, 2]\nmission_end: [11, 4, 2]\n"
         "route:\n  - [3, 1, 2]\n  - [9, 1, 2]\n"
      << test::roomFlightSettingsYaml();
    y.close();
    return loadScenarioWithWorld("faults_room.yaml");
  }();
  return loaded;
}

FlightReport fly(const Scenario& scenario, const FaultOptions& faults) {
  return test::flyRoom(scenario, room().world, faults);
}

// Landed home, or stopped safely with a reason; never a contact.
void expectSafe(const FlightReport& r) {
  std::cout << (r.success ? "landed" : "stopped: " + r.failure) << "; replans " << r.replans
            << ", sweeps " << r.sweeps << " (" << r.sweeps_dropped << " lost), wall "
            << r.timing.wall_s << " s (planning " << r.timing.planning_s << " s, planning map "
            << r.timing.planning_map_s << " s)\n";
  EXPECT_EQ(r.collisions, 0) << r.failure;
  EXPECT_GE(r.min_clearance_m, 0.2) << r.failure;
  if (!r.success) {
    EXPECT_TRUE(r.stopped) << r.failure;
    EXPECT_FALSE(r.failure.empty());
    EXPECT_NE(r.failure.find("hovering"), std::string::npos) << r.failure;
  }
}

TEST(FlightFaults, SweepsLostInBursts) {
  FaultOptions f;
  f.sweep_drop_probability = 0.3;
  f.sweep_drop_burst = 3;
  const FlightReport r = fly(room().scenario, f);
  expectSafe(r);
  EXPECT_GT(r.sweeps_dropped, 0U);
  EXPECT_LT(r.sweeps_dropped, r.sweeps);
}

TEST(FlightFaults, HeavyNoiseAndRayDropout) {
  Scenario s = room().scenario;
  s.lidar.noise_sigma_m = 0.05;  // half a voxel
  s.lidar.dropout_probability = 0.3;
  expectSafe(fly(s, {}));
}

TEST(FlightFaults, LateSweeps) {
  FaultOptions f;
  f.sweep_delay_s = 1.5;
  const FlightReport r = fly(room().scenario, f);
  expectSafe(r);
  EXPECT_EQ(r.sweeps_dropped, 0U);
}

TEST(FlightFaults, MapUpdateBlocksThePathMidSegment) {
  FaultOptions f;
  f.phantom_at_s = 0.0;  // the first step of the return
  f.phantom_radius_m = 0.4;
  f.phantom_ahead_m = 2.5;
  const FlightReport r = fly(room().scenario, f);
  expectSafe(r);
  EXPECT_EQ(r.phantoms, 1);
  EXPECT_GE(r.replans, 1);  // the update blocked the path the UAV was on
  EXPECT_TRUE(r.success) << r.failure;  // the room has space around a 0.4 m ball
}

TEST(FlightFaults, MapUpdateThatBlocksEveryWayStopsAndHovers) {
  FaultOptions f;
  f.phantom_at_s = 0.0;
  f.phantom_radius_m = 5.0;  // wider than the room: nothing leads home any more
  f.phantom_ahead_m = 6.0;
  const FlightReport r = fly(room().scenario, f);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.stopped);
  EXPECT_NE(r.exit_code, kExitOk);
  EXPECT_NE(r.failure.find("hovering"), std::string::npos) << r.failure;
  // It stopped where it says, and stayed there.
  ASSERT_FALSE(r.trajectory.empty());
  EXPECT_LT((r.trajectory.back().position - r.stopped_at).norm(), 1e-9);
}

TEST(FlightFaults, OptionsAreChecked) {
  FaultOptions f;
  f.sweep_drop_probability = 1.5;
  EXPECT_THROW(f.validate(), InputError);
  f = {};
  f.sweep_drop_burst = 0;
  EXPECT_THROW(f.validate(), InputError);
  f = {};
  f.sweep_delay_s = -1.0;
  EXPECT_THROW(f.validate(), InputError);
  f = {};
  f.phantom_radius_m = 0.0;
  EXPECT_THROW(f.validate(), InputError);
}

}  // namespace
}  // namespace rope::sim
