#pragma once
/// @file
/// Benchmark runs written in OMPL's benchmark log format, the text that
/// `ompl::tools::Benchmark::saveResultsToStream` (OMPL 1.5) writes and that OMPL's
/// `ompl_benchmark_statistics.py` (Debian `ompl-demos`) turns into the SQLite database Planner
/// Arena opens.
///
/// @par External documentation
/// OMPL, "Benchmark log file format" (doc/markdown/benchmark.md) and
/// `ompl_benchmark_statistics.py`, `readBenchmarkLog`: one experiment per file; per planner, its
/// common properties, its run properties ("name TYPE", TYPE one of REAL, INTEGER, BOOLEAN, ENUM),
/// one line per run ("v1; v2; ...; "), then optionally its progress properties and one line per
/// run of "v1,v2,...,;" samples, then ".".
///
/// The parser reads some fields by whitespace token (the experiment name, the host and the version
/// by their last token) and adds every property as an SQL column: the writer refuses names and
/// values that would be misread (@throws std::invalid_argument naming the field and the value)
/// instead of writing a log that parses into something else.

#include "rope/planner/plan_result.h"

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace rope::sim {

/// A "name TYPE = value" line of the experiment (TYPE an SQL type: REAL, INTEGER, BOOLEAN, TEXT).
struct OmplLogExperimentProperty {
  std::string name;  ///< [A-Za-z0-9_], not starting with a digit
  std::string type;
  std::string value;  ///< one line, without " = "
};

/// One planner (configuration) of an experiment and its runs.
struct OmplLogPlanner {
  std::string name;  ///< one line; Planner Arena's planner name
  /// "name = value" settings (one line each, no ';').
  std::vector<std::pair<std::string, std::string>> common;
  /// "words TYPE": the parser joins the words with '_' into a column name.
  std::vector<std::string> run_properties;
  /// One row per run, one value per run property; "" is a missing value (NULL in the database).
  std::vector<std::vector<std::string>> runs;
  /// "words TYPE" of the progress samples (e.g. "time REAL", "best cost REAL"); empty: none.
  std::vector<std::string> progress_properties;
  /// When progress_properties is not empty: per run (as many as `runs`), its samples, each one
  /// value per progress property. "time" must be unique within a run (the table's key).
  std::vector<std::vector<std::vector<std::string>>> progress;
};

/// One experiment: the whole content of one log file.
struct OmplBenchmarkLog {
  std::string library = "rope";  ///< first token of the version line
  std::string version;           ///< one token: the build's commit
  std::string experiment;        ///< one token (the parser keeps the last one)
  std::vector<OmplLogExperimentProperty> properties;
  std::string host;      ///< one token
  std::string date;      ///< ISO 8601
  std::string setup;     ///< free text, several lines (no line starting with "|>>>")
  std::string cpu_info;  ///< free text, several lines (likewise)
  std::uint64_t seed = 0;
  double time_limit_s = 0.0;
  double memory_limit_mb = 0.0;
  std::uint64_t runs_per_planner = 0;
  double total_time_s = 0.0;
  std::vector<OmplLogPlanner> planners;
};

/// Writes `log` to `out` in OMPL's format, with OMPL 1.5.2's "status" enum
/// (see omplStatusIndex()).
/// @throws std::invalid_argument when a name or value cannot be written unambiguously (a newline
///         in a one-line field, a separator in a value, a row of the wrong length, a bad type).
void writeOmplBenchmarkLog(std::ostream& out, const OmplBenchmarkLog& log);

/// The value of OMPL's "status ENUM" for a rope status: exact -> 6 (Exact solution), timeout -> 4,
/// invalid start -> 1, invalid goal -> 2, uncertified -> 8 (ABORT: no solution for another
/// reason; OMPL 1.5.2 prints it "Unknown status").
[[nodiscard]] int omplStatusIndex(rope::planner::PlannerStatus status);

/// A REAL value as the log writes it: shortest round-trip decimal, "" (missing) when not finite.
[[nodiscard]] std::string omplReal(double v);

}  // namespace rope::sim
