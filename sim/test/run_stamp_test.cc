// The stamp of a benchmark output: shell quoting that a shell reads back, and the machine fields.
#include "rope/sim/run_stamp.h"

#include <gtest/gtest.h>

#include <regex>

namespace {

using rope::sim::shellQuote;

TEST(RunStamp, QuotesOnlyWhatNeedsIt) {
  EXPECT_EQ(shellQuote("--seeds"), "--seeds");
  EXPECT_EQ(shellQuote("/a/b.log"), "/a/b.log");
  EXPECT_EQ(shellQuote("0.3,0.6"), "0.3,0.6");
  EXPECT_EQ(shellQuote(""), "''");
  EXPECT_EQ(shellQuote("a b"), "'a b'");
  EXPECT_EQ(shellQuote("it's"), "'it'\\''s'");
  EXPECT_EQ(shellQuote("$HOME"), "'$HOME'");
}

TEST(RunStamp, NowFillsEveryField) {
  const auto s = rope::sim::RunStamp::now("v1-2-gabc", {"/bin/x", "--peers", ""});
  EXPECT_EQ(s.commit, "v1-2-gabc");
  EXPECT_EQ(s.command, "/bin/x --peers ''");
  EXPECT_FALSE(s.host.empty());
  EXPECT_NE(s.cpu.find("logical CPUs)"), std::string::npos) << s.cpu;
  EXPECT_TRUE(std::regex_match(s.date_utc, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")))
      << s.date_utc;
  EXPECT_EQ(rope::sim::RunStamp::now("", {}).commit, "unknown");
}

}  // namespace
