#pragma once
/// @file
/// Small pieces shared by the rope_* binaries: exit codes, parsing of "x,y,z" flags, a top-level
/// error handler and a terminal progress line.

#include <Eigen/Core>

#include <chrono>
#include <functional>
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

/// Runs a binary's body: an InputError prints "<prog>: error: <what>" on one line and returns
/// kExitBadInput; any other exception prints the same and returns kExitInternal.
int runMain(const std::string& prog, const std::function<int()>& body);

/// A progress line for long runs: rewritten in place on a terminal, a line per 10% otherwise.
/// Writes to stderr, so stdout stays clean for figures.
class Progress {
 public:
  Progress(std::string label, double total);
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress();

  /// Reports `done` out of the total, with an optional short note.
  void update(double done, const std::string& note = {});
  /// Ends the line (called by the destructor if not done before).
  void finish();

 private:
  std::string label_;
  double total_;
  bool tty_;
  bool finished_ = false;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace rope::sim
