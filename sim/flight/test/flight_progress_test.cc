// A flight's progress: one fraction of the whole mission per run (simulated time over the
// mission's planned time), which never goes back, not even when a replan makes the way home
// longer; and the progress line (Progress), which only moves forward and says how long is left.
#include "rope/sim/flight/flight.h"

#include "rope/sim/core/cli.h"
#include "rope/sim/mesh/mesh.h"
#include "rope/sim/scenario/scenario.h"
#include "rope/sim/testing/room_flight.h"
#include "rope/sim/testing/test_meshes.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace rope::sim {
namespace {

namespace fs = std::filesystem;

// The room of flight_faults_test.cc (12 x 8 x 4 m with a pillar), written to a folder of its own.
const LoadedScenario& room() {
  static const LoadedScenario loaded = [] {
    const fs::path dir =
        fs::temp_directory_path() / ("rope_flight_progress_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    TriangleMesh m;
    addBox(m, {0, 0, 0}, {12, 8, 4}, true);
    addBox(m, {5, 2, 0.6}, {7, 6, 3.4}, false);
    savePly(m, (dir / "room.ply").string());
    std::ofstream y(dir / "room.yaml");
    y << "mesh: room.ply\n"
         "home: [1, 4, 2]\nmission_end: [11, 4, 2]\n"
         "route:\n  - [3, 1, 2]\n  - [9, 1, 2]\n"
      << test::roomFlightSettingsYaml();
    y.close();
    LoadedScenario l = loadScenarioWithWorld((dir / "room.yaml").string());
    fs::remove_all(dir);
    return l;
  }();
  return loaded;
}

struct Observed {
  FlightReport report;
  std::vector<FlightProgress> reports;  // what the flight told its callback
  std::vector<ProgressReport> lines;    // what a Progress fed with it reported
};

// Flies the room with RRT-Rope on one thread, feeding the mission fraction to a Progress whose
// sink records every line, as rope_fly does with its own.
Observed flyObserved(const FaultOptions& faults) {
  Observed out;
  Progress progress("flight", 1.0, [&](const ProgressReport& r) { out.lines.push_back(r); });
  out.report =
      test::flyRoom(room().scenario, room().world, faults, {}, {}, [&](const FlightProgress& p) {
        out.reports.push_back(p);
        progress.update(p.mission_fraction, p.phase);
      });
  return out;
}

// The checks every flight's reports pass: the fraction never decreases, stays in [0, 1] and ends
// at 1 with "done"; what remains is never negative; the line does the same.
void expectForwardOnly(const Observed& o) {
  ASSERT_GT(o.reports.size(), 100U);
  double last = 0.0;
  for (std::size_t k = 0; k < o.reports.size(); ++k) {
    const FlightProgress& p = o.reports[k];
    ASSERT_GE(p.mission_fraction, last)
        << "report " << k << " (" << p.phase << ", t = " << p.sim_time_s << " s) went back";
    ASSERT_LE(p.mission_fraction, 1.0);
    ASSERT_GE(p.remaining_s, 0.0);
    last = p.mission_fraction;
  }
  EXPECT_EQ(o.reports.back().phase, "done");
  EXPECT_DOUBLE_EQ(o.reports.back().mission_fraction, 1.0);
  EXPECT_DOUBLE_EQ(o.reports.back().remaining_s, 0.0);
  // Halfway through the flight's simulated time the fraction is well inside (0, 1): it follows
  // the time, not one phase at a time.
  const double end_s = o.reports.back().sim_time_s;
  const auto mid = std::find_if(o.reports.begin(), o.reports.end(), [&](const FlightProgress& p) {
    return p.sim_time_s >= 0.5 * end_s;
  });
  ASSERT_NE(mid, o.reports.end());
  EXPECT_GT(mid->mission_fraction, 0.25);
  EXPECT_LT(mid->mission_fraction, 0.75);

  ASSERT_EQ(o.lines.size(), o.reports.size());
  for (std::size_t k = 1; k < o.lines.size(); ++k) {
    ASSERT_GE(o.lines[k].fraction, o.lines[k - 1].fraction) << o.lines[k].line;
  }
  EXPECT_DOUBLE_EQ(o.lines.back().fraction, 1.0);
  EXPECT_DOUBLE_EQ(o.lines.back().left_s, 0.0);
}

TEST(FlightProgress, FractionOfTheMissionNeverDecreases) {
  const Observed o = flyObserved({});
  EXPECT_TRUE(o.report.success) << o.report.failure;
  expectForwardOnly(o);
  // The phases' own fractions start again from 0 (explore, then return): the mission's does not.
  bool phase_went_back = false;
  for (std::size_t k = 1; k < o.reports.size(); ++k) {
    phase_went_back = phase_went_back || o.reports[k].fraction < o.reports[k - 1].fraction;
  }
  EXPECT_TRUE(phase_went_back);
}

// A map update blocks the path home mid-flight: the replanned way is longer than what was left,
// so the estimate of what remains grows, and the fraction still does not go back.
TEST(FlightProgress, AReplanThatLengthensTheWayHomeDoesNotTurnItBack) {
  FaultOptions f;
  f.phantom_at_s = 0.0;  // the first step of the return
  f.phantom_radius_m = 0.4;
  f.phantom_ahead_m = 2.5;
  const Observed o = flyObserved(f);
  EXPECT_TRUE(o.report.success) << o.report.failure;
  EXPECT_GE(o.report.replans, 1);
  expectForwardOnly(o);
  // The planned mission time (t + remaining) grew at some report of the return.
  bool grew = false;
  for (std::size_t k = 1; k < o.reports.size(); ++k) {
    const FlightProgress& a = o.reports[k - 1];
    const FlightProgress& b = o.reports[k];
    if (a.phase == "return" && b.phase == "return" &&
        b.sim_time_s + b.remaining_s > a.sim_time_s + a.remaining_s + 0.05) {
      grew = true;
    }
  }
  EXPECT_TRUE(grew);
}

TEST(Progress, OnlyMovesForwardAndEstimatesTheTimeLeft) {
  std::vector<ProgressReport> seen;
  Progress p("job", 10.0, [&](const ProgressReport& r) { seen.push_back(r); });
  p.update(0.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // the line shows the estimate
  p.update(5.0, "half");
  p.update(3.0, "an estimate revised down");
  p.update(8.0);
  p.update(10.0);
  ASSERT_EQ(seen.size(), 5U);
  EXPECT_DOUBLE_EQ(seen[0].fraction, 0.0);
  EXPECT_LT(seen[0].left_s, 0.0);  // nothing to estimate from yet
  EXPECT_EQ(seen[0].line.find("left"), std::string::npos) << seen[0].line;
  EXPECT_DOUBLE_EQ(seen[1].fraction, 0.5);
  EXPECT_DOUBLE_EQ(seen[2].fraction, 0.5);  // held, not turned back
  EXPECT_NE(seen[2].line.find(" 50.0%"), std::string::npos) << seen[2].line;
  EXPECT_NE(seen[2].line.find("left) an estimate revised down"), std::string::npos) << seen[2].line;
  // At half way the time left is the time so far.
  EXPECT_NEAR(seen[1].left_s, seen[1].elapsed_s, 1e-9);
  EXPECT_DOUBLE_EQ(seen[3].fraction, 0.8);
  EXPECT_NEAR(seen[3].left_s, seen[3].elapsed_s * 0.25, 1e-9);
  EXPECT_DOUBLE_EQ(seen[4].fraction, 1.0);
  EXPECT_DOUBLE_EQ(seen[4].left_s, 0.0);
  EXPECT_DOUBLE_EQ(p.fraction(), 1.0);
}

TEST(Progress, DurationText) {
  EXPECT_EQ(durationText(0.2), "0 s");
  EXPECT_EQ(durationText(42.4), "42 s");
  EXPECT_EQ(durationText(17 * 60.0), "17 min");
  EXPECT_EQ(durationText(3 * 3600.0 + 5 * 60.0), "3 h 05 min");
  EXPECT_EQ(durationText(-3.0), "0 s");
}

}  // namespace
}  // namespace rope::sim
