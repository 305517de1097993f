// rope_fly end to end on a small analytic world (a room with a pillar, and a sealed chamber), and
// its bad-input cases: each ends with one clear line, a distinct non-zero exit code, and the
// outputs that were complete.
#include "room_fixture.h"
#include "rope/sim/core/cli.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct FlyResult {
  int exit_code = -1;
  std::string err;
  std::string out;
};

using rope::test::writeObjBox;

class FlyCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::current_path() / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream obj(dir_ / "room.obj");
    obj << "# room 12 x 8 x 4 m with a pillar; a sealed chamber beside it\n";
    int base = 1;
    writeObjBox(obj, base, {0, 0, 0}, {12, 8, 4}, true);
    writeObjBox(obj, base, {5, 2, 0.6}, {7, 6, 3.4}, false);
    writeObjBox(obj, base, {20, 0, 0}, {23, 3, 3}, true);
  }

  void writeScenario(const std::string& mission_end = "[11, 4, 2]") {
    std::ofstream y(dir_ / "room.yaml");
    y << "mesh: room.obj\n"
         "home: [1, 4, 2]\n"
         "mission_end: "
      << mission_end
      << "\n"
         "route:\n  - [3, 1, 2]\n  - [9, 1, 2]\n"
         "lidar:\n  preset: vlp-16\n  mount_tilt_deg: 90\n  mount_spin_rate_hz: 1.0\n"
         "  noise_sigma_m: 0.0\n  dropout_probability: 0.0\n"
         "uav:\n  radius_m: 0.2\n  safety_margin_m: 0.15\n  speed_mps: 2.0\n"
         "  max_speed_mps: 2.0\n  max_accel_mps2: 2.0\n"
         "map:\n  resolution_m: 0.1\n  unknown_is_blocked: true\n  max_clear_range_m: 15\n"
         "planner:\n  delta_m: 0.3\n  seed: 3\n  time_limit_s: 5\n";
  }

  FlyResult fly(const std::string& args) { return runBinary("rope_fly", args); }

  // Runs build/bin/<binary> with args, capturing its exit code, stdout and stderr.
  FlyResult runBinary(const std::string& binary, const std::string& args) {
    const fs::path err = dir_ / "stderr.txt";
    const fs::path out = dir_ / "stdout.txt";
    const std::string cmd = std::string(ROPE_BINARY_DIR) + "/bin/" + binary + " " + args + " > " +
                            out.string() + " 2> " + err.string();
    const int status = std::system(cmd.c_str());
    FlyResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.err = slurp(err);
    r.out = slurp(out);
    return r;
  }

  static std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  // The last line of stderr (progress lines come before it).
  static std::string lastLine(const std::string& text) {
    std::string t = text;
    while (!t.empty() && t.back() == '\n') t.pop_back();
    const auto nl = t.rfind('\n');
    return nl == std::string::npos ? t : t.substr(nl + 1);
  }

  nlohmann::json metrics(const fs::path& out) {
    std::ifstream in(out / "metrics.json");
    return nlohmann::json::parse(in);
  }

  fs::path dir_;
};

