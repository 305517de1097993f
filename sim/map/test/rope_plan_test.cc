// rope_plan end to end on a small OctoMap: outputs, exit codes, determinism.
#include "rope/sim/core/cli.h"
#include "rope/sim/testing/run_and_read.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace {

using rope::sim::test::slurp;

namespace fs = std::filesystem;

// A 10 x 6 x 4 m room at 0.2 m, with a wall at x in [4.8, 5.2] except for a door y in [2.6, 6].
// With `sealed`, the door is closed too.
void writeRoom(const std::string& path, bool sealed) {
  octomap::OcTree tree(0.2);
  for (double x = 0.1; x < 10.0; x += 0.2) {
    for (double y = 0.1; y < 6.0; y += 0.2) {
      for (double z = 0.1; z < 4.0; z += 0.2) {
        const bool wall = x > 4.8 && x < 5.2 && (sealed || y < 2.6);
        tree.updateNode(x, y, z, wall, true);
      }
    }
  }
  tree.updateInnerOccupancy();
  ASSERT_TRUE(tree.writeBinaryConst(path));
}

// ctest runs the cases of this file in parallel in one directory: each case uses files named
// after itself.
std::string prefix() {
  return std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_";
}

int run(const std::string& args) {
  const std::string cmd = std::string(ROPE_BINARY_DIR) + "/bin/rope_plan " + args + " >" +
                          prefix() + "out.txt 2>" + prefix() + "err.txt";
  return rope::sim::test::run(cmd);
}

class RopePlanCli : public ::testing::Test {
 protected:
  void SetUp() override {
    writeRoom(prefix() + "room.bt", false);
    writeRoom(prefix() + "sealed.bt", true);
  }
  // The command line with this case's file names.
  static std::string args(std::string a) {
    for (const std::string name : {"room.bt", "sealed.bt"}) {
      const auto at = a.find(name);
      if (at != std::string::npos) a.replace(at, name.size(), prefix() + name);
    }
    const auto out = a.find("--out ");
    if (out != std::string::npos) a.insert(out + 6, prefix());
    return a;
  }
  static std::string err() { return slurp(prefix() + "err.txt"); }
  static std::string outDir(const std::string& d) { return prefix() + d; }
};

