#pragma once
// rope_bench_planner's runs: every method and seed on every world, each run's CSV lines as it
// ends, and what the runs found per world.

#include "bench_planner_flags.h"
#include "rope/planner/planner.h"
#include "rope/records/experiment.h"
#include "rope/sim/core/atomic_file.h"

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace rope::bench_planner {

/// One run of one method on one world.
struct Run {
  std::string world;
  std::string method;
  std::uint64_t seed;
  rope::planner::PlannerStatus status;
  rope::planner::PlannerStats stats;
};

/// Plans the return flight of `w` with `m` (deadline `time_limit_s`, `anytime_budget_s` for an
/// anytime method).
[[nodiscard]] rope::planner::PlanResult runOne(const rope::sim::BenchWorld& w, const Method& m,
                                               std::uint64_t seed, double time_limit_s,
                                               double anytime_budget_s);

/// The output files, opened before the runs (an earlier run's go first: a run that fails leaves
/// none) and committed after them, each whole or not at all.
struct Outputs {
  std::optional<rope::sim::AtomicFile> csv;
  std::optional<rope::sim::AtomicFile> anytime;
  std::map<std::string, std::unique_ptr<rope::sim::AtomicFile>> ompl;  ///< per world

  /// Removes the earlier run's files and opens the OMPL logs.
  /// @throws rope::sim::InputError for --fig9 in a build without charts.
  explicit Outputs(const Settings& s);
  /// The headers of the CSVs; after the flags are checked, so that a usage error writes none.
  void open(const Settings& s);
  /// The CSV lines of run `r` of method `m`.
  void write(const Run& r, const Method& m);
  void commit();
};

/// What the runs found, per world.
struct Results {
  std::vector<Run> runs;
  std::map<std::string, double> best_cost;
  std::map<std::string, std::string> best_how;
  std::map<std::string, double> prior_best;
  std::map<std::string, rope::planner::Vec3> start;
  std::map<std::string, rope::planner::Vec3> goal;
  std::map<std::string, std::string> map_hash;
  std::map<std::string, double> seconds;  ///< wall time of each world's runs

  /// Keeps `r` as the world's best when it is exact and cheaper, `how` saying which run it was.
  void offer(const std::string& world, const rope::planner::PlanResult& r, const std::string& how) {
    if (r.status == rope::planner::PlannerStatus::kExact && r.stats.cost_m < best_cost[world]) {
      best_cost[world] = r.stats.cost_m;
      best_how[world] = how;
    }
  }
};

/// Every method and seed on every world, then the long InformedRRT* runs of the best-known,
/// each run written to `out` as it ends.
[[nodiscard]] Results runWorlds(const Settings& s, const std::vector<Method>& methods,
                                const std::vector<std::string>& world_names, Outputs& out);

}  // namespace rope::bench_planner
