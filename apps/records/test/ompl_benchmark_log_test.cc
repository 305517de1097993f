// The OMPL benchmark log writer: the exact text of a small log (the layout
// ompl_benchmark_statistics.py reads, line by line), and every name or value it must refuse.
// That OMPL's own script parses the binary's logs is tests/ompl_log_cli_test.cc.
#include "rope/records/ompl_benchmark_log.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace {

using rope::planner::PlannerStatus;
using rope::sim::OmplBenchmarkLog;
using rope::sim::OmplLogPlanner;

OmplBenchmarkLog smallLog() {
  OmplBenchmarkLog log;
  log.version = "abc123";
  log.experiment = "exp_room";
  log.properties = {{"rope_world", "TEXT", "room"}};
  log.host = "h1";
  log.date = "2026-12-15T14:00:00Z";
  log.setup = "line one\nline two";
  log.cpu_info = "CPU X (2 logical CPUs)\n";
  log.seed = 1;
  log.time_limit_s = 5.0;
  log.memory_limit_mb = 0.0;
  log.runs_per_planner = 2;
  log.total_time_s = 0.25;
  OmplLogPlanner p;
  p.name = "rrt-rope d=0.6";
  p.common = {{"delta_m", "0.6"}};
  p.run_properties = {"time REAL", "solved BOOLEAN", "status ENUM"};
  p.runs = {{"0.001", "1", "6"}, {"", "0", "4"}};
  p.progress_properties = {"time REAL", "best cost REAL"};
  p.progress = {{{"0.5", "7"}, {"1", "6.5"}}, {}};
  log.planners.push_back(p);
  return log;
}

std::string write(const OmplBenchmarkLog& log) {
  std::ostringstream out;
  rope::sim::writeOmplBenchmarkLog(out, log);
  return out.str();
}

TEST(OmplBenchmarkLog, WritesOmplsLayout) {
  EXPECT_EQ(write(smallLog()),
            "rope version abc123\n"
            "Experiment exp_room\n"
            "1 experiment properties\n"
            "rope_world TEXT = room\n"
            "Running on h1\n"
            "Starting at 2026-12-15T14:00:00Z\n"
            "<<<|\nline one\nline two\n|>>>\n"
            "<<<|\nCPU X (2 logical CPUs)\n|>>>\n"
            "1 is the random seed\n"
            "5 seconds per run\n"
            "0 MB per run\n"
            "2 runs per planner\n"
            "0.25 seconds spent to collect the data\n"
            "1 enum type\n"
            "status|Unknown status|Invalid start|Invalid goal|Unrecognized goal type|Timeout|"
            "Approximate solution|Exact solution|Crash|Unknown status\n"
            "1 planners\n"
            "rrt-rope d=0.6\n"
            "1 common properties\n"
            "delta_m = 0.6\n"
            "3 properties for each run\n"
            "time REAL\nsolved BOOLEAN\nstatus ENUM\n"
            "2 runs\n"
            "0.001; 1; 6; \n"
            "; 0; 4; \n"
            "2 progress properties for each run\n"
            "time REAL\nbest cost REAL\n"
            "2 runs\n"
            "0.5,7,;1,6.5,;\n"
            "\n"
            ".\n");
}

TEST(OmplBenchmarkLog, NoProgressEndsWithTheDot) {
  auto log = smallLog();
  log.planners[0].progress_properties.clear();
  log.planners[0].progress.clear();
  const std::string text = write(log);
  EXPECT_NE(text.find("; 0; 4; \n.\n"), std::string::npos) << text;
}

TEST(OmplBenchmarkLog, StatusIndicesAreOmpls) {
  EXPECT_EQ(rope::sim::omplStatusIndex(PlannerStatus::kExact), 6);
  EXPECT_EQ(rope::sim::omplStatusIndex(PlannerStatus::kTimeout), 4);
  EXPECT_EQ(rope::sim::omplStatusIndex(PlannerStatus::kInvalidStart), 1);
  EXPECT_EQ(rope::sim::omplStatusIndex(PlannerStatus::kInvalidGoal), 2);
  EXPECT_EQ(rope::sim::omplStatusIndex(PlannerStatus::kUncertified), 8);
}

TEST(OmplBenchmarkLog, RealsRoundTripAndNonFiniteIsMissing) {
  EXPECT_EQ(rope::sim::omplReal(0.1), "0.1");
  EXPECT_EQ(std::stod(rope::sim::omplReal(1.0 / 3.0)), 1.0 / 3.0);
  EXPECT_EQ(rope::sim::omplReal(std::numeric_limits<double>::infinity()), "");
  EXPECT_EQ(rope::sim::omplReal(-std::numeric_limits<double>::infinity()), "");
  EXPECT_EQ(rope::sim::omplReal(std::nan("")), "");
}

// Each case names the field in its message.
void expectRefused(const OmplBenchmarkLog& log, const std::string& field) {
  try {
    (void)write(log);
    ADD_FAILURE() << "accepted a log with a bad " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(OmplBenchmarkLog, RefusesWhatTheParserWouldMisread) {
  auto log = smallLog();
  log.experiment = "two words";  // the parser keeps the last token only
  expectRefused(log, "experiment");
  log = smallLog();
  log.host = "";
  expectRefused(log, "host");
  log = smallLog();
  log.version = "1 2";
  expectRefused(log, "version");
  log = smallLog();
  log.properties[0].name = "commit-hash";  // not an SQL column name
  expectRefused(log, "experiment property");
  log = smallLog();
  log.properties[0].value = "a = b";
  expectRefused(log, "experiment property");
  log = smallLog();
  log.properties[0].type = "STRING";
  expectRefused(log, "experiment property");
  log = smallLog();
  log.setup = "ok\n|>>> early end\n";
  expectRefused(log, "setup");
  log = smallLog();
  log.planners[0].name = "a\nb";
  expectRefused(log, "planner");
  log = smallLog();
  log.planners[0].run_properties[0] = "time";  // no type
  expectRefused(log, "run property");
  log = smallLog();
  log.planners[0].run_properties[0] = "time-s REAL";
  expectRefused(log, "run property");
  log = smallLog();
  log.planners[0].runs[0][0] = "1; 2";
  expectRefused(log, "time REAL");
  log = smallLog();
  log.planners[0].runs[1].pop_back();
  expectRefused(log, "run");
  log = smallLog();
  log.planners[0].progress.pop_back();
  expectRefused(log, "progress");
  log = smallLog();
  log.planners[0].progress[0][0][1] = "7,5";
  expectRefused(log, "progress value");
  log = smallLog();
  log.total_time_s = std::numeric_limits<double>::infinity();
  expectRefused(log, "limits");
}

}  // namespace
