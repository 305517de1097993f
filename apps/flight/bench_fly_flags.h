#pragma once
// rope_bench_fly's flags: the modes' and the flights' flags on the command line, their checks,
// and the values parsed from text (--shard, --resolutions).

#include "bench_fly_run.h"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace rope::sim::bench_fly {

// The flags of the modes (Settings holds those of every flight).
struct BenchFlags {
  bool speed = false;
  std::size_t seeds = 0;
  std::uint64_t first_seed = 1;
  std::string worlds_text = "env1,env2,env3";
  std::string speed_world = "env2";
  std::string resolutions_text = "world,0.1";
  std::string preset = "os1-64";
  int repeats = 3;
  std::string csv_path;
  double budget_s = 0.0;
  std::string shard_text;
  std::vector<std::string> merge_files;
  std::vector<std::string> fault_specs;  // --fault NAME=VALUE
};

/// Adds every flag to `app`, bound to `settings` (the flights') and `f` (the modes').
void addFlags(CLI::App& app, Settings& settings, BenchFlags& f);

/// With --merge, refuses every flag of the flights (it would be ignored).
/// @throws InputError naming the first such flag.
void checkMergeFlags(CLI::App& app, const BenchFlags& f);

/// The parsed flags' ranges and combinations. @throws InputError naming the flag.
void checkFlags(CLI::App& app, const Settings& settings, const BenchFlags& f);

/// --shard "K/N" with 1 <= K <= N. @throws InputError otherwise.
[[nodiscard]] std::pair<std::uint64_t, std::uint64_t> parseShard(const std::string& text);

/// --resolutions, largest first, each once ('world' = the scenario's).
/// @throws InputError on an empty list or a value that is not a valid map resolution.
[[nodiscard]] std::vector<double> parseResolutions(const std::string& text,
                                                   const Scenario& scenario);

}  // namespace rope::sim::bench_fly
