// Bad input through the binaries: damaged meshes and maps, out-of-range values, usage errors, full
// disks and stale outputs. Each case ends with its documented exit code and one clear line, never
// a signal.
#include "room_fixture.h"
#include "rope/sim/core/cli.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <octomap/OcTree.h>

#include <sys/wait.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using namespace rope::sim;

struct Result {
  int code = -1;  // -1: killed by a signal
  std::string out;
  std::string err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool hasBinary(const std::string& name) {
  return fs::exists(fs::path(ROPE_BINARY_DIR) / "bin" / name);
}

class BadInputCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::current_path() / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }

  // `stdout_to`: where the binary's standard output goes (by default a file read back as out).
  Result run(const std::string& binary, const std::string& args,
             const std::string& stdout_to = "") {
    const fs::path out = stdout_to.empty() ? dir_ / "stdout.txt" : fs::path(stdout_to);
    const fs::path err = dir_ / "stderr.txt";
    const std::string cmd = std::string(ROPE_BINARY_DIR) + "/bin/" + binary + " " + args + " >" +
                            out.string() + " 2>" + err.string();
    const int raw = std::system(cmd.c_str());
    Result r;
    r.code = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    if (stdout_to.empty()) r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }

  // The lines of stderr that are not progress lines.
  static std::vector<std::string> errorLines(const std::string& err) {
    std::vector<std::string> lines;
    std::istringstream in(err);
    for (std::string l; std::getline(in, l);) {
      if (l.find("error") != std::string::npos || l.find("ERROR") != std::string::npos ||
          l.find("WARNING") != std::string::npos) {
        lines.push_back(l);
      }
    }
    return lines;
  }

  // The room's map as a .bt (room_fixture.h).
  std::string room(const std::string& name = "room.bt") {
    const std::string p = (dir_ / name).string();
    EXPECT_TRUE(rope::test::writeRoomMap(p));
    return p;
  }

  // The room's closed mesh and its scenario (room_fixture.h).
  std::string roomScenario(const std::string& extra_lidar = "dropout_probability: 0.0") {
    rope::test::writeRoomScenario(dir_, extra_lidar);
    return (dir_ / "room.yaml").string();
  }

  fs::path dir_;
};

const std::vector<std::string>& allBinaries() {
  static const std::vector<std::string> all = [] {
    std::vector<std::string> v;
    for (const char* b :
         {"rope_world", "rope_scan", "rope_map", "rope_plan", "rope_fly", "rope_bench_planner",
          "rope_bench_fly", "rope_bench_perception", "rope_bench_render", "rope_paper"}) {
      if (hasBinary(b)) v.push_back(b);
    }
    return v;
  }();
  return all;
}

TEST_F(BadInputCli, UsageErrorsExitTwoAndHelpListsTheExitCodes) {
  for (const auto& b : allBinaries()) {
    const Result unknown = run(b, "--no-such-flag 1");
    EXPECT_EQ(unknown.code, kExitUsage) << b << ": " << unknown.err;
    EXPECT_EQ(unknown.err.rfind(b + ": error: ", 0), 0u) << b << ": " << unknown.err;
    EXPECT_EQ(std::count(unknown.err.begin(), unknown.err.end(), '\n'), 1) << unknown.err;
    const Result help = run(b, "--help");
    EXPECT_EQ(help.code, 0) << b;
    EXPECT_NE(help.out.find("Exit codes: 0"), std::string::npos) << b << ": " << help.out;
  }
  EXPECT_EQ(run("rope_plan", "").code, kExitUsage);  // required flags missing
  EXPECT_EQ(run("rope_plan", "--map a.bt --start 0,0,0 --goal 1,1,1 --out o --seed abc").code,
            kExitUsage);
  EXPECT_EQ(run("rope_fly", "--world w.yaml --out o --delta x").code, kExitUsage);
  const Result help = run("rope_plan", "--help");
  EXPECT_NE(help.out.find("[0.0001, 100] m"), std::string::npos) << help.out;  // --delta's range
}

