// The perception binaries on good and bad input: one clear line on stderr and the bad-input exit
// code for each kind of bad input; the promised files otherwise.
#include "rope/sim/core/cli.h"
#include "rope/sim/mesh/mesh_world.h"
#include "rope/sim/scenario/scenario.h"
#include "rope/sim/testing/run_and_read.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace rope::sim {
namespace {

const std::string kBin = std::string(ROPE_BINARY_DIR) + "/bin/";
const std::string kEnv2 = std::string(ROPE_SOURCE_DIR) + "/worlds/env2.yaml";

struct Outcome {
  int code = -1;
  std::string err;
};

Outcome run(const std::string& args, const std::string& tag) {
  const std::string err_file = tag + ".stderr";
  Outcome r;
  r.code = test::run(args + " > " + tag + ".stdout 2> " + err_file);
  r.err = test::slurp(err_file);
  return r;
}

void expectBadInput(const Outcome& r, const std::string& mention) {
  EXPECT_EQ(r.code, kExitBadInput) << r.err;
  // One line: "<prog>: error: ..." naming what was wrong.
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  EXPECT_NE(r.err.find(": error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(mention), std::string::npos) << r.err;
}

// env2.yaml with one line replaced, the mesh path made absolute.
std::string scenarioWith(const std::string& name, const std::string& key, const std::string& line) {
  std::ifstream in(kEnv2);
  std::ofstream out(name);
  std::string l;
  while (std::getline(in, l)) {
    if (l.rfind("mesh:", 0) == 0) l = "mesh: " + std::string(ROPE_SOURCE_DIR) + "/meshes/env2.ply";
    const std::size_t start = l.find_first_not_of(' ');
    if (!key.empty() && start != std::string::npos && l.compare(start, key.size(), key) == 0)
      l = line;
    out << l << '\n';
  }
  return name;
}

TEST(PerceptionCli, ScanWritesACloud) {
  const Outcome r =
      run(kBin + "rope_scan --world " + kEnv2 + " --lidar vlp-16 --out scan_ok", "scan_ok");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::file_size("scan_ok/scan.pcd") > 1000);
  std::ifstream out("scan_ok.stdout");
  std::stringstream ss;
  ss << out.rdbuf();
  EXPECT_NE(ss.str().find("rays: 28800"), std::string::npos) << ss.str();
  EXPECT_NE(ss.str().find("rays_per_s: "), std::string::npos);
}

TEST(PerceptionCli, ScanRejectsBadInput) {
  expectBadInput(run(kBin + "rope_scan --world missing.yaml --out x", "missing_world"),
                 "missing.yaml");
  expectBadInput(run(kBin + "rope_scan --world " + kEnv2 + " --lidar hdl-64 --out x", "preset"),
                 "hdl-64");
  expectBadInput(run(kBin + "rope_scan --world " + kEnv2 + " --pose 1000,0,0 --out x", "outside"),
                 "--pose");
  const MeshWorld world = MeshWorld::load(std::string(ROPE_SOURCE_DIR) + "/meshes/env2.ply");
  const Eigen::Vector3d rock = world.bounds().min() + Eigen::Vector3d(0.3, 0.3, 0.3);
  ASSERT_FALSE(world.inFreeSpace(rock));
  std::ostringstream pose;
  pose << rock.x() << ',' << rock.y() << ',' << rock.z();
  const Outcome in_rock =
      run(kBin + "rope_scan --world " + kEnv2 + " --pose " + pose.str() + " --out x", "in_rock");
  expectBadInput(in_rock, "rock");
  expectBadInput(run(kBin + "rope_scan --world " + kEnv2 + " --pose 1,nan,2 --out x", "nan"),
                 "--pose");
  const std::string no_mesh = scenarioWith("no_mesh.yaml", "mesh:", "mesh: gone.ply");
  expectBadInput(run(kBin + "rope_scan --world " + no_mesh + " --out x", "no_mesh"), "gone.ply");
}

TEST(PerceptionCli, MapRejectsBadInput) {
  const std::string zero = scenarioWith("zero_res.yaml", "resolution_m", "  resolution_m: 0");
  expectBadInput(run(kBin + "rope_map --world " + zero + " --out x", "zero_res"), "resolution_m");
  const std::string preset = scenarioWith("bad_preset.yaml", "preset:", "  preset: os9");
  expectBadInput(run(kBin + "rope_map --world " + preset + " --out x", "bad_preset"), "os9");
  expectBadInput(run(kBin + "rope_map --world missing.yaml --out x", "map_missing"),
                 "missing.yaml");
}

TEST(PerceptionCli, MapWritesMapCloudAndJson) {
  const Outcome r = run(
      kBin + "rope_map --world " + kEnv2 + " --out map_ok --max-sweeps 6 --surface-samples 2000",
      "map_ok");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(std::filesystem::file_size("map_ok/map.bt"), 1000u);
  EXPECT_GT(std::filesystem::file_size("map_ok/cloud.pcd"), 1000u);
  std::ifstream in("map_ok/map.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* key : {"resolution_m", "occupied_m3", "free_m3", "unknown_m3",
                          "surface_coverage", "sweeps", "sim_time_s", "wall_time_s"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["sweeps"].get<int>(), 6);
  EXPECT_DOUBLE_EQ(j["resolution_m"].get<double>(), 0.2);
  EXPECT_GT(j["free_m3"].get<double>(), 100.0);
}

}  // namespace
}  // namespace rope::sim