TEST_F(FlyCli, FliesTheRoomHome) {
  writeScenario();
  const fs::path out = dir_ / "out";
  const FlyResult r = fly("--world " + (dir_ / "room.yaml").string() + " --out " + out.string());
  ASSERT_EQ(r.exit_code, rope::sim::kExitOk) << r.err;
  const auto m = metrics(out);
  EXPECT_TRUE(m["success"].get<bool>());
  EXPECT_EQ(m["collisions"].get<int>(), 0);
  EXPECT_GE(m["min_clearance_m"].get<double>(), 0.2);
  // Around the pillar: longer than the straight 10 m, shorter than the 13.9 m route.
  EXPECT_GT(m["path_cost_m"].get<double>(), 10.0);
  EXPECT_LT(m["path_cost_m"].get<double>(), 12.5);
  for (const char* key : {"success", "collisions", "min_clearance_m", "path_cost_m",
                          "flown_length_m", "flight_time_s", "wall_time_s", "plan_find_s",
                          "plan_shorten_s", "replans", "seed", "delta_m", "world", "map",
                          "left_region", "stopped", "stopped_at", "sweeps_dropped", "phantoms"}) {
    EXPECT_TRUE(m.contains(key)) << key;
  }
  EXPECT_FALSE(m["stopped"].get<bool>());
  EXPECT_TRUE(m["stopped_at"].is_null());
  EXPECT_EQ(m["sweeps_dropped"].get<int>(), 0);
  EXPECT_EQ(m["phantoms"].get<int>(), 0);
  EXPECT_EQ(m["seed"].get<int>(), 3);
  for (const char* f : {"path.csv", "trajectory.csv", "map.bt", "cloud.pcd", "report.png",
                        "render_side.png", "render_top.png", "render_oblique.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  std::ifstream path(out / "path.csv");
  std::string header;
  std::getline(path, header);
  EXPECT_EQ(header, "x,y,z");
  std::ifstream traj(out / "trajectory.csv");
  std::getline(traj, header);
  EXPECT_EQ(header, "t,x,y,z");
}

TEST_F(FlyCli, SameSeedSameFlight) {
  writeScenario();
  const std::string world = (dir_ / "room.yaml").string();
  ASSERT_EQ(
      fly("--world " + world + " --no-render --threads 1 --out " + (dir_ / "a").string()).exit_code,
      0);
  ASSERT_EQ(
      fly("--world " + world + " --no-render --threads 2 --out " + (dir_ / "b").string()).exit_code,
      0);
  EXPECT_EQ(slurp(dir_ / "a" / "trajectory.csv"), slurp(dir_ / "b" / "trajectory.csv"));
  EXPECT_EQ(slurp(dir_ / "a" / "path.csv"), slurp(dir_ / "b" / "path.csv"));
}

// Four threads fly the flight of two (the lidar, the mapper and the map inserted alongside the
// next sweep all split their work differently): label concurrency, run under ThreadSanitizer.
TEST_F(FlyCli, FourThreadsFlyTheFlightOfTwo) {
  writeScenario();
  const std::string world = (dir_ / "room.yaml").string();
  for (const char* threads : {"2", "4"}) {
    const fs::path out = dir_ / threads;
    const FlyResult r =
        fly("--world " + world + " --no-render --threads " + threads + " --out " + out.string());
    ASSERT_EQ(r.exit_code, 0) << "--threads " << threads << ": " << r.err;
  }
  for (const char* f : {"trajectory.csv", "path.csv", "map.bt"}) {
    EXPECT_EQ(slurp(dir_ / "2" / f), slurp(dir_ / "4" / f)) << f;
  }
}

TEST_F(FlyCli, UnknownWorldIsOneClearLine) {
  const FlyResult r =
      fly("--world " + (dir_ / "nope.yaml").string() + " --out " + (dir_ / "out").string());
  EXPECT_EQ(r.exit_code, rope::sim::kExitBadInput);
  EXPECT_NE(r.err.find("nope.yaml"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("terminate"), std::string::npos) << r.err;
}

TEST_F(FlyCli, MissionEndInRockIsRejected) {
  writeScenario("[6, 4, 2]");  // inside the pillar
  const FlyResult r =
      fly("--world " + (dir_ / "room.yaml").string() + " --out " + (dir_ / "out").string());
  EXPECT_EQ(r.exit_code, rope::sim::kExitBadInput);
  EXPECT_NE(lastLine(r.err).find("mission_end"), std::string::npos) << r.err;
}

TEST_F(FlyCli, UnreachableHomeFailsWithOutputsSoFar) {
  writeScenario();
  const fs::path out = dir_ / "out";
  // Free space, with clearance, but in the sealed chamber: never seen, never reachable.
  const FlyResult r = fly("--world " + (dir_ / "room.yaml").string() +
                          " --home 21.5,1.5,1.5 --no-render --out " + out.string());
  EXPECT_EQ(r.exit_code, rope::sim::kExitInvalidGoal) << r.err;
  EXPECT_NE(lastLine(r.err).find("home"), std::string::npos) << r.err;
  const auto m = metrics(out);
  EXPECT_FALSE(m["success"].get<bool>());
  EXPECT_TRUE(fs::exists(out / "trajectory.csv"));
  EXPECT_TRUE(fs::exists(out / "map.bt"));
  EXPECT_FALSE(fs::exists(out / "path.csv"));
}

TEST_F(FlyCli, HomeOverrideInRockIsRejected) {
  writeScenario();
  const FlyResult r = fly("--world " + (dir_ / "room.yaml").string() + " --home 6,4,2 --out " +
                          (dir_ / "out").string());
  EXPECT_EQ(r.exit_code, rope::sim::kExitBadInput);
  EXPECT_NE(lastLine(r.err).find("--home"), std::string::npos) << r.err;
}

TEST_F(FlyCli, DeadlineTooShortIsNoPath) {
  writeScenario();
  const fs::path out = dir_ / "out";
  const FlyResult r = fly("--world " + (dir_ / "room.yaml").string() +
                          " --time-limit 1e-7 --no-render --out " + out.string());
  EXPECT_EQ(r.exit_code, rope::sim::kExitNoPath) << r.err;
  EXPECT_NE(lastLine(r.err).find("deadline"), std::string::npos) << r.err;
  EXPECT_FALSE(metrics(out)["success"].get<bool>());
  EXPECT_FALSE(fs::exists(out / "path.csv"));
}

// delta: auto, from the scenario and from --delta: without a delta model
// every plan runs the five candidate deltas and reports them; the chosen delta is the first
// plan's delta_m, the shortest candidate; with a model beside the scenario each plan runs once at
// its delta; a planner that cannot choose, or a word other than auto, is refused.
TEST_F(FlyCli, DeltaAuto) {
  writeScenario();
  const std::string world = (dir_ / "room.yaml").string();
  {
    std::string text = slurp(dir_ / "room.yaml");
    text.replace(text.find("delta_m: 0.3"), 12, "delta_m: auto");
    std::ofstream(dir_ / "room_auto.yaml") << text;
  }
  const std::string auto_world = (dir_ / "room_auto.yaml").string();
  for (const std::string& args : {"--world " + auto_world, "--world " + world + " --delta auto"}) {
    const fs::path out = dir_ / "out";
    const FlyResult r = fly(args + " --no-render --out " + out.string());
    ASSERT_EQ(r.exit_code, rope::sim::kExitOk) << args << ": " << r.err;
    EXPECT_NE(r.out.find("delta auto: "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("delta search at t = "), std::string::npos) << r.out;
    const auto m = metrics(out);
    EXPECT_TRUE(m["delta_auto"].get<bool>());
    ASSERT_TRUE(m["plans"].is_array());
    ASSERT_GE(m["plans"].size(), 1u);
    const auto& search = m["plans"][0]["delta_search"];
    EXPECT_EQ(search["by"], "search");  // no delta_model.json beside the scenario
    EXPECT_TRUE(m["delta_model"].is_null());
    ASSERT_EQ(search["candidates"].size(), 5u);
    double best = 1e300;
    for (const auto& c : search["candidates"]) {
      EXPECT_TRUE(c["ran"].get<bool>());
      EXPECT_EQ(c["status"], "exact");
      best = std::min(best, c["cost_m"].get<double>());
    }
    EXPECT_EQ(m["delta_m"].get<double>(), search["chosen_delta_m"].get<double>());
    EXPECT_EQ(m["plans"][0]["delta_m"].get<double>(), m["delta_m"].get<double>());
    EXPECT_EQ(m["path_cost_m"].get<double>(), best);
    EXPECT_NEAR(m["g_t_s"].get<double>(),
                best / m["g_t_speed_mps"].get<double>() + m["plan_solve_s"].get<double>(), 1e-9);
    EXPECT_GE(m["plan_solve_s"].get<double>(), search["total_s"].get<double>());
  }
  // A delta model beside the scenario: one query per plan at the model's delta (one point: the
  // same delta at every distance and speed); --delta-model search brings the search back, and a
  // model file that is not one names the file.
  std::ofstream(dir_ / "delta_model.json")
      << R"({"format": "rope-delta-model", "version": 1, "points": [)"
      << R"({"distance_m": 10, "speed_mps": 2, "delta_m": 0.45}]})";
  {
    const fs::path out = dir_ / "model";
    const FlyResult r = fly("--world " + auto_world + " --no-render --out " + out.string());
    ASSERT_EQ(r.exit_code, rope::sim::kExitOk) << r.err;
    EXPECT_NE(r.out.find("delta model at t = "), std::string::npos) << r.out;
    const auto m = metrics(out);
    EXPECT_EQ(m["delta_model"], (dir_ / "delta_model.json").lexically_normal().string());
    const auto& search = m["plans"][0]["delta_search"];
    EXPECT_EQ(search["by"], "model");
    ASSERT_EQ(search["candidates"].size(), 1u);
    EXPECT_EQ(m["delta_m"].get<double>(), 0.45);
    const FlyResult s =
        fly("--world " + auto_world + " --delta-model search --no-render --out " + out.string());
    ASSERT_EQ(s.exit_code, rope::sim::kExitOk) << s.err;
    EXPECT_EQ(metrics(out)["plans"][0]["delta_search"]["candidates"].size(), 5u);
    std::ofstream(dir_ / "bad_model.json") << R"({"format": "rope-delta-model", "version": 1})";
    const FlyResult bad = fly("--world " + auto_world + " --delta-model " +
                              (dir_ / "bad_model.json").string() + " --out " + out.string());
    EXPECT_EQ(bad.exit_code, rope::sim::kExitBadInput) << bad.err;
    EXPECT_NE(lastLine(bad.err).find("bad_model.json"), std::string::npos) << bad.err;
    EXPECT_NE(lastLine(bad.err).find("points"), std::string::npos) << bad.err;
  }
  // A model fitted on another planner only is not used: the flight searches and says so.
  std::ofstream(dir_ / "delta_model.json")
      << R"({"format": "rope-delta-model", "version": 1, "points": [)"
      << R"({"planner": "rrt-rope-escape", "distance_m": 10, "speed_mps": 2, "delta_m": 0.45}]})";
  {
    const fs::path out = dir_ / "other_planner";
    const FlyResult r = fly("--world " + auto_world + " --no-render --out " + out.string());
    ASSERT_EQ(r.exit_code, rope::sim::kExitOk) << r.err;
    EXPECT_NE(r.err.find("has no points for the planner rrt-rope (it has: rrt-rope-escape)"),
              std::string::npos)
        << r.err;
    const auto m = metrics(out);
    EXPECT_TRUE(m["delta_model"].is_null());
    EXPECT_EQ(m["plans"][0]["delta_search"]["by"], "search");
  }
  fs::remove(dir_ / "delta_model.json");
  // A number overrides the scenario's auto; the fixed flight reports no search.
  {
    const fs::path out = dir_ / "fixed";
    const FlyResult r =
        fly("--world " + auto_world + " --delta 0.3 --no-render --out " + out.string());
    ASSERT_EQ(r.exit_code, rope::sim::kExitOk) << r.err;
    const auto m = metrics(out);
    EXPECT_FALSE(m["delta_auto"].get<bool>());
    EXPECT_EQ(m["delta_m"].get<double>(), 0.3);
    EXPECT_FALSE(m["plans"][0].contains("delta_search"));
  }
  EXPECT_EQ(fly("--world " + world + " --delta fast --out " + (dir_ / "o").string()).exit_code,
            rope::sim::kExitUsage);
  const FlyResult flag =
      fly("--world " + world + " --delta auto --planner rrt-star --out " + (dir_ / "o").string());
  EXPECT_EQ(flag.exit_code, rope::sim::kExitBadInput) << flag.err;
  EXPECT_NE(lastLine(flag.err).find("--delta"), std::string::npos) << flag.err;
  const FlyResult file =
      fly("--world " + auto_world + " --planner a-star --out " + (dir_ / "o").string());
  EXPECT_EQ(file.exit_code, rope::sim::kExitBadInput) << file.err;
  EXPECT_NE(lastLine(file.err).find("planner.delta_m"), std::string::npos) << file.err;
  EXPECT_NE(lastLine(file.err).find("room_auto.yaml"), std::string::npos) << file.err;
}

// The scenario's planner.name chooses the flight's planner (metrics.json's "planner"), --planner
// overrides it, and a name the registry does not know names the file and the field.
TEST_F(FlyCli, ScenarioPlannerName) {
  writeScenario();
  const auto named = [&](const std::string& file, const std::string& name) {
    std::string text = slurp(dir_ / "room.yaml");
    text.replace(text.find("  delta_m: 0.3"), 14, "  name: " + name + "\n  delta_m: 0.3");
    std::ofstream(dir_ / file) << text;
    return (dir_ / file).string();
  };
  const std::string informed = named("room_informed.yaml", "rrt-rope-informed");
  {
    const fs::path out = dir_ / "informed";
    const FlyResult r = fly("--world " + informed + " --no-render --out " + out.string());
    ASSERT_EQ(r.exit_code, rope::sim::kExitOk) << r.err;
    EXPECT_EQ(metrics(out)["planner"], "rrt-rope-informed");
  }
  {
    const fs::path out = dir_ / "flag";
    const FlyResult r =
        fly("--world " + informed + " --planner rrt-connect --no-render --out " + out.string());
    ASSERT_EQ(r.exit_code, rope::sim::kExitOk) << r.err;
    EXPECT_EQ(metrics(out)["planner"], "rrt-connect");
  }
  const std::string unknown = named("room_unknown.yaml", "rrt-rapid");
  const FlyResult bad = fly("--world " + unknown + " --no-render --out " + (dir_ / "o").string());
  EXPECT_EQ(bad.exit_code, rope::sim::kExitBadInput) << bad.err;
  EXPECT_NE(lastLine(bad.err).find("room_unknown.yaml"), std::string::npos) << bad.err;
  EXPECT_NE(lastLine(bad.err).find("planner.name"), std::string::npos) << bad.err;
  EXPECT_NE(lastLine(bad.err).find("rrt-rapid"), std::string::npos) << bad.err;
}

TEST_F(FlyCli, BadFlagsAreRejected) {
  writeScenario();
  const std::string world = (dir_ / "room.yaml").string();
  for (const std::string bad :
       {"--delta 0", "--delta -1", "--time-limit 0", "--home 1,2", "--planner nonsense"}) {
    const FlyResult r = fly("--world " + world + " " + bad + " --out " + (dir_ / "out").string());
    EXPECT_NE(r.exit_code, 0) << bad;
    EXPECT_NE(r.exit_code, rope::sim::kExitInternal) << bad << ": " << r.err;
  }
}

// Faults from the command line: a phantom on the path mid-return forces a replan, and the
// planner's first query after the first plan times out; the UAV hovers, asks again and lands, and
// metrics.json says what it was flown with.
TEST_F(FlyCli, FaultsFromTheCommandLine) {
  writeScenario();
  const fs::path out = dir_ / "out";
  const FlyResult r =
      fly("--world " + (dir_ / "room.yaml").string() + " --no-render --out " + out.string() +
          " --fault phantom_at_s=0 --fault phantom_radius_m=0.4"
          " --fault phantom_ahead_m=2.5 --fault plan_timeouts=1");
  ASSERT_EQ(r.exit_code, rope::sim::kExitOk) << r.err;
  const auto m = metrics(out);
  EXPECT_TRUE(m["success"].get<bool>());
  EXPECT_EQ(m["collisions"].get<int>(), 0);
  EXPECT_GE(m["min_clearance_m"].get<double>(), 0.2);
  EXPECT_EQ(m["phantoms"].get<int>(), 1);
  EXPECT_GE(m["replans"].get<int>(), 1);
  EXPECT_EQ(m["plan_retries"].get<int>(), 1);
  const auto& plans = m["plans"];
  ASSERT_GE(plans.size(), 3U);
  EXPECT_EQ(plans[1]["status"], "timeout");
  const auto& faults = m["faults"];
  EXPECT_DOUBLE_EQ(faults["phantom_at_s"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(faults["phantom_radius_m"].get<double>(), 0.4);
  EXPECT_EQ(faults["plan_timeouts"].get<int>(), 1);
  EXPECT_DOUBLE_EQ(faults["sweep_drop_probability"].get<double>(), 0.0);
  // Without --fault every field is there, at its default: nothing injected.
  const fs::path plain = dir_ / "plain";
  ASSERT_EQ(fly("--world " + (dir_ / "room.yaml").string() + " --no-render --out " + plain.string())
                .exit_code,
            0);
  EXPECT_EQ(metrics(plain)["faults"]["plan_timeouts"].get<int>(), 0);
  EXPECT_LT(metrics(plain)["faults"]["phantom_at_s"].get<double>(), 0.0);
}

// A bad --fault is one line naming the flag and the fault, exit code kExitBadInput, before the
// scenario is flown.
TEST_F(FlyCli, BadFaultsAreRejected) {
  writeScenario();
  const std::string world = (dir_ / "room.yaml").string();
  const std::pair<const char*, const char*> cases[] = {
      {"plan_timeouts", "expected NAME=VALUE"},
      {"no_such_fault=1", "unknown fault 'no_such_fault'"},
      {"plan_timeouts=1.5", "--fault plan_timeouts: must be an integer"},
      {"plan_timeouts=-1", "--fault plan_timeouts: must be in [0, 1000]"},
      {"sweep_drop_probability=1.5", "--fault sweep_drop_probability: must be in [0, 1]"},
      {"blind_sector_deg=wide", "--fault blind_sector_deg: must be a finite number"},
      {"phantom_at_s=inf", "--fault phantom_at_s: must be a finite number"}};
  for (const auto& [spec, message] : cases) {
    const FlyResult r =
        fly("--world " + world + " --fault " + spec + " --out " + (dir_ / "out").string());
    EXPECT_EQ(r.exit_code, rope::sim::kExitBadInput) << spec << ": " << r.err;
    EXPECT_NE(lastLine(r.err).find(message), std::string::npos) << spec << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out" / "metrics.json")) << spec;
  }
#ifdef ROPE_HAVE_BENCH_FLY
  const FlyResult bench = runBinary("rope_bench_fly", "--seeds 1 --fault sweep_drop_burst=0");
  EXPECT_EQ(bench.exit_code, rope::sim::kExitBadInput) << bench.err;
  EXPECT_NE(bench.err.find("--fault sweep_drop_burst: must be in [1, 1000]"), std::string::npos)
      << bench.err;
#endif
}

// The soak's shards: two shards of two seeds fly one seed each, and merging their CSVs gives
// the table of both; overlapping shards are refused.
TEST_F(FlyCli, SoakShardsMerge) {
#ifndef ROPE_HAVE_BENCH_FLY
  GTEST_SKIP() << "rope_bench_fly is not built (ROPE_BUILD_BENCHMARKS=OFF)";
#endif
  writeScenario();
  const auto bench = [&](const std::string& args) { return runBinary("rope_bench_fly", args); };
  const std::string common = "--worlds room --worlds-dir " + dir_.string() + " --best-known-dir " +
                             dir_.string() + " --threads 1 --seeds 2";
  const fs::path a = dir_ / "a.csv";
  const fs::path b = dir_ / "b.csv";
  ASSERT_EQ(bench(common + " --shard 1/2 --csv " + a.string()).exit_code, 0);
  const FlyResult second = bench(common + " --shard 2/2 --csv " + b.string());
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_NE(second.out.find("shard 2/2 (1 seeds)"), std::string::npos) << second.out;
  // Each shard flew its own seed: 1 in a.csv, 2 in b.csv (column 11 is the seed).
  const auto seedsOf = [&](const fs::path& csv) {
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> seeds;
    while (std::getline(in, line)) {
      std::stringstream fields(line);
      std::string f;
      for (int k = 0; k < 11 && std::getline(fields, f, ','); ++k) {}
      seeds.push_back(f);
    }
    return seeds;
  };
  EXPECT_EQ(seedsOf(a), std::vector<std::string>{"1"});
  EXPECT_EQ(seedsOf(b), std::vector<std::string>{"2"});
  const FlyResult merged =
      bench("--merge " + a.string() + " " + b.string() + " --best-known-dir " + dir_.string());
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_NE(merged.out.find("2 flights merged from 2 files"), std::string::npos) << merged.out;
  EXPECT_NE(merged.out.find("2/2"), std::string::npos) << merged.out;  // both flew home
  EXPECT_NE(merged.out.find("all worlds: 2 flights, 2 landed, 0 contacts, 0 left_region episodes"),
            std::string::npos)
      << merged.out;
  EXPECT_NE(merged.out.find("closest seeds:"), std::string::npos) << merged.out;
  const FlyResult overlap = bench("--merge " + a.string() + " " + a.string());
  EXPECT_EQ(overlap.exit_code, rope::sim::kExitBadInput) << overlap.err;
  EXPECT_NE(overlap.err.find("another merged file"), std::string::npos) << overlap.err;
  EXPECT_EQ(bench(common + " --shard 3/2").exit_code, rope::sim::kExitBadInput);
  // --merge flies nothing: a flag of the flights is refused by name, and an existing file named
  // by --csv is left as it was (the merge writes no CSV).
  for (const std::string& flag : {"--csv " + b.string(), std::string("--fault dropout=0.5"),
                                  std::string("--seeds 3"), std::string("--threads 2")}) {
    const FlyResult refused = bench("--merge " + a.string() + " " + flag);
    EXPECT_EQ(refused.exit_code, rope::sim::kExitBadInput) << flag;
    EXPECT_NE(refused.err.find(flag.substr(0, flag.find(' ')) + ": has no effect with --merge"),
              std::string::npos)
        << refused.err;
  }
  EXPECT_EQ(seedsOf(b), std::vector<std::string>{"2"});
}

}  // namespace

namespace {

// rope_scenario propose on an inside-out mesh (faces towards the rock, as many published meshes
// are) with mesh-option and region flags: the proposed scenario carries them, and passes check.
TEST_F(FlyCli, ProposeTakesMeshOptionsAndRegion) {
  std::ofstream obj(dir_ / "inside_out.obj");
  int base = 1;
  writeObjBox(obj, base, {0, 0, 0}, {12, 8, 4}, false);
  obj.close();
  const std::string out = (dir_ / "proposed.yaml").string();
  const FlyResult r = runBinary("rope_scenario", "propose " + (dir_ / "inside_out.obj").string() +
                                                     " --flip-winding auto --ceiling-z 3.5 "
                                                     "--radius 0.2 --margin 0.15 --out " +
                                                     out);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const std::string yaml = slurp(out);
  EXPECT_NE(yaml.find("mesh_options:\n  flip_winding: auto\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("region:\n  ceiling_z: 3.5\n"), std::string::npos) << yaml;
  const FlyResult check = runBinary("rope_scenario", "check " + out);
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  // The same mesh without the flags is a proposal too (rope's free space is |w| > 1/2), but it
  // carries no mesh options.
  const FlyResult plain =
      runBinary("rope_scenario", "propose " + (dir_ / "inside_out.obj").string() + " --out " + out);
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(slurp(out).find("mesh_options:"), std::string::npos);
}

}  // namespace