TEST_F(RopePlanCli, WritesPathAndPlan) {
  fs::remove_all(outDir("ok"));
  ASSERT_EQ(run(args("--map room.bt --start 1.5,1.5,2 --goal 8.5,1.5,2 --seed 3 --out ok")), 0)
      << err();
  const std::string csv = slurp(outDir("ok") + "/path.csv");
  EXPECT_EQ(csv.rfind("x,y,z\n", 0), 0u);
  const auto j = nlohmann::json::parse(slurp(outDir("ok") + "/plan.json"));
  EXPECT_EQ(j["status"], "exact");
  EXPECT_EQ(j["planner"], "rrt-rope");
  EXPECT_EQ(j["seed"], 3);
  EXPECT_DOUBLE_EQ(j["delta_m"].get<double>(), 0.6);
  // Through the door: longer than the straight 7 m.
  EXPECT_GT(j["cost_m"].get<double>(), 7.5);
  EXPECT_LT(j["cost_m"].get<double>(), 11.0);
  for (const char* k : {"find_s", "shorten_s", "waypoints", "nodes_a", "nodes_b", "segment_checks",
                        "point_checks"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  // Same seed, same bytes.
  fs::remove_all(outDir("again"));
  ASSERT_EQ(run(args("--map room.bt --start 1.5,1.5,2 --goal 8.5,1.5,2 --seed 3 --out again")), 0);
  EXPECT_EQ(slurp(outDir("again") + "/path.csv"), csv);
}

// --delta auto --delta-model FILE: one query at the model's delta (plan.json's delta_search says
// "model"); --delta-model without auto, or a file that is no model, exits 3 naming it.
TEST_F(RopePlanCli, DeltaModel) {
  const std::string model = prefix() + "model.json";
  std::ofstream(model) << R"({"format": "rope-delta-model", "version": 1, "points": [)"
                       << R"({"distance_m": 5, "speed_mps": 2, "delta_m": 0.4},)"
                       << R"({"distance_m": 9, "speed_mps": 2, "delta_m": 0.8}]})";
  fs::remove_all(outDir("model"));
  ASSERT_EQ(run(args("--map room.bt --start 1.5,1.5,2 --goal 8.5,1.5,2 --delta auto "
                     "--delta-model " +
                     model + " --out model")),
            0)
      << err();
  const auto j = nlohmann::json::parse(slurp(outDir("model") + "/plan.json"));
  EXPECT_EQ(j["status"], "exact");
  EXPECT_EQ(j["delta_model"], model);
  EXPECT_EQ(j["delta_search"]["by"], "model");
  ASSERT_EQ(j["delta_search"]["candidates"].size(), 1u);
  EXPECT_DOUBLE_EQ(j["delta_m"].get<double>(), 0.6);  // the straight 7 m: halfway from 5 to 9 m
  EXPECT_EQ(run(args("--map room.bt --start 1.5,1.5,2 --goal 8.5,1.5,2 --delta-model " + model +
                     " --out bad")),
            3);
  EXPECT_NE(err().find("--delta-model"), std::string::npos) << err();
  std::ofstream(prefix() + "no_model.json") << "[1, 2]";
  EXPECT_EQ(run(args("--map room.bt --start 1.5,1.5,2 --goal 8.5,1.5,2 --delta auto "
                     "--delta-model " +
                     prefix() + "no_model.json --out bad")),
            3);
  EXPECT_NE(err().find("no_model.json"), std::string::npos) << err();
}

TEST_F(RopePlanCli, OmplPeerByName) {
  fs::remove_all(outDir("peer"));
  ASSERT_EQ(run(args("--map room.bt --start 1.5,1.5,2 --goal 8.5,1.5,2 "
                     "--planner ompl-rrtconnect-simplifymax --out peer")),
            0)
      << err();
  EXPECT_EQ(nlohmann::json::parse(slurp(outDir("peer") + "/plan.json"))["status"], "exact");
}

TEST_F(RopePlanCli, DistinctExitCodesAndNoPathFile) {
  using namespace rope::sim;
  fs::remove_all(outDir("bad"));
  EXPECT_EQ(run(args("--map room.bt --start 5,1.5,2 --goal 8.5,1.5,2 --out bad")),
            kExitInvalidStart);
  EXPECT_NE(err().find("--start"), std::string::npos);
  EXPECT_FALSE(fs::exists(outDir("bad") + "/path.csv"));
  EXPECT_EQ(run(args("--map room.bt --start 1.5,1.5,2 --goal 50,1.5,2 --out bad")),
            kExitInvalidGoal);
  EXPECT_NE(err().find("outside"), std::string::npos);
  EXPECT_EQ(run(args("--map missing.bt --start 1.5,1.5,2 --goal 8.5,1.5,2 --out bad")),
            kExitBadInput);
  EXPECT_NE(err().find("missing.bt"), std::string::npos);
  EXPECT_EQ(run(args("--map room.bt --start 1.5,nan,2 --goal 8.5,1.5,2 --out bad")), kExitBadInput);
  EXPECT_EQ(run(args("--map room.bt --start 1.5,1.5,2 --goal 8.5,1.5,2 --delta 0 --out bad")),
            kExitBadInput);
  EXPECT_EQ(run(args("--map room.bt --start 1.5,1.5,2 --goal 8.5,1.5,2 --delta -1 --out bad")),
            kExitBadInput);
  EXPECT_EQ(run(args("--map room.bt --start 1.5,1.5,2 --goal 8.5,1.5,2 --radius 0 --out bad")),
            kExitBadInput);
  EXPECT_EQ(run(args("--map room.bt --start 1.5,1.5,2 --goal 8.5,1.5,2 --planner nope --out bad")),
            kExitBadInput);
  EXPECT_NE(err().find("nope"), std::string::npos);
  EXPECT_EQ(run(args("--map sealed.bt --start 1.5,1.5,2 --goal 8.5,1.5,2 --time-limit 0.3 "
                     "--out bad")),
            kExitNoPath);
  EXPECT_FALSE(fs::exists(outDir("bad") + "/path.csv"));
  // Every failure is one line of ours on stderr (OctoMap itself prints a "Reading" line).
  std::istringstream lines(err());
  int ours = 0;
  for (std::string line; std::getline(lines, line);) ours += line.rfind("rope_plan:", 0) == 0;
  EXPECT_EQ(ours, 1);
}

}  // namespace
