// rope_paper: the paper's evaluation in one command. Runs the experiments behind
// Figs. 6-11 and claim (f) on the committed maps, then writes DIR/runs.csv (one line per run),
// DIR/ompl/<world>.log (OMPL's benchmark log format), DIR/fig6.png ... fig11.png,
// DIR/paper.png and DIR/verdicts.json. --shard K/N runs a slice of the jobs (runs.csv and
// shard.json only); --merge DIR... combines slices into the outputs of one run.
#include "bench_stats.h"
#include "build_info.h"
#include "cli_parse.h"
#include "paper_experiments.h"
#include "paper_report.h"
#include "rope/sim/core/atomic_file.h"
#include "rope/sim/core/cli.h"
#include "rope/sim/core/errors.h"
#include "rope/records/experiment.h"
#include "rope/sim/core/limits.h"
#include "rope/records/ompl_benchmark_log.h"
#include "rope/records/run_stamp.h"
#include "rope/sim/scenario/scenario.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using rope::paper::PaperConfig;
using rope::sim::InputError;
using rope::sim::RunRecord;

// The canonical order of the records: the config's world order, then by name. A single run and
// merged shards both write this order, so their files compare equal timings aside.
void sortRecords(std::vector<RunRecord>& runs, const std::vector<std::string>& worlds) {
  const auto rank = [&](const std::string& w) {
    return std::find(worlds.begin(), worlds.end(), w) - worlds.begin();
  };
  std::stable_sort(runs.begin(), runs.end(), [&](const RunRecord& a, const RunRecord& b) {
    const auto ra = rank(a.world), rb = rank(b.world);
    if (ra != rb) return ra < rb;
    if (a.experiment != b.experiment) return a.experiment < b.experiment;
    if (a.method != b.method) return a.method < b.method;
    if (a.param != b.param) return a.param < b.param;
    if (a.value != b.value) return a.value < b.value;
    return a.seed < b.seed;
  });
}

json configJson(const PaperConfig& c, bool quick) {
  return {{"mode", quick ? "quick" : "full"},
          {"worlds", c.worlds},
          {"delta_m", c.delta_m},
          {"fig6_seeds", c.fig6_seeds},
          {"fig6_budgets_s", c.fig6_budgets_s},
          {"fig7_seeds", c.fig7_seeds},
          {"fig7_iterations", c.fig7_iterations},
          {"delta_seeds", c.delta_seeds},
          {"deltas_m", c.deltas},
          {"speeds_mps", c.speeds_mps},
          {"time_limit_s", c.time_limit_s}};
}

json stampJson(const rope::sim::RunStamp& s) {
  return {{"commit", s.commit},
          {"host", s.host},
          {"cpu", s.cpu},
          {"date_utc", s.date_utc},
          {"command", s.command}};
}

// The OMPL log's properties of each run, in the order of omplLog's rows.
const std::vector<std::string> kRunProperties{"time REAL",
                                              "solved BOOLEAN",
                                              "status ENUM",
                                              "approximate solution BOOLEAN",
                                              "solution length REAL",
                                              "first solution length REAL",
                                              "find time REAL",
                                              "shorten time REAL",
                                              "seed INTEGER",
                                              "iterations INTEGER",
                                              "tree nodes found INTEGER",
                                              "tree nodes INTEGER",
                                              "first solution waypoints INTEGER",
                                              "waypoints INTEGER",
                                              "segment checks INTEGER",
                                              "point checks INTEGER"};

