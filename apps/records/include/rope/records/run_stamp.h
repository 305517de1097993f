#pragma once
/// @file
/// What every benchmark output is stamped with: the commit the binary was built from, the host,
/// its CPU, the date and the exact command line.

#include <string>
#include <vector>

namespace rope::sim {

/// Where and when a run was made, and by which command.
struct RunStamp {
  std::string commit;    ///< `git describe --always --dirty` of the source at build time
  std::string host;      ///< gethostname(), "unknown" when it fails
  std::string cpu;       ///< "<model name> (<N> logical CPUs)" from /proc/cpuinfo
  std::string date_utc;  ///< ISO 8601, UTC, seconds: "2024-05-17T14:07:03Z"
  std::string command;   ///< the command line, each argument quoted for a POSIX shell if needed

  /// The stamp of this process now.
  /// @param commit the build's commit (passed in: rope::sim does not know the build).
  /// @param argv the program's arguments, argv[0] first.
  [[nodiscard]] static RunStamp now(std::string commit, const std::vector<std::string>& argv);
};

/// One argument quoted for a POSIX shell: unchanged when it holds only safe characters
/// ([A-Za-z0-9_./=:,+-@%]), else in single quotes (a quote inside becomes '\'').
[[nodiscard]] std::string shellQuote(const std::string& arg);

/// The host name, "unknown" when it cannot be read.
[[nodiscard]] std::string hostName();

/// The CPU model and the number of logical CPUs, from /proc/cpuinfo ("unknown CPU" when absent).
[[nodiscard]] std::string cpuDescription();

}  // namespace rope::sim