TEST_F(BadInputCli, ValuesOutOfRangeNameTheFlagAndQuoteTheText) {
  const std::string map = room();
  const std::string base =
      "--map " + map + " --start 1.5,1.5,2 --goal 8.5,1.5,2 --out " + (dir_ / "out").string() + " ";
  struct Case {
    std::string args, flag, text;
  };
  for (const Case& c :
       std::vector<Case>{{"--delta 1e-30", "--delta", "'1e-30'"},
                         {"--delta 1e300", "--delta", "'1e300'"},
                         {"--delta nan", "--delta", "'nan'"},
                         {"--time-limit 1e10", "--time-limit", "'1e10'"},
                         {"--time-limit 0", "--time-limit", "'0'"},
                         {"--seed -1", "--seed", "'-1'"},
                         {"--seed 18446744073709551616", "--seed", "'18446744073709551616'"},
                         {"--radius -0.5", "--radius", "'-0.5'"},
                         {"--margin inf", "--margin", "'inf'"}}) {
    const Result r = run("rope_plan", base + c.args);
    EXPECT_EQ(r.code, kExitBadInput) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.flag), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.text), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("0.000000"), std::string::npos) << r.err;
  }
  // Small deltas are accepted (the planner honours its deadline with them): the run gets as far
  // as the next check, the unknown planner.
  for (const char* delta : {"1e-3", "1e-4"}) {
    const Result r = run("rope_plan", base + "--delta " + delta + " --planner nope");
    EXPECT_EQ(r.code, kExitBadInput) << r.err;
    EXPECT_NE(r.err.find("--planner"), std::string::npos) << r.err;
  }
  const std::string world = roomScenario();
  const std::string out = " --out " + (dir_ / "fly").string();
  for (const Case& c : std::vector<Case>{{"--dt 0", "--dt", "'0'"},
                                         {"--dt 1e9", "--dt", "'1e9'"},
                                         {"--seed -1", "--seed", "'-1'"},
                                         {"--threads -2", "--threads", "'-2'"},
                                         {"--time-limit 1e10", "--time-limit", "'1e10'"},
                                         {"--delta 1e-30", "--delta", "'1e-30'"}}) {
    const Result r = run("rope_fly", "--world " + world + out + " --no-render " + c.args);
    EXPECT_EQ(r.code, kExitBadInput) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.flag), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.text), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("control_dt_s"), std::string::npos) << r.err;
  }
  for (const Case& c : std::vector<Case>{{"--max-sweeps -1", "--max-sweeps", "'-1'"},
                                         {"--surface-samples -5", "--surface-samples", "'-5'"},
                                         {"--threads 100000", "--threads", "'100000'"}}) {
    const Result r = run("rope_map", "--world " + world + out + " " + c.args);
    EXPECT_EQ(r.code, kExitBadInput) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.text), std::string::npos) << r.err;
  }
  EXPECT_EQ(run("rope_world", "--env env2 --seed -1 --out " + (dir_ / "w.ply").string()).code,
            kExitBadInput);
  EXPECT_EQ(
      run("rope_world", "--env env2 --resolution 1e300 --out " + (dir_ / "w.ply").string()).code,
      kExitBadInput);
}

