#include "bench_fly_flags.h"

#include "bench_stats.h"
#include "cli_parse.h"
#include "fault_flags.h"
#include "planner_flags.h"

#include "rope/sim/core/errors.h"
#include "rope/sim/core/limits.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <stdexcept>

namespace rope::sim::bench_fly {

void addFlags(CLI::App& app, Settings& settings, BenchFlags& f) {
  app.add_flag("--speed", f.speed, "speed mode (the default when --seeds is not given)");
  app.add_option("--seeds", f.seeds, "seeds mode: fly every world of --worlds for seeds 1..N");
  app.add_option("--first-seed", f.first_seed, "seeds mode: fly seeds FIRST..FIRST+N-1")
      ->capture_default_str();
  app.add_option("--worlds", f.worlds_text, "seeds mode: comma-separated world names")
      ->capture_default_str();
  app.add_option("--speed-world", f.speed_world, "speed mode: the world")->capture_default_str();
  app.add_option("--resolutions", f.resolutions_text,
                 "speed mode: map resolutions in metres, 'world' = the scenario's")
      ->capture_default_str();
  app.add_option("--repeats", f.repeats, "speed mode: flights per resolution")
      ->capture_default_str();
  app.add_option("--preset", f.preset, "speed mode: lidar preset (os1-64, os1-128, vlp-16)")
      ->capture_default_str();
  app.add_option("--worlds-dir", settings.worlds_dir, "directory of the scenario files")
      ->capture_default_str();
  app.add_option("--best-known-dir", settings.best_dir,
                 "directory of <world>.json best-known costs")
      ->capture_default_str();
  app.add_option("--planner", settings.planner,
                 "the planner (default: each scenario's planner.name, rrt-rope when it names "
                 "none), one of: " +
                     plannerList());
  app.add_option("--threads", settings.threads, "lidar and mapping threads, 0 = all cores")
      ->capture_default_str();
  app.add_option("--out", settings.out_dir,
                 "speed mode: outputs and renders, OUT/<world>_res<r>_rep<k>/")
      ->capture_default_str();
  app.add_option("--shard", f.shard_text,
                 "seeds mode: fly only the K-th of N slices of the seeds (seed - FIRST = K-1 mod "
                 "N), so that N processes or cluster jobs share a soak; merge their --csv files "
                 "with --merge");
  app.add_option("--merge", f.merge_files,
                 "print the seeds table of the --csv files of earlier seeds runs (the shards of "
                 "one soak) instead of flying")
      ->expected(1, -1);
  app.add_option("--csv", f.csv_path, "write one line per run here");
  app.add_option("--budget", f.budget_s,
                 "wall-clock budget in seconds: no flight starts after it (0 = none); the tables "
                 "cover the flights flown and say so")
      ->capture_default_str();
  addFaultFlag(app, f.fault_specs);
}

void checkMergeFlags(CLI::App& app, const BenchFlags& f) {
  if (f.merge_files.empty()) return;
  // --merge only reads CSVs and prints their table: a flag of the flights would be ignored.
  for (const char* flag : {"--speed", "--seeds", "--first-seed", "--worlds", "--speed-world",
                           "--resolutions", "--repeats", "--preset", "--planner", "--threads",
                           "--out", "--shard", "--csv", "--budget", "--fault"}) {
    const CLI::Option* option = app.get_option(flag);
    if (option->count() == 0) continue;
    const std::string value = option->results().empty() ? "" : option->results().front();
    throw InputError("", flag, value,
                     "has no effect with --merge, which flies nothing and prints only the seeds "
                     "table");
  }
}

void checkFlags(CLI::App& app, const Settings& settings, const BenchFlags& f) {
  checkUnsignedFlag(app, "--seeds", 1'000'000);
  checkUnsignedFlag(app, "--first-seed",
                    std::numeric_limits<std::uint64_t>::max() - std::max<std::size_t>(f.seeds, 1));
  checkFlag(app, "--repeats", f.repeats, Range{1.0, 1000.0, ""});
  checkFlag(app, "--threads", settings.threads, limits::kThreads);
  checkFlag(app, "--budget", f.budget_s, Range{0.0, limits::kTimeLimit_s.max, "s"});
  if (f.speed && f.seeds > 0) {
    throw InputError("", "--speed", "with --seeds " + std::to_string(f.seeds), "choose one mode");
  }
  if (app.count("--seeds") > 0 && f.seeds == 0) {
    throw InputError("", "--seeds", "0", "must be at least 1");
  }
  if (f.repeats < 1) throw InputError("", "--repeats", std::to_string(f.repeats), "must be >= 1");
  if (settings.threads < 0) {
    throw InputError("", "--threads", std::to_string(settings.threads), "must be >= 0");
  }
  if (!settings.planner.empty()) checkPlannerName(settings.planner);
  if (!std::isfinite(f.budget_s) || f.budget_s < 0.0) {
    throw InputError("", "--budget", std::to_string(f.budget_s), "must be >= 0 and finite");
  }
}

std::pair<std::uint64_t, std::uint64_t> parseShard(const std::string& text) {
  const auto slash = text.find('/');
  std::uint64_t k = 0;
  std::uint64_t n = 0;
  try {
    if (slash == std::string::npos || text.find_first_not_of("0123456789/") != std::string::npos) {
      throw std::invalid_argument("shape");
    }
    k = std::stoull(text.substr(0, slash));
    n = std::stoull(text.substr(slash + 1));
  } catch (const std::exception&) {
    throw InputError("", "--shard", text, "expected K/N, e.g. 2/8");
  }
  if (n < 1 || k < 1 || k > n) throw InputError("", "--shard", text, "needs 1 <= K <= N");
  return {k, n};
}

std::vector<double> parseResolutions(const std::string& text, const Scenario& scenario) {
  std::vector<double> resolutions;
  for (const auto& t : bench::splitList(text)) {
    if (t == "world") {
      resolutions.push_back(scenario.map.resolution_m);
      continue;
    }
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (end == t.c_str() || *end != '\0' || !std::isfinite(v) || v <= 0.0) {
      throw InputError("", "--resolutions", t, "must be 'world' or a positive number");
    }
    checkRange(limits::kMapResolution_m, v, t, "", "--resolutions");
    resolutions.push_back(v);
  }
  if (resolutions.empty()) throw InputError("", "--resolutions", text, "is empty");
  std::sort(resolutions.begin(), resolutions.end(), std::greater<>());
  resolutions.erase(std::unique(resolutions.begin(), resolutions.end()), resolutions.end());
  return resolutions;
}

}  // namespace rope::sim::bench_fly
