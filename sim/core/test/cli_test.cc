#include "rope/sim/core/cli.h"

#include "rope/sim/core/atomic_file.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/core/limits.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <new>
#include <vector>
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

TEST(RunMain, OutputErrorsJobFailuresAndTheFailureWriter) {
  EXPECT_EQ(runMain("t", []() -> int { throw OutputError("m.json", "No space left on device"); }),
            kExitOutput);
  EXPECT_EQ(runMain("t", []() -> int { throw JobFailure("the map is empty"); }), kExitFailure);
  EXPECT_EQ(runMain("t", []() -> int { throw JobFailure("no path", kExitNoPath); }), kExitNoPath);
  std::string seen;
  int seen_code = 0;
  const int code = runMain(
      "t", []() -> int { throw InputError("", "--delta", "1e-30", "must be in [0.0001, 100] m"); },
      [&](const std::string& message, int c) {
        seen = message;
        seen_code = c;
      });
  EXPECT_EQ(code, kExitBadInput);
  EXPECT_EQ(seen_code, kExitBadInput);
  EXPECT_EQ(seen, "--delta: must be in [0.0001, 100] m (got '1e-30')");
  // What the failure writer throws does not change the code.
  EXPECT_EQ(runMain(
                "t", []() -> int { throw JobFailure("x"); },
                [](const std::string&, int) { throw OutputError("m.json", "disk full"); }),
            kExitFailure);
}

TEST(RunMain, OutOfMemoryNamesWhatWasBeingLoaded) {
  ::testing::internal::CaptureStderr();
  const int code = runMain("t", []() -> int {
    const Activity outer("running");
    const Activity loading("loading the mesh huge.ply");
    throw std::bad_alloc();
  });
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, kExitInternal);
  EXPECT_EQ(err, "t: error: out of memory while loading the mesh huge.ply\n");
}

TEST(Range, ChecksAndQuotesTheTextAsWritten) {
  EXPECT_EQ(limits::kDelta_m.text(), "[0.0001, 100] m");
  EXPECT_EQ(limits::kTimeLimit_s.text(), "(0, 1e+06] s");
  EXPECT_TRUE(limits::kDelta_m.contains(1e-4));
  EXPECT_TRUE(limits::kDelta_m.contains(1e-3));
  EXPECT_FALSE(limits::kDelta_m.contains(1e-30));
  EXPECT_FALSE(limits::kTimeLimit_s.contains(0.0));
  EXPECT_FALSE(limits::kTimeLimit_s.contains(1e10));
  EXPECT_FALSE(limits::kMapResolution_m.contains(1e300));
  EXPECT_FALSE(limits::kMapResolution_m.contains(1e-6));
  EXPECT_FALSE(limits::kSpeed_mps.contains(1e-9));
  EXPECT_FALSE(limits::kDelta_m.contains(std::nan("")));
  try {
    checkRange(limits::kDelta_m, 1e-30, "1e-30", "", "--delta");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--delta: must be in [0.0001, 100] m (got '1e-30')");
  }
  EXPECT_NO_THROW(checkRange(limits::kDelta_m, 0.6, "0.6", "", "--delta"));
}

TEST(ExitCodesHelp, ListsEveryCode) {
  const std::string help = exitCodesHelp();
  for (const int code : {kExitOk, kExitFailure, kExitUsage, kExitBadInput, kExitInvalidStart,
                         kExitInvalidGoal, kExitNoPath, kExitOutput, kExitInternal}) {
    EXPECT_NE(help.find(std::to_string(code) + " "), std::string::npos) << code;
  }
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