TEST_F(BadInputCli, DamagedAndHugeMapsAreOneLineAndExitThree) {
  // Two voxels 13 km apart: a tiny file whose planning map's block table would take 7e10
  // entries.
  octomap::OcTree far(0.2);
  far.updateNode(-6500.1, -6500.1, -6500.1, true, true);
  far.updateNode(6500.1, 6500.1, 6500.1, true, true);
  far.updateInnerOccupancy();
  const std::string far_bt = (dir_ / "far.bt").string();
  ASSERT_TRUE(far.writeBinaryConst(far_bt));
  const std::string good = slurp(room());
  std::ofstream(dir_ / "truncated.bt", std::ios::binary) << good.substr(0, good.size() / 2);
  std::ofstream(dir_ / "text.bt") << "hello\n";
  for (const std::string& bt :
       {far_bt, (dir_ / "truncated.bt").string(), (dir_ / "text.bt").string()}) {
    const Result r = run("rope_plan", "--map " + bt + " --start 1,1,1 --goal 2,2,2 --out " +
                                          (dir_ / "out").string());
    EXPECT_EQ(r.code, kExitBadInput) << bt << ": " << r.err;
    EXPECT_NE(r.err.find(bt), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1)
        << "OctoMap's own lines leaked: " << r.err;
  }
  EXPECT_NE(run("rope_plan",
                "--map " + far_bt + " --start 1,1,1 --goal 2,2,2 --out " + (dir_ / "out").string())
                .err.find("limit"),
            std::string::npos);
}

// The 16 byte flips of meshes/env2.ply's face list that crashed every mesh-loading binary
// (mesh_test.cc has the same offsets): now exit 3.
TEST_F(BadInputCli, ByteFlippedMeshesExitThreeFromEveryMeshLoadingBinary) {
  const std::string ply = slurp(std::string(ROPE_SOURCE_DIR) + "/meshes/env2.ply");
  std::string yaml = slurp(std::string(ROPE_SOURCE_DIR) + "/worlds/env2.yaml");
  const std::string mesh_line = "mesh: ../meshes/env2.ply";
  ASSERT_NE(yaml.find(mesh_line), std::string::npos);
  for (const std::size_t at :
       {1473757, 1230937, 1485158, 851311, 1337274, 773148, 1387327, 926117, 1115516, 947108,
        1278717, 908030, 507041, 728418, 1016191, 1124030}) {
    std::string bytes = ply;
    bytes[at] = static_cast<char>(bytes[at] ^ 0xFF);
    std::ofstream(dir_ / "flipped.ply", std::ios::binary) << bytes;
    std::string y = yaml;
    y.replace(y.find(mesh_line), mesh_line.size(), "mesh: flipped.ply");
    std::ofstream(dir_ / "flipped.yaml") << y;
    const std::string args =
        "--world " + (dir_ / "flipped.yaml").string() + " --out " + (dir_ / "out").string();
    // All 16 through rope_scan; rope_map and rope_fly share the loader, two flips each keep the
    // test short (mesh_test.cc runs all 16 through loadMesh in process).
    for (const std::string b : {"rope_scan", "rope_map", "rope_fly"}) {
      if (b != "rope_scan" && at != 1473757 && at != 507041) continue;
      const Result r = run(b, args + (b == "rope_fly" ? " --no-render" : ""));
      EXPECT_EQ(r.code, kExitBadInput) << b << " flip at " << at << ": " << r.err;
      EXPECT_NE(r.err.find("flipped.ply"), std::string::npos) << r.err;
    }
  }
}

