#pragma once
// The experiments behind the paper's Figs. 6-11 and claim (f), as jobs over the
// experiment library (rope/records/experiment.h): each job is one (experiment, world, method,
// seed[, value]) and yields its run records. A job's records depend only on its name (every
// planner and shortener is seeded by the job's seed), so any order or any shard gives the same
// records, timings aside. Jobs run one at a time: their timings are what the figures chart.

#include "rope/records/experiment.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace rope::paper {

/// What the experiments sweep. quick() takes minutes on 2 cores; full() the paper's sample
/// counts (hours: run it in shards, rope_paper --shard).
struct PaperConfig {
  std::vector<std::string> worlds{"env1", "env2", "env3"};
  double delta_m = 0.6;  ///< RRT-Rope's delta in Figs. 6-7 (the paper's)
  // Fig. 6: RRT-Rope applied to Informed RRT*'s path taken at each budget (0: the moment its
  // first path is found); the anytime planners' best cost at each budget; the one-shot planners.
  // One run per seed and method: seed k's anytime runs end at the k-th positive budget (in
  // turn) and record every budget up to it.
  std::size_t fig6_seeds = 200;
  std::vector<double> fig6_budgets_s{0.0, 0.5, 1.0, 2.0, 3.5, 5.0};
  // Fig. 7: each shortener at each iteration count on the first path of its search.
  std::size_t fig7_seeds = 100;
  std::vector<std::uint64_t> fig7_iterations{25, 50, 100, 200, 400, 800, 1600};
  // Figs. 8-11: RRT-Rope (default and paper-exact) over delta.
  std::size_t delta_seeds = 20;
  std::vector<double> deltas;  ///< full: 0.05 to 2.05 m in 41 steps (the paper's range)
  std::vector<double> speeds_mps{0.5, 1.0, 2.0, 4.0, 8.0};  ///< Figs. 10-11's UAV speeds
  double time_limit_s = 10.0;                               ///< deadline of every non-anytime run
  [[nodiscard]] static PaperConfig full();
  [[nodiscard]] static PaperConfig quick();
  /// Overrides the fields that the YAML file sets (the keys of verdicts.json's "config":
  /// worlds, delta_m, fig6_seeds, fig6_budgets_s, fig7_seeds, fig7_iterations, delta_seeds,
  /// deltas_m, speeds_mps, time_limit_s), then validates.
  /// @throws rope::sim::InputError naming the file and the field (an unknown key included).
  void applyYaml(const std::string& file);
  /// @throws rope::sim::InputError naming `file` (empty for flags) and the field: no world,
  ///         seeds outside [1, 100000], a budget outside [0, 1e6] s, iterations outside
  ///         [1, 10^7], a delta or speed outside its range, an empty list, a duplicate value.
  void validate(const std::string& file) const;
};

/// One unit of work.
struct Job {
  std::string experiment;
  std::string world;
  std::string name;     ///< unique within an experiment and world, e.g. "rrt-rope d=0.6 seed 3"
  double weight = 1.0;  ///< expected seconds, for the progress line's estimate
  std::function<std::vector<rope::sim::RunRecord>(const rope::sim::BenchWorld&)> run;
};

/// Every job of `config`, in a fixed order (world by world).
[[nodiscard]] std::vector<Job> paperJobs(const PaperConfig& config);

}  // namespace rope::paper
