// Faults in flight (FaultOptions): lost sweeps in bursts, heavy noise, late sweeps, a blinded
// sector of the lidar, a map update that blocks the path mid-segment, a planner that times out
// mid-return, and home blocked. Each flight must land without contact or stop
// safely (brake, hover, say why); the ground-truth monitor checks every step.
#include "rope/sim/flight/flight.h"

#include "rope/sim/core/cli.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/mesh/mesh.h"
#include "rope/sim/scenario/scenario.h"
#include "rope/sim/testing/room_flight.h"
#include "rope/sim/testing/test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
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

// At the first step of the return, a 0.4 m phantom on the path 2.5 m ahead: room to fly round it.
void phantomOnThePath(FaultOptions& f) {
  f.phantom_at_s = 0.0;
  f.phantom_radius_m = 0.4;
  f.phantom_ahead_m = 2.5;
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

// It stopped where the report says, and stayed there: the flight ends at stopped_at.
void expectStayedWhereItStopped(const FlightReport& r) {
  ASSERT_FALSE(r.trajectory.empty());
  EXPECT_LT((r.trajectory.back().position - r.stopped_at).norm(), 1e-9);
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
  phantomOnThePath(f);
  const FlightReport r = fly(room().scenario, f);
  expectSafe(r);
  EXPECT_EQ(r.phantoms, 1);
  EXPECT_GE(r.replans, 1);              // the update blocked the path the UAV was on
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
  expectStayedWhereItStopped(r);
}

// A map update puts an obstacle within the UAV's radius of it: its position is blocked in the map
// even with the margin dropped. It moves to the nearest point out of the inflation and replans
// from there.
TEST(FlightFaults, MapUpdateOnTheUavItselfIsFlownOutOf) {
  FaultOptions f;
  f.phantom_at_s = 0.0;
  f.phantom_radius_m = 0.35;
  f.phantom_ahead_m = 0.6;  // its surface 0.25 m from the UAV's centre, inside its 0.4 m radius
  const FlightReport r = fly(room().scenario, f);
  expectSafe(r);
  EXPECT_TRUE(r.success) << r.failure;
  EXPECT_EQ(r.phantoms, 1);
  EXPECT_GE(r.start_escapes, 1);
  EXPECT_EQ(r.plan_retries, 0);
}

// A sector of the lidar's window blinded for the whole flight: a quarter of every sweep's columns
// return nothing. The mount's turn still brings every direction into the other columns.
TEST(FlightFaults, BlindedSector) {
  FaultOptions f;
  f.blind_sector_deg = 90.0;
  f.blind_sector_from_deg = 300.0;  // wraps past 360
  const FlightReport r = fly(room().scenario, f);
  expectSafe(r);
  EXPECT_TRUE(r.success) << r.failure;
}

// The planner times out twice mid-return: the replan the phantom causes and the first retry
// from the hover. The UAV brakes, hovers, asks again, and lands.
TEST(FlightFaults, PlannerTimesOutMidReturn) {
  FaultOptions f;
  phantomOnThePath(f);
  f.plan_timeouts = 2;
  const FlightReport r = fly(room().scenario, f);
  expectSafe(r);
  EXPECT_TRUE(r.success) << r.failure;
  EXPECT_GE(r.replans, 1);
  EXPECT_EQ(r.plan_retries, 2);
  ASSERT_GE(r.plans.size(), 4U);  // the first plan, the timed-out replan and retry, the path
  EXPECT_EQ(r.plans[1].result.status, planner::PlannerStatus::kTimeout);
  EXPECT_EQ(r.plans[2].result.status, planner::PlannerStatus::kTimeout);
  EXPECT_EQ(r.plans[3].result.status, planner::PlannerStatus::kExact);
  EXPECT_FALSE(r.stopped);
}

// The planner never answers mid-return: after max_plan_retries the UAV stays where it braked,
// hovering, and the failure names the timeout.
TEST(FlightFaults, PlannerThatNeverAnswersLeavesTheUavHovering) {
  FaultOptions f;
  phantomOnThePath(f);
  f.plan_timeouts = 1000;
  const FlightReport r = fly(room().scenario, f);
  expectSafe(r);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.plan_retries, FlightOptions{}.max_plan_retries);
  EXPECT_EQ(r.exit_code, kExitNoPath);
  EXPECT_NE(r.failure.find("planning deadline"), std::string::npos) << r.failure;
  EXPECT_NE(r.failure.find("after 3 retries"), std::string::npos) << r.failure;
  expectStayedWhereItStopped(r);
}

