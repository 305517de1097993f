// loadMesh on damaged files: every one is an InputError naming the file, never a crash.
#include "rope/sim/mesh/mesh.h"

#include "rope/sim/core/errors.h"
#include "rope/sim/core/limits.h"
#include "rope/sim/testing/run_and_read.h"

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace rope::sim {
namespace {

using test::slurp;

namespace fs = std::filesystem;

std::string write(const std::string& name, const std::string& bytes) {
  const std::string p = (fs::path(::testing::TempDir()) / name).string();
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

// Byte offsets in meshes/env2.ply's face list (41660 vertices, 83316 faces) whose byte, XORed with
// 0xFF, crashed every mesh-loading binary with SIGSEGV inside assimp's post-processing before the
// loader validated the data structure (16 of the crashing mutants).
constexpr std::array<std::size_t, 16> kCrashingFlips = {
    1473757, 1230937, 1485158, 851311, 1337274, 773148, 1387327, 926117,
    1115516, 947108,  1278717, 908030, 507041,  728418, 1016191, 1124030};

TEST(LoadMesh, ByteFlippedFaceListsAreInputErrors) {
  const std::string original = slurp(std::string(ROPE_SOURCE_DIR) + "/meshes/env2.ply");
  const std::size_t face_list = original.find("end_header\n") + 11 + 41660 * 12;
  ASSERT_EQ(original.size(), face_list + 83316 * 13);
  for (const std::size_t at : kCrashingFlips) {
    ASSERT_GE(at, face_list);
    std::string bytes = original;
    bytes[at] = static_cast<char>(bytes[at] ^ 0xFF);
    const std::string p = write("env2_flip_" + std::to_string(at) + ".ply", bytes);
    try {
      (void)loadMesh(p);
      ADD_FAILURE() << "flip at " << at << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
    }
  }
}

TEST(LoadMesh, DamagedHeadersAreInputErrors) {
  const std::string ply = slurp(std::string(ROPE_SOURCE_DIR) + "/meshes/env2.ply");
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string b = ply;
    b.replace(b.find(from), from.size(), to);
    return b;
  };
  // Counts that promise more than the file holds, or absurd amounts.
  for (const auto& [name, bytes] :
       {std::pair{"faces_more.ply", replaced("element face 83316", "element face 99999999")},
        std::pair{"verts_more.ply", replaced("element vertex 41660", "element vertex 4000000000")},
        std::pair{"truncated.ply", ply.substr(0, ply.size() / 2)},
        std::pair{"header_only.ply", ply.substr(0, ply.find("end_header") + 11)}}) {
    const std::string p = write(name, bytes);
    EXPECT_THROW((void)loadMesh(p), InputError) << name;
  }
  // assimp would size its arrays from the promised count first (30 s and 1.5 GB for this one).
  try {
    (void)loadMesh(
        write("faces_more.ply", replaced("element face 83316", "element face 99999999")));
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("element face"), std::string::npos) << e.what();
  }
}

TEST(LoadMesh, ObjIndexOutOfRangeIsAnInputError) {
  const std::string p = write("bad_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n");
  EXPECT_THROW((void)loadMesh(p), InputError);
}

}  // namespace
}  // namespace rope::sim

namespace rope::sim {
namespace {

// The inputs the fuzzers found to crash or hang assimp: each is now one InputError, at once.
TEST(LoadMesh, FuzzerRegressionsAreInputErrors) {
  const std::string dir = std::string(ROPE_SOURCE_DIR) + "/fuzz/regressions/fuzz_mesh_ply/";
  for (const char* name : {"face_index_out_of_range.ply", "assimp_triangulate_assert.ply",
                           "assimp_hang_malformed_header.ply", "assimp_hang_end_header_run_on.ply",
                           "assimp_hang_first_line.ply", "assimp_abort_triangulate_ascii.ply"}) {
    EXPECT_THROW((void)loadMesh(dir + name), InputError) << name;
  }
  try {
    (void)loadMesh(dir + "assimp_hang_end_header_run_on.ply");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("end_header"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rope::sim

namespace rope::sim {
namespace {

// assimp aborts (ai_assert) on this file inside its TriangulateProcess: the import runs in a child
// process, so rope reports it as one InputError naming the file and the signal, and goes on.
TEST(LoadMesh, ImporterAbortIsAnInputError) {
  const std::string path = std::string(ROPE_SOURCE_DIR) +
                           "/fuzz/regressions/fuzz_mesh_ply/assimp_abort_triangulate_ascii.ply";
  try {
    (void)loadMesh(path);
    FAIL() << "loaded a file that assimp aborts on";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(what.find("crashed on this file with SIGABRT"), std::string::npos) << what;
  }
  // The process is intact afterwards: a good mesh still loads.
  const TriangleMesh env2 = loadMesh(std::string(ROPE_SOURCE_DIR) + "/meshes/env2.ply");
  EXPECT_GT(env2.triangles.size(), 1000U);
}

}  // namespace
}  // namespace rope::sim
