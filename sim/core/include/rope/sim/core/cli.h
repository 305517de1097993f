#pragma once
/// @file
/// Small pieces shared by the rope_* binaries: exit codes, parsing of "x,y,z" flags, a top-level
/// error handler and a terminal progress line.

#include <Eigen/Core>

#include <chrono>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace rope::sim {

/// Exit codes of the rope_* binaries. Each failure kind has its own code so scripts can tell them
/// apart.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,       ///< the job ran but its result is a failure (e.g. a flight with contact)
  kExitUsage = 2,         ///< bad command line
  kExitBadInput = 3,      ///< unreadable or invalid input file or value
  kExitInvalidStart = 4,  ///< start in collision or outside the map
  kExitInvalidGoal = 5,   ///< goal in collision or outside the map
  kExitNoPath = 6,        ///< no path before the deadline
  kExitOutput = 7,        ///< an output file could not be written (disk full, no permission, ...)
  kExitInternal = 70,     ///< unexpected internal error
};

/// Parses "a,b,c,..." into doubles. Throws InputError naming `flag` when the text is not
/// between min_count and max_count finite numbers.
std::vector<double> parseDoubles(const std::string& text, const std::string& flag,
                                 std::size_t min_count, std::size_t max_count);

/// Parses "x,y,z" (metres). Throws InputError naming `flag` on anything else, NaN included.
Eigen::Vector3d parseVec3(const std::string& text, const std::string& flag);

/// Creates the output directory `dir` (and its parents) if needed.
/// @throws InputError naming `flag` when it cannot be created or is not a directory.
void createOutputDir(const std::string& dir, const std::string& flag = "--out");

/// The job ran but its result is a failure (e.g. an empty map): runMain prints what() and returns
/// exit_code().
class JobFailure : public std::runtime_error {
 public:
  explicit JobFailure(const std::string& what, int exit_code = kExitFailure)
      : std::runtime_error(what), exit_code_(exit_code) {}
  [[nodiscard]] int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

/// The exit codes as a few lines for the end of every binary's --help.
[[nodiscard]] std::string exitCodesHelp();

/// Called by runMain after a failure, with the one-line message and the exit code, so that a
/// binary can leave a metrics.json / plan.json saying why. It should do nothing until the output
/// folder exists; what it throws is reported on a line of its own and does not change the code.
using FailureWriter = std::function<void(const std::string& message, int exit_code)>;

/// Runs a binary's body and prints every failure as one line "<prog>: error: <what>":
/// InputError returns kExitBadInput, JobFailure its code, OutputError (atomic_file.h) kExitOutput, std::bad_alloc
/// "out of memory while <Activity::current()>" and kExitInternal, any other exception
/// kExitInternal. `on_failure`, when set, is then called (see FailureWriter).
int runMain(const std::string& prog, const std::function<int()>& body,
            const FailureWriter& on_failure = {});

/// Names what the binary is doing ("loading the mesh x.ply") while it lives, for runMain's
/// out-of-memory line. Nests: the innermost one is reported. One per thread.
class Activity {
 public:
  explicit Activity(std::string what);
  Activity(const Activity&) = delete;
  Activity& operator=(const Activity&) = delete;
  ~Activity();
  /// The innermost live activity's text, or the innermost one an exception is unwinding through
  /// (runMain catches after the unwinding), or "running" when there is none.
  [[nodiscard]] static std::string current();

 private:
  std::string what_;
  const Activity* outer_;
  int uncaught_;
};

/// What a progress line says at one update (what Progress::Sink is given).
struct ProgressReport {
  double fraction = 0.0;   ///< of the total, never less than at the previous update
  double elapsed_s = 0.0;  ///< wall time since the Progress was made
  double left_s = -1.0;    ///< wall time left, estimated from the pace so far; < 0: not known yet
  std::string line;        ///< the text written
};

/// A progress line for long runs: rewritten in place on a terminal, a line per 10% otherwise.
/// Writes to stderr, so stdout stays clean for figures. The fraction only moves forward (an
/// update below the last one reports the last one), and once it has moved (and a second has
/// passed) the line says about how much wall time is left (elapsed x (1 - fraction) / fraction).
class Progress {
 public:
  /// Sees every update instead of stderr (tests, or a caller that logs progress itself).
  using Sink = std::function<void(const ProgressReport&)>;

  Progress(std::string label, double total);
  Progress(std::string label, double total, Sink sink);
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress();

  /// Reports `done` out of the total, with an optional short note.
  void update(double done, const std::string& note = {});
  /// Ends the line (called by the destructor if not done before).
  void finish();
  /// The fraction reported last (0 before the first update).
  [[nodiscard]] double fraction() const { return fraction_; }

 private:
  std::string label_;
  double total_;
  Sink sink_;
  bool tty_;
  bool finished_ = false;
  int last_decile_ = -1;
  double fraction_ = 0.0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

/// A duration for a progress line: "42 s", "17 min", "3 h 05 min".
[[nodiscard]] std::string durationText(double seconds);

}  // namespace rope::sim
