// runIsolated: what a child process returns, how it ends, and the time limit.
#include "../src/isolated_call.h"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

namespace rope::sim::detail {
namespace {

using Status = IsolatedResult::Status;

TEST(RunIsolated, ReturnsTheBytesWholeEvenBeyondAPipeBuffer) {
  // 8 MB: far more than a pipe holds, so the parent must drain while the child writes.
  const IsolatedResult r = runIsolated(
      [] {
        std::string s(8U << 20, '\0');
        for (std::size_t i = 0; i < s.size(); ++i) s[i] = static_cast<char>(i * 7 + 3);
        return s;
      },
      60.0);
  ASSERT_EQ(r.status, Status::kDone);
  ASSERT_EQ(r.output.size(), 8U << 20);
  bool same = true;
  for (std::size_t i = 0; i < r.output.size(); ++i) {
    same = same && r.output[i] == static_cast<char>(i * 7 + 3);
  }
  EXPECT_TRUE(same);
}

TEST(RunIsolated, ASignalInTheChildIsReportedNotRaised) {
  const IsolatedResult r = runIsolated(
      [] {
        std::fputs("first words\nlast words\n", stderr);
        std::abort();
        return std::string();
      },
      60.0);
  EXPECT_EQ(r.status, Status::kSignal);
  EXPECT_EQ(r.signal, SIGABRT);
  EXPECT_EQ(r.stderr_tail, "last words");
}

TEST(RunIsolated, AnExceptionOrExitBeforeTheEndIsAnExit) {
  const IsolatedResult thrown =
      runIsolated([]() -> std::string { throw std::runtime_error("no"); }, 60.0);
  EXPECT_EQ(thrown.status, Status::kExit);
  EXPECT_EQ(thrown.exit_code, 70);
  const IsolatedResult exited = runIsolated([]() -> std::string { std::_Exit(5); }, 60.0);
  EXPECT_EQ(exited.status, Status::kExit);
  EXPECT_EQ(exited.exit_code, 5);
}

TEST(RunIsolated, AHangIsStoppedAtTheTimeLimit) {
  const IsolatedResult r = runIsolated(
      [] {
        for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
        return std::string();
      },
      0.3);
  EXPECT_EQ(r.status, Status::kTimeout);
}

}  // namespace
}  // namespace rope::sim::detail
