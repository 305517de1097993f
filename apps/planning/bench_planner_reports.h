#pragma once
// rope_bench_planner's reports of the runs: the table of each world on stdout, the OMPL
// benchmark log of each world, the paper's Fig. 9, the growth fit, and the best-known files.

#include "bench_planner_flags.h"
#include "bench_planner_runs.h"
#include "rope/records/ompl_benchmark_log.h"
#include "rope/records/run_stamp.h"

#include <cstddef>
#include <string>
#include <vector>

namespace rope::bench_planner {

/// One world's runs as an OMPL benchmark log (rope/records/ompl_benchmark_log.h): one planner per
/// method, one row per seed, the best cost over time as progress data when a method records it.
[[nodiscard]] rope::sim::OmplBenchmarkLog omplLog(const std::string& world,
                                                  const std::vector<Method>& methods,
                                                  const Results& res, const Settings& s,
                                                  const rope::sim::RunStamp& stamp);

#ifdef ROPE_HAVE_CHARTS
/// Fig. 9 of the paper for one world: processing time (find, shorten, total), path cost, and
/// cost against total time, each over delta, as the moving average of `window` runs (ordered by
/// delta, 0: 3 x `seeds`) with its standard deviation shaded; the runs themselves as dots. Exact
/// runs of the plain RRT-Rope methods (one per --deltas value) only. Times span orders of
/// magnitude over delta: they are drawn on log axes, their moving average and deviation taken on
/// log10(time) (a geometric mean, times/divided by the geometric standard deviation), which is
/// what a log axis shows. @throws rope::sim::OutputError naming `path`.
void writeFig9(const std::string& path, const std::string& world,
               const std::vector<Method>& methods, const std::vector<Run>& runs, std::size_t seeds,
               std::size_t window, const rope::sim::RunStamp& stamp);
#endif

/// Least-squares slope of log(y) against log(x).
[[nodiscard]] double logLogSlope(const std::vector<double>& x, const std::vector<double>& y);

/// The medians of one method's exact runs on one world, for the growth fit.
struct Medians {
  double cost = 0.0;
  double total_ms = 0.0;
  double segment_checks = 0.0;
};

/// One world's table on stdout: a line per method (medians and quartiles), then each RRT-Rope
/// setting against RRTConnect + simplifyMax and the anytime methods' time to reach its cost.
/// Returns the first method's medians.
Medians printWorldTable(const std::string& name, const std::vector<Method>& methods,
                        const Results& res, std::size_t seeds);

/// Lowers BEST_KNOWN_DIR/<world>.json to this run's best when it is lower (or there is none).
void updateBestKnown(const std::string& name, const Settings& s, const Results& res);

}  // namespace rope::bench_planner
