// Outputs whole or not at all: the temporary, the checks, the rename, /dev/full, stale outputs.
#include "rope/sim/core/atomic_file.h"
#include "rope/sim/testing/run_and_read.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace rope::sim {
namespace {

using test::slurp;

namespace fs = std::filesystem;

fs::path freshDir() {
  const fs::path d =
      fs::path(::testing::TempDir()) /
      ("atomic_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Nothing but the expected files: no temporary is left behind.
std::size_t entries(const fs::path& d) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++n;
  return n;
}

TEST(AtomicFile, WritesWholeAndReplaces) {
  const fs::path d = freshDir();
  const std::string p = (d / "a.json").string();
  writeFileAtomically(p, [](std::ostream& out) { out << "first\n"; });
  EXPECT_EQ(slurp(p), "first\n");
  writeFileAtomically(p, [](std::ostream& out) { out << "second\n"; });
  EXPECT_EQ(slurp(p), "second\n");
  EXPECT_EQ(entries(d), 1u);
}

TEST(AtomicFile, AFailedWriterLeavesTheOldFileAndNoTemporary) {
  const fs::path d = freshDir();
  const std::string p = (d / "a.csv").string();
  writeFileAtomically(p, [](std::ostream& out) { out << "old\n"; });
  EXPECT_THROW(writeFileAtomically(p,
                                   [](std::ostream& out) {
                                     out << "half";
                                     throw std::runtime_error("writer failed");
                                   }),
               std::runtime_error);
  EXPECT_EQ(slurp(p), "old\n");
  EXPECT_EQ(entries(d), 1u);
}

TEST(AtomicFile, DevFullThroughASymlinkIsAnOutputError) {
  const fs::path d = freshDir();
  fs::create_symlink("/dev/full", d / "metrics.json");
  try {
    writeFileAtomically((d / "metrics.json").string(),
                        [](std::ostream& out) { out << std::string(1 << 16, 'x'); });
    FAIL() << "a write into /dev/full succeeded";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("metrics.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No space left"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_symlink(d / "metrics.json"));  // the user's link stays
  EXPECT_EQ(entries(d), 1u);
  // A library writing by name (PCL, libpng) goes through the same checks.
  EXPECT_THROW(writeFileAtomicallyByName((d / "metrics.json").string(),
                                         [](const std::string& temp) {
                                           std::ofstream(temp) << "x";
                                           return true;
                                         }),
               OutputError);
}

TEST(AtomicFile, ASymlinkToAFileReplacesTheTarget) {
  const fs::path d = freshDir();
  std::ofstream(d / "real.txt") << "old";
  fs::create_symlink(d / "real.txt", d / "link.txt");
  writeFileAtomically((d / "link.txt").string(), [](std::ostream& out) { out << "new"; });
  EXPECT_TRUE(fs::is_symlink(d / "link.txt"));
  EXPECT_EQ(slurp(d / "real.txt"), "new");
}

TEST(AtomicFile, MissingFolderAndDirectoryAreOutputErrors) {
  const fs::path d = freshDir();
  EXPECT_THROW(writeFileAtomically((d / "no" / "x.txt").string(), [](std::ostream&) {}),
               OutputError);
  EXPECT_THROW(writeFileAtomically(d.string(), [](std::ostream&) {}), OutputError);
  EXPECT_THROW(
      writeFileAtomicallyByName((d / "y.txt").string(), [](const std::string&) { return false; }),
      OutputError);
  EXPECT_EQ(entries(d), 0u);
}

// /dev/null is not a regular file: the bytes go to a temporary outside /dev, are copied into the
// device, and the temporary goes; the device itself is never renamed over.
TEST(AtomicFile, DevNullIsWrittenStraightThrough) {
  std::string temp;
  {
    AtomicFile file("/dev/null");
    temp = file.tempPath();
    file.stream() << "fine";
    EXPECT_TRUE(fs::is_regular_file(temp));
    EXPECT_NO_THROW(file.commit());
  }
  EXPECT_NE(fs::path(temp).parent_path(), fs::path("/dev"));
  EXPECT_FALSE(fs::exists(temp));
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  EXPECT_NO_THROW(writeFileAtomically("/dev/null", [](std::ostream& out) { out << "fine"; }));
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

TEST(RemoveStaleOutputs, RemovesFilesKeepsLinksAndMissingIsFine) {
  const fs::path d = freshDir();
  std::ofstream(d / "path.csv") << "x";
  fs::create_symlink("/dev/full", d / "plan.json");
  removeStaleOutputs(d, {"path.csv", "plan.json", "absent.csv"});
  EXPECT_FALSE(fs::exists(d / "path.csv"));
  EXPECT_TRUE(fs::is_symlink(d / "plan.json"));
}

}  // namespace
}  // namespace rope::sim