// One world's runs as an OMPL benchmark log: one planner per (experiment, method, value).
rope::sim::OmplBenchmarkLog omplLog(const std::string& world, const std::vector<RunRecord>& runs,
                                    const rope::sim::RunStamp& stamp, const std::string& scenario,
                                    double total_s) {
  using rope::sim::omplReal;
  rope::sim::OmplBenchmarkLog log;
  log.version = stamp.commit;
  log.experiment = "rope_paper_" + world;
  log.properties = {{"rope_commit", "TEXT", stamp.commit},
                    {"rope_command", "TEXT", stamp.command},
                    {"rope_world", "TEXT", world},
                    {"rope_scenario", "TEXT", scenario}};
  log.host = stamp.host;
  log.date = stamp.date_utc;
  log.setup =
      "rope_paper: the paper's experiments (Figs. 6-11) on the return query "
      "mission_end -> home of world " +
      world +
      ", one PlanningMap checker for every "
      "planner; one planner entry per experiment, method and swept value\ncommit: " +
      stamp.commit + "\ncommand: " + stamp.command + "\n";
  log.cpu_info = stamp.cpu + "\n";
  log.seed = 1;
  log.total_time_s = total_s;
  std::map<std::string, rope::sim::OmplLogPlanner> planners;
  std::vector<std::string> order;
  const auto u = [](std::uint64_t v) { return std::to_string(v); };
  std::size_t most = 0;
  for (const auto& r : runs) {
    if (r.world != world) continue;
    std::ostringstream name;
    name << r.experiment << " " << r.method;
    if (!r.param.empty()) name << " " << r.param << "=" << r.value;
    auto [it, added] = planners.try_emplace(name.str());
    auto& p = it->second;
    if (added) {
      order.push_back(name.str());
      p.name = name.str();
      p.common = {{"experiment", r.experiment},
                  {"method", r.method},
                  {"param", r.param},
                  {"value", omplReal(r.value)}};
      p.run_properties = kRunProperties;
    }
    const auto& s = r.stats;
    const bool exact = r.status == rope::planner::PlannerStatus::kExact;
    p.runs.push_back(
        {omplReal(r.total_s), exact ? "1" : "0",
         std::to_string(rope::sim::omplStatusIndex(r.status)), "0", exact ? omplReal(s.cost_m) : "",
         exact ? omplReal(s.cost_found_m) : "", omplReal(s.find_s), omplReal(s.shorten_s),
         u(r.seed), u(s.iterations), u(s.nodes_a_found + s.nodes_b_found), u(s.nodes_a + s.nodes_b),
         u(s.waypoints_found), u(s.waypoints), u(s.segment_checks), u(s.point_checks)});
    most = std::max(most, p.runs.size());
  }
  log.runs_per_planner = most;
  for (const auto& n : order) log.planners.push_back(std::move(planners[n]));
  return log;
}

// The command line.
struct Flags {
  std::string out_dir;
  bool quick = false;
  std::string worlds_text;
  std::string worlds_dir = std::string(ROPE_SOURCE_DIR) + "/worlds";
  std::string map_dir = std::string(ROPE_SOURCE_DIR) + "/worlds/maps";
  std::size_t seeds = 0;
  std::string shard_text;
  std::vector<std::string> merge_dirs;
  std::string config_file, budgets_text, iterations_text, deltas_text, speeds_text;
  double time_limit_s = 0.0;
};

void addFlags(CLI::App& app, Flags& f) {
  app.add_option("--out", f.out_dir, "output directory (created)")->required();
  app.add_flag("--quick", f.quick,
               "few seeds and sweep points (minutes on 2 cores) instead of the paper's sample "
               "counts (hours: use --shard on a cluster)");
  app.add_option("--worlds", f.worlds_text, "comma-separated world names (default env1,env2,env3)");
  app.add_option("--worlds-dir", f.worlds_dir, "directory of the scenario files")
      ->capture_default_str();
  app.add_option("--map-dir", f.map_dir, "directory of the maps, MAP_DIR/<world>/map.bt")
      ->capture_default_str();
  app.add_option("--seeds", f.seeds, "seeds of every experiment (0: the mode's counts)")
      ->capture_default_str();
  app.add_option("--config", f.config_file,
                 "YAML file of experiment settings over the mode's (keys as in verdicts.json's "
                 "config: worlds, fig6_seeds, fig6_budgets_s, fig7_seeds, fig7_iterations, "
                 "delta_seeds, deltas_m, speeds_mps, delta_m, time_limit_s); flags override it");
  app.add_option("--fig6-budgets", f.budgets_text,
                 "Fig. 6's budgets, seconds, comma-separated (0: Informed RRT*'s first path)");
  app.add_option("--fig7-iterations", f.iterations_text,
                 "Fig. 7's iteration counts of every shortener, comma-separated");
  app.add_option("--deltas", f.deltas_text,
                 "the delta values of Figs. 8-11, metres, comma-separated");
  app.add_option("--speeds", f.speeds_text, "the UAV speeds of Figs. 10-11, m/s, comma-separated");
  app.add_option("--time-limit", f.time_limit_s, "deadline of every non-anytime run, seconds");
  app.add_option("--shard", f.shard_text,
                 "K/N: run only the jobs whose index is K-1 modulo N (K in 1..N) and write "
                 "OUT/runs.csv and OUT/shard.json; combine the N outputs with --merge");
  app.add_option("--merge", f.merge_dirs,
                 "shard output directories to combine into OUT's outputs (no run is made)");
}

