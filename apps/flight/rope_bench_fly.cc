// rope_bench_fly: measures the closed-loop mission (rope::sim::Flight) end to end.
//   --speed (default): one world (env2) with exploration, OS1-64, at the world's map resolution
//     and at other resolutions (0.1 m), N repeats: median wall time, simulated time, real-time
//     factor, the wall-time split, and the time to write the outputs and render the report.
//   --seeds N: flies each of --worlds for seeds 1..N without renders: successes, contacts,
//     minimum clearance, return cost against the best-known, planning times, failing seeds.
// Prints tables on stdout and writes one CSV line per run (--csv) with its parameters.
// The pieces: the flags (bench_fly_flags.h), the flights (bench_fly_run.h), the CSV and the
// tables (bench_fly_report.h).
#include "bench_fly_flags.h"
#include "bench_fly_report.h"
#include "bench_fly_run.h"

#include "bench_stats.h"
#include "cli_parse.h"
#include "fault_flags.h"
#include "rope/sim/core/atomic_file.h"
#include "rope/sim/core/cli.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/perception/lidar.h"
#include "rope/sim/scenario/scenario.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;
using namespace rope::sim;
using namespace rope::sim::bench_fly;
using rope::sim::bench::splitList;

// --merge: the seeds table of earlier runs' CSVs.
int mergeMode(const Settings& settings, const BenchFlags& f) {
  const std::vector<Run> runs = readSeedRuns(f.merge_files);
  std::vector<std::string> worlds;
  for (const auto& r : runs) {
    if (std::find(worlds.begin(), worlds.end(), r.world) == worlds.end()) worlds.push_back(r.world);
  }
  const BestKnownCosts best(settings, worlds);
  printSeedsTable(runs, worlds, best.cost, best.source,
                  std::to_string(runs.size()) + " flights merged from " +
                      std::to_string(f.merge_files.size()) + " files",
                  std::cout);
  return int{kExitOk};
}

// --budget: no flight starts once it is spent.
class Budget {
 public:
  explicit Budget(double budget_s) : budget_s_(budget_s) {}
  [[nodiscard]] bool over() const {
    return budget_s_ > 0.0 &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() >=
               budget_s_;
  }

