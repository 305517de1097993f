#include "rope/sim/cli.h"

#include "rope/sim/errors.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace rope::sim {
namespace {

TEST(ParseVec3, ReadsThreeNumbers) {
  const Eigen::Vector3d v = parseVec3("1.5,-2,3e1", "--start");
  EXPECT_DOUBLE_EQ(v.x(), 1.5);
  EXPECT_DOUBLE_EQ(v.y(), -2.0);
  EXPECT_DOUBLE_EQ(v.z(), 30.0);
}

TEST(ParseVec3, RejectsBadTextNamingTheFlag) {
  for (const char* bad : {"1,2", "1,2,3,4", "a,b,c", "1,,3", "1,2,3,", "nan,0,0", "1,2,inf", ""}) {
    try {
      (void)parseVec3(bad, "--start");
      FAIL() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "--start") << bad;
      EXPECT_NE(std::string(e.what()).find("--start"), std::string::npos) << e.what();
    }
  }
}

TEST(ParseDoubles, AcceptsARange) {
  EXPECT_EQ(parseDoubles("1,2,3", "--pose", 3, 4).size(), 3u);
  EXPECT_EQ(parseDoubles("1,2,3,90", "--pose", 3, 4).size(), 4u);
  EXPECT_THROW((void)parseDoubles("1,2,3,4,5", "--pose", 3, 4), InputError);
}

TEST(RunMain, MapsExceptionsToExitCodes) {
  EXPECT_EQ(runMain("t", [] { return 0; }), kExitOk);
  EXPECT_EQ(runMain("t", []() -> int { throw InputError("f.yaml", "home", "x", "bad"); }),
            kExitBadInput);
  EXPECT_EQ(runMain("t", []() -> int { throw std::runtime_error("boom"); }), kExitInternal);
}

TEST(CreateOutputDir, CreatesParentsAndNamesTheFlagOnFailure) {
  const std::filesystem::path base = std::filesystem::current_path() / "create_output_dir";
  std::filesystem::remove_all(base);
  createOutputDir((base / "a" / "b").string());
  EXPECT_TRUE(std::filesystem::is_directory(base / "a" / "b"));
  createOutputDir((base / "a" / "b").string());  // already there: fine
  std::ofstream(base / "file") << "x";
  try {
    createOutputDir((base / "file" / "sub").string(), "--out");
    FAIL() << "created a directory under a file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--out");
  }
}

TEST(InputError, MessageNamesFileFieldAndValue) {
  const InputError e("w.yaml", "uav.radius_m", "-1", "must be positive");
  EXPECT_STREQ(e.what(), "w.yaml: uav.radius_m: must be positive (got '-1')");
}

}  // namespace
}  // namespace rope::sim