// The mode's settings, then the YAML file's, then the flags'.
PaperConfig configOf(CLI::App& app, const Flags& f) {
  using rope::sim::parseDoubles;
  PaperConfig cfg = f.quick ? PaperConfig::quick() : PaperConfig::full();
  if (!f.config_file.empty()) cfg.applyYaml(f.config_file);
  if (!f.worlds_text.empty()) cfg.worlds = rope::sim::bench::splitList(f.worlds_text);
  if (cfg.worlds.empty()) throw InputError("", "--worlds", f.worlds_text, "no world named");
  if (f.seeds > 0) cfg.fig6_seeds = cfg.fig7_seeds = cfg.delta_seeds = f.seeds;
  if (!f.budgets_text.empty())
    cfg.fig6_budgets_s = parseDoubles(f.budgets_text, "--fig6-budgets", 1, 1000);
  if (!f.deltas_text.empty()) cfg.deltas = parseDoubles(f.deltas_text, "--deltas", 1, 10'000);
  if (!f.speeds_text.empty()) cfg.speeds_mps = parseDoubles(f.speeds_text, "--speeds", 1, 1000);
  if (!f.iterations_text.empty()) {
    cfg.fig7_iterations.clear();
    for (const double v : parseDoubles(f.iterations_text, "--fig7-iterations", 1, 1000)) {
      if (!(v >= 1.0 && v <= 1e7) || v != std::floor(v)) {
        throw InputError("", "--fig7-iterations", f.iterations_text,
                         "expected integers in [1, 10000000]");
      }
      cfg.fig7_iterations.push_back(static_cast<std::uint64_t>(v));
    }
  }
  rope::sim::checkFlag(app, "--time-limit", f.time_limit_s, rope::sim::limits::kTimeLimit_s);
  if (app.count("--time-limit")) cfg.time_limit_s = f.time_limit_s;
  // Flags are checked against the same ranges as the file (the field named as in the file).
  cfg.validate(f.config_file.empty() ? "command line" : f.config_file + " and the command line");
  return cfg;
}

// --shard K/N as {K, N}; {0, 0} without it.
std::pair<std::size_t, std::size_t> shardOf(const Flags& f) {
  if (f.shard_text.empty()) return {0, 0};
  const std::string& t = f.shard_text;
  const auto slash = t.find('/');
  char* end = nullptr;
  const std::string a = t.substr(0, slash);
  const std::string b = slash == std::string::npos ? "" : t.substr(slash + 1);
  const std::size_t k = std::strtoul(a.c_str(), &end, 10);
  const bool ok_a =
      !a.empty() && *end == '\0' && a.find_first_not_of("0123456789") == std::string::npos;
  const std::size_t n = std::strtoul(b.c_str(), &end, 10);
  const bool ok_b =
      !b.empty() && *end == '\0' && b.find_first_not_of("0123456789") == std::string::npos;
  if (!ok_a || !ok_b || n < 1 || n > 100'000 || k < 1 || k > n) {
    throw InputError("", "--shard", t, "expected K/N with 1 <= K <= N <= 100000");
  }
  if (!f.merge_dirs.empty()) throw InputError("", "--shard", t, "not with --merge");
  return {k, n};
}

// An earlier run's outputs go first, so that a failed run leaves none of them behind.
void removeEarlierOutputs(const fs::path& out) {
  using namespace rope::sim;
  removeStaleOutputs(
      out, {"runs.csv", "shard.json", "verdicts.json", "paper.png", "fig6.png", "fig7.png",
            "fig8.png", "fig9.png", "fig10.png", "fig11.png", "delta_model.json"});
  // The OMPL logs likewise (one per world, in OUT/ompl).
  if (std::error_code ec; fs::is_directory(out / "ompl", ec)) {
    for (const auto& entry : fs::directory_iterator(out / "ompl", ec)) {
      if (entry.path().extension() != ".log" || !fs::is_regular_file(entry.symlink_status()))
        continue;
      fs::remove(entry.path(), ec);
      if (ec)
        throw OutputError(entry.path().string(),
                          "cannot remove the output of an earlier run: " + ec.message());
    }
  }
}

// The experiment of the shards (their shard.json's "config", `expected`) into `cfg` and `quick`.
void configOfShards(const json& expected, const std::string& file, PaperConfig& cfg, bool& quick) {
  try {
    cfg.worlds = expected.at("worlds").get<std::vector<std::string>>();
    cfg.delta_m = expected.at("delta_m").get<double>();
    cfg.fig6_seeds = expected.at("fig6_seeds").get<std::size_t>();
    cfg.fig6_budgets_s = expected.at("fig6_budgets_s").get<std::vector<double>>();
    cfg.fig7_seeds = expected.at("fig7_seeds").get<std::size_t>();
    cfg.fig7_iterations = expected.at("fig7_iterations").get<std::vector<std::uint64_t>>();
    cfg.delta_seeds = expected.at("delta_seeds").get<std::size_t>();
    cfg.deltas = expected.at("deltas_m").get<std::vector<double>>();
    cfg.speeds_mps = expected.at("speeds_mps").get<std::vector<double>>();
    cfg.time_limit_s = expected.at("time_limit_s").get<double>();
    quick = expected.at("mode").get<std::string>() == "quick";
  } catch (const json::exception& e) {
    throw InputError(file, "config", "", std::string("incomplete: ") + e.what());
  }
}

// --merge: the runs of every shard, which must come from one experiment and together hold every
// job once; `cfg` and `quick` become that experiment's.
std::vector<rope::sim::RunRecord> mergeShards(const std::vector<std::string>& merge_dirs,
                                              PaperConfig& cfg, bool& quick, json& shards) {
  std::vector<rope::sim::RunRecord> runs;
  json expected;
  std::set<std::size_t> seen;
  std::size_t n = 0;
  for (const auto& d : merge_dirs) {
    const fs::path sj = fs::path(d) / "shard.json";
    std::ifstream in(sj);
    if (!in) throw InputError(sj.string(), "", "", "cannot be read (not a --shard output?)");
    json s;
    try {
      s = json::parse(in);
    } catch (const json::exception& e) {
      throw InputError(sj.string(), "", "", std::string("unreadable: ") + e.what());
    }
    if (!s.contains("config") || !s.contains("shard") || !s.contains("of")) {
      throw InputError(sj.string(), "config", "", "missing config, shard or of");
    }
    std::size_t k = 0, of = 0;
    try {
      k = s["shard"].get<std::size_t>();
      of = s["of"].get<std::size_t>();
    } catch (const json::exception& e) {
      throw InputError(sj.string(), "shard", "", std::string("not a number: ") + e.what());
    }
    if (expected.is_null()) {
      expected = s["config"];
      n = of;
    } else if (s["config"] != expected || of != n) {
      throw InputError(sj.string(), "config", "",
                       "another experiment than " + merge_dirs.front() + "'s");
    }
    if (!seen.insert(k).second)
      throw InputError(sj.string(), "shard", std::to_string(k), "given twice");
    shards.push_back(s);
    const fs::path csv = fs::path(d) / "runs.csv";
    std::ifstream cin(csv);
    if (!cin) throw InputError(csv.string(), "", "", "cannot be read");
    auto part = rope::sim::readRunsCsv(cin, csv.string());
    runs.insert(runs.end(), part.begin(), part.end());
  }
  if (seen.size() != n) {
    throw InputError("", "--merge", std::to_string(seen.size()) + " shards",
                     "the experiment has " + std::to_string(n) + " shards");
  }
  configOfShards(expected, (fs::path(merge_dirs.front()) / "shard.json").string(), cfg, quick);
  return runs;
}

// The jobs of this process (all of them, or this shard's), one at a time, with progress and the
// time left (Progress's, from the jobs' weights).
std::vector<rope::sim::RunRecord> runJobs(const PaperConfig& cfg, const Flags& f,
                                          std::pair<std::size_t, std::size_t> shard) {
  using namespace rope::sim;
  const auto [shard_k, shard_n] = shard;
  auto jobs = rope::paper::paperJobs(cfg);
  std::vector<rope::paper::Job> mine;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (shard_n == 0 || i % shard_n == shard_k - 1) mine.push_back(std::move(jobs[i]));
  }
  double total_weight = 0.0;
  for (const auto& j : mine) total_weight += j.weight;
  std::cout << "rope_paper: " << mine.size() << " jobs"
            << (shard_n ? " (shard " + f.shard_text + ")" : std::string()) << " on "
            << cfg.worlds.size() << " worlds, " << (f.quick ? "quick" : "full") << " mode\n";
  std::vector<RunRecord> runs;
  std::map<std::string, BenchWorld> worlds;
  Progress progress("rope_paper", total_weight);
  double done_weight = 0.0;
  for (const auto& j : mine) {
    auto it = worlds.find(j.world);
    if (it == worlds.end()) {
      const fs::path bin_dir = fs::canonical("/proc/self/exe").parent_path();
      it = worlds
               .emplace(j.world, loadBenchWorld(j.world, f.worlds_dir, f.map_dir,
                                                bin_dir / "rope_map", std::cout))
               .first;
    }
    auto recs = j.run(it->second);
    runs.insert(runs.end(), recs.begin(), recs.end());
    done_weight += j.weight;
    progress.update(done_weight, j.experiment + " " + j.world);  // with the time left
  }
  progress.finish();
  return runs;
}

