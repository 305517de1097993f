// The experiment library's run records: the CSV reads back exactly what was written (doubles
// included), refuses names that would not, and a damaged file is an InputError naming the file,
// the line and the column. A world whose map is missing names the map.
#include "rope/sim/core/errors.h"
#include "rope/records/experiment.h"

#include "rope/planner/rrt_rope.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

namespace rope::sim {
namespace {

using rope::planner::PlannerStatus;

RunRecord sample(std::uint64_t seed) {
  RunRecord r;
  r.experiment = "fig7";
  r.world = "env2";
  r.method = "partial-shortcut";
  r.param = "iterations";
  r.value = 0.1 + 0.2;  // not exactly 0.3: the text must round-trip it
  r.seed = seed;
  r.status = seed % 2 ? PlannerStatus::kExact : PlannerStatus::kUncertified;
  r.stats.cost_m = 27.301234567890123;
  r.stats.cost_found_m = 31.0 / 3.0;
  r.stats.find_s = 1e-7;
  r.stats.shorten_s = 0.0123;
  r.total_s = r.stats.find_s + r.stats.shorten_s;
  r.stats.iterations = 18446744073709551615ull;
  r.stats.nodes_a = 12;
  r.stats.nodes_b_found = 7;
  r.stats.waypoints = 46;
  r.stats.stopped_shortening = true;
  return r;
}

TEST(Experiment, RunsCsvReadsBackWhatWasWritten) {
  std::vector<RunRecord> runs{sample(1), sample(2)};
  runs[1].param = "";
  runs[1].value = -0.0;
  std::stringstream s;
  writeRunsCsv(s, runs);
  const auto back = readRunsCsv(s, "runs.csv");
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& a = runs[i];
    const auto& b = back[i];
    EXPECT_EQ(a.experiment, b.experiment);
    EXPECT_EQ(a.world, b.world);
    EXPECT_EQ(a.method, b.method);
    EXPECT_EQ(a.param, b.param);
    EXPECT_EQ(a.value, b.value);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.stats.cost_m, b.stats.cost_m);
    EXPECT_EQ(a.stats.cost_found_m, b.stats.cost_found_m);
    EXPECT_EQ(a.stats.find_s, b.stats.find_s);
    EXPECT_EQ(a.stats.shorten_s, b.stats.shorten_s);
    EXPECT_EQ(a.total_s, b.total_s);
    EXPECT_EQ(a.stats.iterations, b.stats.iterations);
    EXPECT_EQ(a.stats.nodes_a, b.stats.nodes_a);
    EXPECT_EQ(a.stats.nodes_b_found, b.stats.nodes_b_found);
    EXPECT_EQ(a.stats.waypoints, b.stats.waypoints);
    EXPECT_EQ(a.stats.stopped_shortening, b.stats.stopped_shortening);
  }
  // Written again, the same bytes.
  std::stringstream again;
  writeRunsCsv(again, back);
  EXPECT_EQ(again.str(), s.str());
}

TEST(Experiment, NamesThatWouldNotReadBackAreRefused) {
  for (const char* bad : {"a,b", "say \"x\"", "two\nlines"}) {
    RunRecord r = sample(1);
    r.method = bad;
    std::stringstream s;
    EXPECT_THROW(writeRunsCsv(s, {r}), std::invalid_argument) << bad;
  }
}

TEST(Experiment, DamagedCsvNamesTheFileLineAndColumn) {
  std::stringstream good;
  writeRunsCsv(good, {sample(1)});
  const std::string text = good.str();
  const std::string header = text.substr(0, text.find('\n') + 1);
  const auto message = [](const std::string& csv) {
    std::stringstream s(csv);
    try {
      (void)readRunsCsv(s, "shard/runs.csv");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("").find("empty file"), std::string::npos);
  EXPECT_NE(message("world,method\n").find("header"), std::string::npos);
  EXPECT_NE(message(header + "fig6,env2\n").find("line 2"), std::string::npos);
  std::string bad_seed = text;
  bad_seed.replace(bad_seed.find(",1,exact,"), 9, ",-1,exact,");
  const std::string m = message(bad_seed);
  EXPECT_NE(m.find("shard/runs.csv"), std::string::npos) << m;
  EXPECT_NE(m.find("column seed"), std::string::npos) << m;
  std::string bad_status = text;
  bad_status.replace(bad_status.find(",exact,"), 7, ",great,");
  EXPECT_NE(message(bad_status).find("column status"), std::string::npos);
  std::string bad_cost = text;
  bad_cost.replace(bad_cost.find(",27.3"), 5, ",2x.3");
  EXPECT_NE(message(bad_cost).find("column cost_m"), std::string::npos);
}

TEST(Experiment, StatusNamesRoundTrip) {
  for (const auto s : {PlannerStatus::kExact, PlannerStatus::kTimeout, PlannerStatus::kInvalidStart,
                       PlannerStatus::kInvalidGoal, PlannerStatus::kUncertified}) {
    EXPECT_EQ(plannerStatusFromString(rope::planner::toString(s)), s);
  }
  EXPECT_THROW((void)plannerStatusFromString("done"), std::invalid_argument);
}

TEST(Experiment, AWorldWithoutItsMapNamesTheMap) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::current_path() / "experiment_test_world";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::stringstream log;
  try {
    (void)loadBenchWorld("nowhere", dir, dir / "maps", "", log);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere.yaml"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)fileFnv1a64(dir / "absent.bt"), InputError);
}

// The rope's witnesses (ShortenOptions::witnesses, blocked radii of the planning map) only
// prove blocked what is blocked: on the committed env2 map RRT-Rope returns the same path with
// and without them, for every seed, with fewer point checks.
TEST(Experiment, WitnessesChangeNoPath) {
  std::ostringstream log;
  const std::filesystem::path worlds = std::filesystem::path(ROPE_SOURCE_DIR) / "worlds";
  const BenchWorld w = loadBenchWorld("env2", worlds, worlds / "maps", "", log);
  std::uint64_t checks_on = 0, checks_off = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    rope::planner::RrtRopeOptions on;
    on.delta_m = 0.6;
    on.seed = seed;
    rope::planner::RrtRopeOptions off = on;
    off.shortening.witnesses = 0;
    const auto limit = rope::planner::TerminationCondition::afterIterations(1000000);
    const auto a = rope::planner::RrtRope(on).solve(w.checker(), w.start, w.goal, limit);
    const auto b = rope::planner::RrtRope(off).solve(w.checker(), w.start, w.goal, limit);
    ASSERT_EQ(a.status, rope::planner::PlannerStatus::kExact) << seed;
    ASSERT_EQ(a.path, b.path) << "seed " << seed;
    checks_on += a.stats.point_checks;
    checks_off += b.stats.point_checks;
  }
  EXPECT_LT(checks_on, checks_off);
}

}  // namespace
}  // namespace rope::sim
