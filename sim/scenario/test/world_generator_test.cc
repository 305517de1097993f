#include "rope/sim/scenario/world_generator.h"

#include "rope/sim/core/errors.h"
#include "rope/sim/mesh/mesh.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include <sys/wait.h>

namespace rope::sim {
namespace {

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::string committed(const std::string& name) {
  return std::string(ROPE_SOURCE_DIR) + "/meshes/" + name + ".ply";
}

class Generator : public ::testing::TestWithParam<std::string> {};

// Every committed mesh is what the generator makes from its name and seed 1, byte for byte.
TEST_P(Generator, RegeneratesTheCommittedMeshByteForByte) {
  const std::string& name = GetParam();
  const TriangleMesh mesh = generateWorld(name, 1);
  const std::string out = name + ".ply";
  savePly(mesh, out);
  const std::string want = readBytes(committed(name));
  ASSERT_FALSE(want.empty()) << committed(name);
  EXPECT_TRUE(readBytes(out) == want)
      << name << ": regenerated " << out << " differs from " << committed(name)
      << " (rerun rope_world --env " << name << " --seed 1 --out meshes/" << name << ".ply)";
  EXPECT_TRUE(analyseTopology(mesh).closed());
  EXPECT_GT(enclosedVolume_m3(mesh), 0.0);
  EXPECT_LT(want.size(), 5U * 1024U * 1024U);
}

INSTANTIATE_TEST_SUITE_P(Catalogue, Generator,
                         ::testing::Values("env1", "env2", "env3", "stope-depth-30",
                                           "stope-depth-60", "stope-depth-120", "stope-depth-200"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (auto& c : n) {
                             if (c == '-') c = '_';
                           }
                           return n;
                         });

TEST(WorldGenerator, CatalogueListsEveryWorld) {
  ASSERT_EQ(worldCatalogue().size(), 7U);
  EXPECT_EQ(worldCatalogue().front().name, "env1");
  for (const auto& w : worldCatalogue()) {
    EXPECT_FALSE(w.description.empty());
    EXPECT_GT(w.default_resolution_m, 0.0);
  }
}

TEST(WorldGenerator, SeedChangesTheWallsNotTheShape) {
  const TriangleMesh a = generateWorld("env3", 1, 0.4);
  const TriangleMesh b = generateWorld("env3", 2, 0.4);
  const TriangleMesh a2 = generateWorld("env3", 1, 0.4);
  EXPECT_EQ(a.vertices, a2.vertices);
  EXPECT_NE(a.vertices, b.vertices);
  EXPECT_NEAR(enclosedVolume_m3(a), enclosedVolume_m3(b), 0.02 * enclosedVolume_m3(a));
  EXPECT_TRUE(analyseTopology(b).closed());
}

TEST(WorldGenerator, ResolutionControlsTheTriangleCount) {
  const TriangleMesh coarse = generateWorld("env2", 1, 0.5);
  const TriangleMesh fine = generateWorld("env2", 1, 0.35);
  EXPECT_TRUE(analyseTopology(coarse).closed());
  EXPECT_TRUE(analyseTopology(fine).closed());
  EXPECT_GT(fine.triangles.size(), coarse.triangles.size() * 3 / 2);
}

TEST(WorldGenerator, BadInput) {
  try {
    (void)generateWorld("env9", 1);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "env");
    EXPECT_NE(std::string(e.what()).find("env9"), std::string::npos);
  }
  for (double r : {-1.0, 0.01, 5.0, std::nan("")}) {
    try {
      (void)generateWorld("env1", 1, r);
      ADD_FAILURE() << r;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "resolution");
    }
  }
}

int run(const std::string& args) {
  const std::string cmd =
      std::string(ROPE_BINARY_DIR) + "/bin/rope_world " + args + " > out.txt 2> err.txt";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(RopeWorldBinary, WritesTheCommittedBytesAndReportsErrors) {
  ASSERT_EQ(run("--env env3 --seed 1 --out env3_cli.ply"), 0) << readBytes("err.txt");
  EXPECT_TRUE(readBytes("env3_cli.ply") == readBytes(committed("env3")));
  EXPECT_NE(readBytes("out.txt").find("triangles: "), std::string::npos);
  EXPECT_EQ(run("--list"), 0);
  EXPECT_NE(readBytes("out.txt").find("stope-depth-200"), std::string::npos);
  EXPECT_EQ(run("--help"), 0);
  EXPECT_EQ(run("--env nowhere --out x.ply"), 3);
  EXPECT_NE(readBytes("err.txt").find("rope_world: error: env: unknown world"), std::string::npos)
      << readBytes("err.txt");
  EXPECT_EQ(run("--env env1 --resolution 0 --out no_such_dir/x.ply"), 3);
  EXPECT_NE(readBytes("err.txt").find("no_such_dir/x.ply"), std::string::npos);
  EXPECT_EQ(run("--env env1"), 3);  // no --out
  EXPECT_NE(run("--env env1 --out x.ply --seed minus"), 0);
}

}  // namespace
}  // namespace rope::sim
