#pragma once
// rope_bench_planner's command line: its flags and their checks, and the methods they name
// (RRT-Rope at each delta, its variants and departures, the OMPL peers).

#include "bench_stats.h"
#include "rope/planner/rrt_rope.h"

#include <CLI/CLI.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rope::bench_planner {

/// One benchmarked setting of a planner.
struct Method {
  std::string label;    // as printed: "rrt-rope d=0.6"
  std::string planner;  // registry name
  double delta_m;
  bool anytime;
  std::uint32_t restarts = 0;  // RrtRopeOptions::restarts (rrt-rope only)
  bool taut = false;           // ShortenOptions::taut_corners (rrt-rope only)
  bool informed = false;       // RrtRopeOptions::informed_continuation (rrt-rope only)
  bool gate = false;           // RrtRopeOptions::escape_when_promising (rrt-rope only)
  bool variant = false;        // a --rope-variants value: built on RrtRopeOptions::fast
  std::string departure{};     // --rope-departures token (rrt-rope only), empty for none
};

/// The --rope-departures tokens.
[[nodiscard]] const std::vector<std::string>& departureTokens();

/// The rope shortening of a --rope-departures token at `delta_m`.
[[nodiscard]] rope::planner::ShortenOptions withDeparture(const std::string& token, double delta_m);

/// The command line.
struct Settings {
  std::string worlds_text = "env1,env2,env3";
  std::string worlds_dir = std::string(ROPE_SOURCE_DIR) + "/worlds";
  std::string map_dir = std::string(ROPE_SOURCE_DIR) + "/worlds/maps";
  std::string best_dir = std::string(ROPE_SOURCE_DIR) + "/worlds/best_known";
  std::size_t seeds = 50;
  std::string deltas_text = "0.3,0.6,1.0";
  std::string rope_variants_text;
  std::string departures_text;
  std::string peers_text =
      "ompl-rrtconnect-simplifymax,ompl-rrtconnect-shortcut,ompl-rrtconnect-rope,"
      "ompl-informedrrtstar,ompl-bitstar";
  double time_limit_s = 5.0;
  double anytime_budget_s = 1.0;
  std::string csv_path;
  std::string anytime_csv_path;
  std::string ompl_log_path;
  std::string fig9_path;
  std::size_t fig9_window = 0;
  std::string delta_sweep_text;
  bool update_best = false;
  std::size_t long_runs = 0;
  double long_budget_s = 30.0;
  bool growth = false;
  std::string growth_text = "stope-depth-30,stope-depth-60,stope-depth-120,stope-depth-200";

  [[nodiscard]] std::vector<std::string> worldNames() const {
    return rope::sim::bench::splitList(growth ? growth_text : worlds_text);
  }
};

/// Declares the flags on `app`, their values into `s`.
void addFlags(CLI::App& app, Settings& s);

/// The ranges of the numeric flags. @throws rope::sim::InputError naming the flag.
void checkSettings(CLI::App& app, const Settings& s);

/// --deltas, or the FROM:TO:N of --delta-sweep in its place.
/// @throws rope::sim::InputError naming the flag.
[[nodiscard]] std::vector<double> parseDeltas(const Settings& s);

/// The methods of the run, in table order: RRT-Rope at each delta, its variants and departures
/// at the first delta, then the peers. @throws rope::sim::InputError naming the flag.
[[nodiscard]] std::vector<Method> buildMethods(const Settings& s,
                                               const std::vector<double>& deltas);

/// Where the per-world output of `world` goes (--ompl-log, --fig9): FILE itself for a single
/// world, else FILE with ".<world>" before its extension (the OMPL log format holds one
/// experiment, one world, per file).
[[nodiscard]] std::string omplLogPath(const std::string& file, const std::string& world,
                                      std::size_t n_worlds);

}  // namespace rope::bench_planner