// The report of a whole experiment: the verdicts, an OMPL log per world, the figures, and a
// summary on stdout.
void writeReport(const fs::path& out, const std::vector<rope::sim::RunRecord>& runs,
                 const PaperConfig& cfg, bool quick, const Flags& f, const json& shards,
                 const rope::sim::RunStamp& stamp, double total_s) {
  using namespace rope::sim;
  // The queries' straight distances (claim (e)), from the scenarios.
  std::vector<double> start_goal_m;
  for (const auto& w : cfg.worlds) {
    const Scenario sc = parseScenario((fs::path(f.worlds_dir) / (w + ".yaml")).string());
    start_goal_m.push_back((sc.home - sc.mission_end).norm());
  }
  json verdicts = rope::paper::computeVerdicts(runs, cfg, start_goal_m);
  verdicts["stamp"] = stampJson(stamp);
  verdicts["config"] = configJson(cfg, quick);
  verdicts["runs"] = runs.size();
  verdicts["wall_s"] = total_s;  // of this process: the merge alone after --merge
  if (!shards.empty()) verdicts["merged_shards"] = shards;
  fs::create_directories(out / "ompl");
  for (const auto& w : cfg.worlds) {
    const auto log =
        omplLog(w, runs, stamp, (fs::path(f.worlds_dir) / (w + ".yaml")).string(), total_s);
    writeFileAtomically((out / "ompl" / (w + ".log")).string(),
                        [&](std::ostream& o) { writeOmplBenchmarkLog(o, log); });
  }
  rope::paper::writeFigures(out.string(), runs, cfg, verdicts, stamp);
  json model = rope::paper::deltaModelJson(runs, cfg, start_goal_m);
  if (!model["points"].empty()) {
    model["fitted_from"]["stamp"] = stampJson(stamp);
    writeFileAtomically((out / "delta_model.json").string(),
                        [&](std::ostream& o) { o << model.dump(2) << "\n"; });
  }
  writeFileAtomically((out / "verdicts.json").string(),
                      [&](std::ostream& o) { o << verdicts.dump(2) << "\n"; });
  for (const auto& c : verdicts["claims"]) {
    std::cout << "(" << c["id"].get<std::string>() << ") " << c["verdict"].get<std::string>()
              << ": " << c["claim"].get<std::string>()
              << "\n    ours: " << c["ours"].get<std::string>() << "\n";
  }
  if (shards.empty()) {
    std::cout << "rope_paper: " << runs.size() << " runs in " << std::fixed << std::setprecision(1)
              << total_s << " s; outputs in " << out.string() << "\n";
  } else {
    double shard_s = 0.0;
    for (const auto& sh : shards) shard_s += sh.value("wall_s", 0.0);
    std::cout << "rope_paper: " << runs.size() << " runs merged from " << shards.size()
              << " shards (" << std::fixed << std::setprecision(1) << shard_s
              << " s of shard wall time); outputs in " << out.string() << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rope::sim;
  CLI::App app{
      "Regenerates the evaluation of RRT-Rope (Petit and Lussier Desbiens, SMC 2021, Sec. V): "
      "runs the experiments of Figs. 6-11 on the worlds' committed maps and writes, in OUT: "
      "runs.csv (one line per run), ompl/<world>.log (OMPL's benchmark log, for "
      "ompl_benchmark_statistics.py and Planner Arena), fig6.png ... fig11.png, paper.png (the "
      "charts and the verdicts), verdicts.json (each claim (a)-(f): the paper's statement, "
      "our numbers, holds / holds partly / does not hold) and delta_model.json (delta* per "
      "query distance and speed, for delta: auto; worlds/delta_model.json is a copy). Runs "
      "one job at a time (their timings are what is charted)."};
  Flags f;
  addFlags(app, f);
  if (const auto code = parseCommandLine(app, argc, argv, "rope_paper")) return *code;

  return runMain("rope_paper", [&]() {
    checkUnsignedFlag(app, "--seeds", 100'000);
    createOutputDir(f.out_dir);
    const fs::path out(f.out_dir);
    const RunStamp stamp =
        RunStamp::now(rope::buildCommit(), std::vector<std::string>(argv, argv + argc));
    PaperConfig cfg = configOf(app, f);
    const auto shard = shardOf(f);
    removeEarlierOutputs(out);
    const auto t0 = std::chrono::steady_clock::now();
    bool quick = f.quick;
    json shards = json::array();
    std::vector<RunRecord> runs = f.merge_dirs.empty()
                                      ? runJobs(cfg, f, shard)
                                      : mergeShards(f.merge_dirs, cfg, quick, shards);
    sortRecords(runs, cfg.worlds);
    writeFileAtomically((out / "runs.csv").string(),
                        [&](std::ostream& o) { writeRunsCsv(o, runs); });
    const double total_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (shard.second > 0) {
      const json s = {{"shard", shard.first},
                      {"of", shard.second},
                      {"config", configJson(cfg, quick)},
                      {"stamp", stampJson(stamp)},
                      {"wall_s", total_s}};
      writeFileAtomically((out / "shard.json").string(),
                          [&](std::ostream& o) { o << s.dump(2) << "\n"; });
      std::cout << "rope_paper: shard " << f.shard_text << ": " << runs.size() << " runs in "
                << total_s << " s -> " << (out / "runs.csv").string() << "\n";
      return 0;
    }
    writeReport(out, runs, cfg, quick, f, shards, stamp, total_s);
    return 0;
  });
}