 private:
  double budget_s_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

std::string yamlOf(const Settings& settings, const std::string& name) {
  const fs::path p = fs::path(settings.worlds_dir) / (name + ".yaml");
  if (!fs::exists(p)) throw InputError(p.string(), "--worlds", name, "no such scenario file");
  return p.string();
}

// After a flight: its peak memory, the run kept and written to the CSV, the progress moved on.
void keep(Run r, std::vector<Run>& runs, std::optional<AtomicFile>& csv_file,
          const Settings& settings, Progress& progress, double& done) {
  r.rss_mb = trimmedResidentMiB();
  runs.push_back(std::move(r));
  if (csv_file) writeCsvLine(csv_file->stream(), runs.back(), settings);
  done += 1.0;
  progress.update(done);
}

// Speed mode: one world at each resolution, --repeats times.
int speedMode(const Settings& settings, const BenchFlags& f, std::optional<AtomicFile>& csv_file,
              const Budget& budget) {
  LoadedScenario loaded = loadScenarioWithWorld(yamlOf(settings, f.speed_world));
  const std::vector<double> resolutions = parseResolutions(f.resolutions_text, loaded.scenario);
  try {
    (void)rope::sim::lidarPreset(f.preset);
  } catch (const std::exception& e) {
    throw InputError("", "--preset", f.preset, e.what());
  }
  std::vector<Run> runs;
  Progress progress("rope_bench_fly speed", static_cast<double>(resolutions.size()) * f.repeats);
  double done = 0.0;
  int flown_repeats = 0;
  for (int k = 1; k <= f.repeats && !budget.over(); ++k) {
    ++flown_repeats;
    // Resolutions interleaved per repeat, so that machine load affects them alike.
    for (const double res : resolutions) {
      Scenario s = loaded.scenario;
      s.map.resolution_m = res;
      s.lidar.preset = f.preset;
      Run r;
      r.mode = "speed";
      r.seed = s.planner.seed;
      r.repeat = k;
      std::ostringstream dir;
      dir << f.speed_world << "_res" << res << "_rep" << k;
      r = flyOnce(settings, s, loaded.world, f.speed_world, r,
                  (fs::path(settings.out_dir) / dir.str()).string(), progress, done);
      keep(std::move(r), runs, csv_file, settings, progress, done);
    }
  }
  progress.finish();
  if (flown_repeats < f.repeats) {
    std::cout << "budget of " << f.budget_s << " s reached: " << flown_repeats << " of "
              << f.repeats << " repeats flown\n";
  }
  if (csv_file) csv_file->commit();
  printSpeedTable(runs, resolutions, f.speed_world, std::cout);
  if (const std::string faults = faultsText(settings.faults); !faults.empty()) {
    std::cout << "every flight with the faults " << faults << "\n";
  }
  std::cout << "outputs and renders in " << settings.out_dir << "\n";
  return int{kExitOk};
}

// Seeds mode: every world for each seed of this shard.
int seedsMode(const Settings& settings, const BenchFlags& f,
              std::pair<std::uint64_t, std::uint64_t> shard, std::optional<AtomicFile>& csv_file,
              const Budget& budget) {
  const auto worlds = splitList(f.worlds_text);
  if (worlds.empty()) throw InputError("", "--worlds", f.worlds_text, "is empty");
  std::vector<LoadedScenario> loaded;
  BestKnownCosts best;
  for (const auto& w : worlds) {
    loaded.push_back(loadScenarioWithWorld(yamlOf(settings, w)));
    best.add(settings, w);
  }
  std::vector<Run> runs;
  Progress progress(
      "rope_bench_fly seeds",
      static_cast<double>(worlds.size() * (f.seeds + shard.second - 1) / shard.second));
  double done = 0.0;
  // Worlds interleaved per seed, so that a budget cut leaves every world the same seeds.
  const std::uint64_t first = f.first_seed;
  std::size_t flown_seeds = 0;
  std::size_t shard_seeds = 0;
  for (std::uint64_t seed = first; seed < first + f.seeds; ++seed) {
    shard_seeds += (seed - first) % shard.second == shard.first - 1 ? 1 : 0;
  }
  for (std::uint64_t seed = first; seed < first + f.seeds && !budget.over(); ++seed) {
    if ((seed - first) % shard.second != shard.first - 1) continue;
    ++flown_seeds;
    for (std::size_t w = 0; w < worlds.size(); ++w) {
      Run r;
      r.mode = "seeds";
      r.seed = seed;
      r = flyOnce(settings, loaded[w].scenario, loaded[w].world, worlds[w], r, "", progress, done);
      keep(std::move(r), runs, csv_file, settings, progress, done);
    }
  }
  progress.finish();
  if (flown_seeds < shard_seeds) {
    std::cout << "budget of " << f.budget_s << " s reached: " << flown_seeds << " of "
              << shard_seeds << " seeds flown\n";
  }
  if (csv_file) csv_file->commit();
  std::string title = "seeds " + std::to_string(first) + ".." + std::to_string(first + f.seeds - 1);
  if (shard.second > 1) {
    title += ", shard " + std::to_string(shard.first) + "/" + std::to_string(shard.second) + " (" +
             std::to_string(flown_seeds) + " seeds)";
  }
  if (const std::string faults = faultsText(settings.faults); !faults.empty()) {
    title += ", faults " + faults;
  }
  printSeedsTable(runs, worlds, best.cost, best.source, title, std::cout);
  return int{kExitOk};
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rope::sim;
  CLI::App app{
      "Benchmarks the closed-loop mission (explore, map, plan home, fly home, every step checked "
      "on the true mesh). --speed (default): median wall time, simulated time, real-time factor, "
      "the wall-time split and the report rendering time of one world at several map "
      "resolutions. --seeds N: successes, contacts, clearance and return cost per world over "
      "seeds 1..N. Tables on stdout, one CSV line per run with --csv."};
  Settings settings;
  settings.worlds_dir = std::string(ROPE_SOURCE_DIR) + "/worlds";
  settings.best_dir = std::string(ROPE_SOURCE_DIR) + "/worlds/best_known";
  settings.out_dir = std::string(ROPE_BINARY_DIR) + "/bench_fly";
  BenchFlags f;
  addFlags(app, settings, f);
  if (const auto code = parseCommandLine(app, argc, argv, "rope_bench_fly")) return *code;

  return runMain("rope_bench_fly", [&]() {
    // Before anything is removed: --merge writes nothing, so --csv with it is refused.
    checkMergeFlags(app, f);
    // An earlier run's CSV goes first: a run that fails leaves none.
    if (!f.csv_path.empty()) {
      removeStaleOutputs(fs::path(f.csv_path).parent_path(),
                         {fs::path(f.csv_path).filename().c_str()});
    }
    checkFlags(app, settings, f);
    settings.faults = parseFaults(f.fault_specs);
    if (!f.merge_files.empty()) return mergeMode(settings, f);
    if (f.seeds > 0 && f.first_seed > std::numeric_limits<std::uint64_t>::max() - f.seeds) {
      throw InputError("", "--first-seed", std::to_string(f.first_seed),
                       "with --seeds " + std::to_string(f.seeds) + " runs past the largest seed");
    }
    std::pair<std::uint64_t, std::uint64_t> shard{1, 1};
    if (!f.shard_text.empty()) {
      if (f.seeds == 0) throw InputError("", "--shard", f.shard_text, "needs --seeds");
      shard = parseShard(f.shard_text);
    }
    const Budget budget(f.budget_s);
    // Written whole at the end (atomic_file.h): a run cut short leaves no half CSV.
    std::optional<AtomicFile> csv_file;
    if (!f.csv_path.empty()) {
      csv_file.emplace(f.csv_path);
      writeCsvHeader(csv_file->stream());
    }
    if (f.seeds == 0) return speedMode(settings, f, csv_file, budget);
    return seedsMode(settings, f, shard, csv_file, budget);
  });
}
