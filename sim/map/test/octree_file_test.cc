// .bt files read without trusting them: header, truncation, depth, node count, caps, and no
// OctoMap chatter on stderr.
#include "rope/sim/map/octree_file.h"

#include "rope/sim/core/errors.h"
#include "rope/sim/map/planning_map.h"
#include "rope/sim/testing/run_and_read.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace rope::sim {
namespace {

using test::slurp;

namespace fs = std::filesystem;

std::string path(const std::string& name) {
  return (fs::path(::testing::TempDir()) / name).string();
}

void write(const std::string& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

std::string goodTree(const std::string& name) {
  octomap::OcTree tree(0.2);
  for (double x = 0.1; x < 3.0; x += 0.2) {
    for (double y = 0.1; y < 2.0; y += 0.2) tree.updateNode(x, y, 0.1, x > 1.5, true);
  }
  tree.updateInnerOccupancy();
  const std::string p = path(name);
  EXPECT_TRUE(tree.writeBinaryConst(p));
  return p;
}

// Replaces the first `from` in the file's text by `to`.
std::string edited(const std::string& src, const std::string& name, const std::string& from,
                   const std::string& to) {
  std::string bytes = slurp(src);
  const auto at = bytes.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  bytes.replace(at, from.size(), to);
  const std::string p = path(name);
  write(p, bytes);
  return p;
}

// Reads `p`, expecting an InputError whose message holds `needle` and nothing on stderr.
void expectRejected(const std::string& p, const std::string& needle) {
  ::testing::internal::CaptureStderr();
  try {
    (void)readOcTreeFile(p);
    ADD_FAILURE() << p << " was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << p;
}

TEST(ReadOcTreeFile, ReadsWhatOctoMapWrote) {
  const std::string p = goodTree("good.bt");
  octomap::OcTree reference(0.1);
  ASSERT_TRUE(reference.readBinary(p));
  const auto tree = readOcTreeFile(p);
  EXPECT_EQ(tree->size(), reference.size());
  EXPECT_DOUBLE_EQ(tree->getResolution(), 0.2);
  EXPECT_EQ(tree->getNumLeafNodes(), reference.getNumLeafNodes());
}

TEST(ReadOcTreeFile, RejectsDamagedFilesWithoutOctoMapsStderr) {
  const std::string good = goodTree("src.bt");
  const std::string bytes = slurp(good);
  write(path("magic.bt"), "# not an octomap\nid OcTree\n");
  expectRejected(path("magic.bt"), "first line");
  write(path("truncated.bt"), bytes.substr(0, bytes.size() - 7));
  expectRejected(path("truncated.bt"), "truncated");
  write(path("header_only.bt"), bytes.substr(0, bytes.find("data\n")));
  expectRejected(path("header_only.bt"), "data");
  expectRejected(edited(good, "res_huge.bt", "res 0.2", "res 1e300"), "'1e300'");
  expectRejected(edited(good, "res_tiny.bt", "res 0.2", "res 1e-6"), "res");
  expectRejected(edited(good, "res_nan.bt", "res 0.2", "res nan"), "res");
  expectRejected(edited(good, "id.bt", "id OcTree", "id ColorOcTree"), "ColorOcTree");
  expectRejected(edited(good, "size_neg.bt", "size ", "size -"), "size");
  expectRejected(edited(good, "size_big.bt", "size ", "size 9999999999"), "limit");
  expectRejected(edited(good, "size_off.bt", "size ", "size 1"), "nodes");
  expectRejected(edited(good, "unknown_key.bt", "res 0.2", "resolution 0.2"), "header");
  // A chain of inner nodes 20 levels deep: OctoMap's reader would build it below its leaf level.
  std::string deep = "# Octomap OcTree binary file\nid OcTree\nsize 41\nres 0.1\ndata\n";
  for (int i = 0; i < 20; ++i) deep += std::string("\x03\x00", 2);
  write(path("deep.bt"), deep);
  expectRejected(path("deep.bt"), "16 levels");
  expectRejected(path("missing.bt"), "no such");
}

// Two voxels 200 m apart at 0.2 m: a file of a few hundred bytes whose bounding box is 10^9
// planning-map cells (5 GB). Rejected before allocating, naming the file and the limit.
TEST(ReadOcTreeFile, ASmallFileCannotAskForAHugePlanningMap) {
  // Two voxels 200 m apart: the sparse planning map stores two blocks and a small block table,
  // where a dense grid would need 10^9 cells.
  {
    octomap::OcTree tree(0.2);
    tree.updateNode(0.1, 0.1, 0.1, true, true);
    tree.updateNode(200.1, 200.1, 200.1, true, true);
    tree.updateInnerOccupancy();
    const std::string p = path("far_apart.bt");
    ASSERT_TRUE(tree.writeBinaryConst(p));
    const auto map = PlanningMap::load(p, PlanningMapOptions{});
    EXPECT_LT(map->stats().bytes, std::size_t{64} << 20);
  }
  // Two voxels at opposite ends of OctoMap's key space (13 km apart): a block table of 7e10
  // entries is refused before anything is allocated.
  octomap::OcTree tree(0.2);
  tree.updateNode(-6500.1, -6500.1, -6500.1, true, true);
  tree.updateNode(6500.1, 6500.1, 6500.1, true, true);
  tree.updateInnerOccupancy();
  const std::string p = path("far_apart.bt");
  ASSERT_TRUE(tree.writeBinaryConst(p));
  EXPECT_LT(fs::file_size(p), 400u);
  try {
    (void)PlanningMap::load(p, PlanningMapOptions{});
    FAIL() << "a 7e10-entry block table was built";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(p), std::string::npos) << what;
    EXPECT_NE(what.find("limit"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace rope::sim
