// The stamp of a benchmark output: shell quoting that a shell reads back, and the machine fields.
#include "rope/records/run_stamp.h"

#include <gtest/gtest.h>

#include <cctype>
#include <string>

namespace {

using rope::sim::shellQuote;

// `s` has the shape of `pattern`, where '9' stands for any digit and every other character for
// itself. (Not std::regex: g++ 12 with -fsanitize=address warns inside <regex>, and the
// sanitizer build treats warnings as errors.)
bool hasShape(const std::string& s, const std::string& pattern) {
  if (s.size() != pattern.size()) return false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const bool ok = pattern[i] == '9' ? std::isdigit(static_cast<unsigned char>(s[i])) != 0
                                      : s[i] == pattern[i];
    if (!ok) return false;
  }
  return true;
}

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
  EXPECT_TRUE(hasShape(s.date_utc, "9999-99-99T99:99:99Z")) << s.date_utc;
  EXPECT_EQ(rope::sim::RunStamp::now("", {}).commit, "unknown");
}

}  // namespace