TEST_F(BadInputCli, AnOutputOnDevFullFailsEveryBinary) {
  const std::string world = roomScenario();
  const auto outDir = [&](const std::string& name, const std::string& file) {
    const fs::path d = dir_ / name;
    fs::create_directories(d);
    fs::create_symlink("/dev/full", d / file);
    return d.string();
  };
  Result r = run("rope_plan", "--map " + room() + " --start 1.5,1.5,2 --goal 8.5,1.5,2 --out " +
                                  outDir("plan", "plan.json"));
  EXPECT_EQ(r.code, kExitOutput) << r.err;
  EXPECT_NE(r.err.find("No space left"), std::string::npos) << r.err;
  r = run("rope_plan", "--map " + room() + " --start 1.5,1.5,2 --goal 8.5,1.5,2 --out " +
                           outDir("plan_csv", "path.csv"));
  EXPECT_EQ(r.code, kExitOutput) << r.err;
  r = run("rope_scan", "--world " + world + " --out " + outDir("scan", "scan.pcd"));
  EXPECT_EQ(r.code, kExitOutput) << r.err;
  for (const char* file : {"map.json", "map.bt", "cloud.pcd"}) {
    r = run("rope_map", "--world " + world + " --max-sweeps 3 --no-audit --out " +
                            outDir(std::string("map_") + file, file));
    EXPECT_EQ(r.code, kExitOutput) << file << ": " << r.err;
  }
  for (const char* file : {"metrics.json", "trajectory.csv"}) {
    r = run("rope_fly",
            "--world " + world + " --no-render --out " + outDir(std::string("fly_") + file, file));
    EXPECT_EQ(r.code, kExitOutput) << file << ": " << r.err;
  }
  fs::create_symlink("/dev/full", dir_ / "world.ply");
  r = run("rope_world", "--env env2 --resolution 2 --out " + (dir_ / "world.ply").string());
  EXPECT_EQ(r.code, kExitOutput) << r.err;

  // The report and the other files of a flight with its renders.
  for (const char* file : {"report.png", "path.csv", "map.bt"}) {
    r = run("rope_fly", "--world " + world + " --out " + outDir(std::string("fly_") + file, file));
    EXPECT_EQ(r.code, kExitOutput) << file << ": " << r.err;
  }
  // The benchmarks' CSVs and images, the proposed scenario.
  if (hasBinary("rope_bench_fly")) {
    r = run("rope_bench_fly",
            "--seeds 1 --worlds room --worlds-dir " + dir_.string() + " --csv /dev/full");
    EXPECT_EQ(r.code, kExitOutput) << r.err;
  }
  fs::create_directories(dir_ / "maps" / "room");
  fs::copy_file(room(), dir_ / "maps" / "room" / "map.bt");
  const std::string bench_planner = "--worlds room --worlds-dir " + dir_.string() + " --map-dir " +
                                    (dir_ / "maps").string() + " --best-known-dir " +
                                    (dir_ / "best").string() + " --seeds 2 --deltas 0.6 --peers ''";
  if (hasBinary("rope_bench_planner")) {
    r = run("rope_bench_planner", bench_planner + " --csv /dev/full");
    EXPECT_EQ(r.code, kExitOutput) << r.err;
  }
  r = run("rope_scenario", "propose " + (dir_ / "room.obj").string() + " --out /dev/full");
  EXPECT_EQ(r.code, kExitOutput) << r.err;
  const std::string small_render =
      "--width 64 --height 48 --runs 1 --triangles 1000 --voxels 1000 --supersample 1";
  if (hasBinary("rope_bench_render")) {
    r = run("rope_bench_render", small_render + " --save /dev/full");
    EXPECT_EQ(r.code, kExitOutput) << r.err;
  }

  if (hasBinary("rope_bench_ompl")) {
    r = run("rope_bench_ompl", "--worlds point2d --runs 2 --methods rrtrope --csv /dev/full");
    EXPECT_EQ(r.code, kExitOutput) << r.err;
  }
  EXPECT_TRUE(fs::exists("/dev/full") && !fs::is_regular_file("/dev/full"));  // still a device

  // Standard output on a full disk: the tables and reports that go there are outputs too.
  const std::vector<std::pair<std::string, std::string>> to_stdout{
      {"rope_plan", "--map " + room() + " --start 1.5,1.5,2 --goal 8.5,1.5,2 --out " +
                        (dir_ / "plan_stdout").string()},
      {"rope_mesh", "inspect " + (dir_ / "room.obj").string()},
      {"rope_mesh", "inspect --json " + (dir_ / "room.obj").string()},
      {"rope_scenario", "check " + world},
      {"rope_bench_planner", bench_planner},
      {"rope_bench_render", small_render},
      {"rope_bench_ompl", "--worlds point2d --runs 2 --methods rrtrope"},
      {"rope_ompl_demo", "--quiet --time 1"}};
  for (const auto& [binary, args] : to_stdout) {
    if (!hasBinary(binary)) continue;
    r = run(binary, args, "/dev/full");
    EXPECT_EQ(r.code, kExitOutput) << binary << " " << args << ": " << r.err;
    EXPECT_NE(r.err.find("write failed"), std::string::npos) << binary << ": " << r.err;
  }
}