// Home becomes blocked in the map mid-return: the UAV stops short of it and hovers, and says
// that home is blocked.
TEST(FlightFaults, HomeBlockedMidReturn) {
  FaultOptions f;
  f.home_blocked_at_s = 1.0;
  f.phantom_radius_m = 0.5;
  const FlightReport r = fly(room().scenario, f);
  expectSafe(r);
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.phantoms, 1);
  EXPECT_EQ(r.exit_code, kExitInvalidGoal);
  EXPECT_NE(r.failure.find("home is not free"), std::string::npos) << r.failure;
  EXPECT_GT((r.stopped_at - room().scenario.home).norm(), 0.5 + 0.4);  // outside the phantom
}

// FlightOptions::map_alongside and defer_far_map_updates: inserting each sweep on another thread
// while the flight goes on, and checking the path with only the updates within its reach, fly the
// same flight as inserting each sweep at once and reading every update at every check: same
// trajectory, plans and map. The faults make the map matter mid-flight (late sweeps, a phantom
// written into the map, the replans it causes).
TEST(FlightFaults, MappingAlongsideFliesTheSameFlight) {
  FaultOptions f;
  f.sweep_delay_s = 0.3;
  phantomOnThePath(f);
  struct Flown {
    FlightReport report;
    std::string map;
  };
  const auto flyWith = [&](bool alongside, int threads) {
    Flown out;
    out.report = test::flyRoom(
        room().scenario, room().world, f,
        [&](FlightOptions& o) {
          o.threads = threads;
          o.map_alongside = alongside;
          o.defer_far_map_updates = alongside;
        },
        [&](const Flight& flight) {
          std::ostringstream bt;
          flight.mapper().tree().writeBinaryConst(bt);
          out.map = bt.str();
        });
    return out;
  };
  const Flown at_once = flyWith(false, 1);
  const Flown alongside = flyWith(true, 2);
  expectSafe(alongside.report);
  EXPECT_TRUE(alongside.report.success) << alongside.report.failure;
  EXPECT_GE(alongside.report.replans, 1);
  EXPECT_EQ(alongside.report.sweeps, at_once.report.sweeps);
  EXPECT_EQ(alongside.report.replans, at_once.report.replans);
  EXPECT_EQ(alongside.report.min_clearance_m, at_once.report.min_clearance_m);
  ASSERT_EQ(alongside.report.trajectory.size(), at_once.report.trajectory.size());
  for (std::size_t i = 0; i < at_once.report.trajectory.size(); ++i) {
    ASSERT_EQ(alongside.report.trajectory[i].position, at_once.report.trajectory[i].position) << i;
  }
  ASSERT_EQ(alongside.report.plans.size(), at_once.report.plans.size());
  for (std::size_t i = 0; i < at_once.report.plans.size(); ++i) {
    EXPECT_EQ(alongside.report.plans[i].result.path, at_once.report.plans[i].result.path) << i;
  }
  EXPECT_FALSE(at_once.map.empty());
  EXPECT_TRUE(alongside.map == at_once.map) << "the maps differ";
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
  f = {};
  f.blind_sector_deg = 361.0;
  EXPECT_THROW(f.validate(), InputError);
  f = {};
  f.blind_sector_from_deg = 360.0;
  EXPECT_THROW(f.validate(), InputError);
  f = {};
  f.plan_timeouts = -1;
  EXPECT_THROW(f.validate(), InputError);
  f = {};
  f.home_blocked_at_s = std::nan("");
  EXPECT_THROW(f.validate(), InputError);
  FlightOptions o;
  o.max_plan_retries = -1;
  EXPECT_THROW(o.validate(), InputError);
  o = {};
  o.recheck_margin_fraction = 1.5;
  EXPECT_THROW(o.validate(), InputError);
}

}  // namespace
}  // namespace rope::sim
