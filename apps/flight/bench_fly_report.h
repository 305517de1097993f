#pragma once
// rope_bench_fly's reports: the CSV it writes one line a run to (and reads back to merge the
// shards of a soak), and the speed and seeds tables it prints.

#include "bench_fly_run.h"

#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace rope::sim::bench_fly {

/// `v` with `digits` digits after the point, "n/a" when not finite.
[[nodiscard]] std::string fmt(double v, int digits);

/// The CSV's header line.
void writeCsvHeader(std::ostream& csv);

/// One run as a CSV line, with the settings it was flown with.
void writeCsvLine(std::ostream& csv, const Run& r, const Settings& s);

/// Reads the seeds-mode runs of CSV files written by --csv (other shards of one soak), keeping
/// what the seeds table shows. A world and seed met twice is an error: the shards overlap.
/// @throws InputError on an unreadable file, a missing column or a malformed line.
[[nodiscard]] std::vector<Run> readSeedRuns(const std::vector<std::string>& files);

/// The speed table: per resolution, medians of the runs' times and figures, and whether every
/// repeat flew the same flight; then the failed runs.
void printSpeedTable(const std::vector<Run>& runs, const std::vector<double>& resolutions,
                     const std::string& world, std::ostream& out);

/// The seeds table: per world, successes, contacts, clearance, costs against the best-known and
/// planning times; then the totals, each world's closest seeds and the failed seeds.
void printSeedsTable(const std::vector<Run>& runs, const std::vector<std::string>& worlds,
                     const std::vector<std::optional<double>>& best,
                     const std::vector<std::string>& best_source, const std::string& title,
                     std::ostream& out);

}  // namespace rope::sim::bench_fly
