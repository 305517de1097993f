#pragma once
// Runs a piece of work in a forked child process, so that a crash, an abort or a hang inside a
// third-party parser (assimp on a malformed mesh file) becomes an outcome the caller can report,
// not the end of rope. Internal to sim/.

#include <functional>
#include <string>

namespace rope::sim::detail {

/// What became of the work run by runIsolated.
struct IsolatedResult {
  enum class Status {
    kDone,       ///< the child ran `work` to its end; `output` is what it returned
    kNoProcess,  ///< fork or pipe failed; `work` did not run
    kSignal,     ///< the child was ended by signal `signal` (SIGSEGV, SIGABRT, ...)
    kExit,       ///< the child exited with `exit_code` before `work` returned
    kTimeout,    ///< the child ran longer than the time limit and was killed
  };
  Status status = Status::kNoProcess;
  std::string output;       ///< the bytes `work` returned (kDone only)
  int signal = 0;           ///< kSignal
  int exit_code = 0;        ///< kExit
  std::string stderr_tail;  ///< the last line the child wrote to stderr (its own last words)
};

/// Runs `work` in a child process (fork, no exec) and hands its returned bytes back through a
/// pipe. The child writes nothing else anywhere: its stderr is captured, its exit skips atexit
/// handlers and destructors. `work` must catch its own exceptions (one that escapes ends the
/// child with exit code 70). The caller's process is never touched by what happens in the child.
/// @param timeout_s wall-clock limit; the child is killed (SIGKILL) when it passes.
IsolatedResult runIsolated(const std::function<std::string()>& work, double timeout_s);

}  // namespace rope::sim::detail