TEST_F(BadInputCli, AFailedRunLeavesNoStaleOutputsAndSaysWhy) {
  const std::string map = room();
  const std::string out = (dir_ / "plan").string();
  const std::string query = "--map " + map + " --start 1.5,1.5,2 --goal 8.5,1.5,2 --out " + out;
  ASSERT_EQ(run("rope_plan", query).code, 0);
  ASSERT_TRUE(fs::exists(out + "/path.csv"));
  const Result bad = run("rope_plan", query + " --delta 1e-30");
  EXPECT_EQ(bad.code, kExitBadInput);
  EXPECT_FALSE(fs::exists(out + "/path.csv"));
  const auto plan = nlohmann::json::parse(slurp(out + "/plan.json"));
  EXPECT_EQ(plan["status"], "error");
  EXPECT_EQ(plan["exit_code"], kExitBadInput);
  EXPECT_NE(plan["error"].get<std::string>().find("--delta"), std::string::npos);

  // rope_fly: an earlier run's files go, metrics.json says why this one failed.
  const std::string world = roomScenario();
  const fs::path fly = dir_ / "fly";
  fs::create_directories(fly);
  for (const char* f : {"path.csv", "trajectory.csv", "map.bt", "report.png"}) {
    std::ofstream(fly / f) << "old";
  }
  std::ofstream(fly / "metrics.json") << R"({"success": true})";
  const Result f = run("rope_fly", "--world " + world + " --dt 5 --out " + fly.string());
  EXPECT_EQ(f.code, kExitBadInput) << f.err;
  for (const char* file : {"path.csv", "trajectory.csv", "map.bt", "report.png"}) {
    EXPECT_FALSE(fs::exists(fly / file)) << file;
  }
  const auto metrics = nlohmann::json::parse(slurp(fly / "metrics.json"));
  EXPECT_FALSE(metrics["success"].get<bool>());
  EXPECT_NE(metrics["failure"].get<std::string>().find("--dt"), std::string::npos);
}

TEST_F(BadInputCli, AMapThatSawNothingIsAFailure) {
  const std::string world = roomScenario("dropout_probability: 1.0");
  const Result r = run("rope_map", "--world " + world + " --max-sweeps 3 --no-audit --out " +
                                       (dir_ / "map").string());
  EXPECT_EQ(r.code, kExitFailure) << r.err;
  EXPECT_NE(r.err.find("empty"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(slurp(dir_ / "map" / "map.json"));
  EXPECT_FALSE(j["success"].get<bool>());
  EXPECT_FALSE(fs::exists(dir_ / "map" / "map.bt"));
}

// A crawling (but in-range) speed on a long route: the mission cannot fit in the simulated-time
// cap, so it fails at once instead of simulating an hour of hover and sweeps.
TEST_F(BadInputCli, AMissionLongerThanTheCapFailsBeforeFlying) {
  std::string yaml = slurp(roomScenario());
  yaml.replace(yaml.find("  speed_mps: 2.0"), 15, "  speed_mps: 0.01");
  std::string route = "route:\n";
  for (int i = 0; i < 10; ++i) route += "  - [6, 3, 2]\n  - [2, 3, 2]\n";
  yaml.replace(yaml.find("lidar:"), 6, route + "lidar:");
  std::ofstream(dir_ / "slow.yaml") << yaml;
  const Result r = run("rope_fly", "--world " + (dir_ / "slow.yaml").string() +
                                       " --no-render --out " + (dir_ / "slow").string());
  EXPECT_EQ(r.code, kExitFailure) << r.err;
  EXPECT_NE(r.err.find("mission cap"), std::string::npos) << r.err;
  const auto m = nlohmann::json::parse(slurp(dir_ / "slow" / "metrics.json"));
  EXPECT_FALSE(m["success"].get<bool>());
  EXPECT_LT(m["flight_time_s"].get<double>(), 1.0);
}

}  // namespace
