// rope_bench_planner: RRT-Rope against its OMPL peers on the lidar-built maps of the worlds, on
// one and the same checker (PlanningMap). Prints a table of medians and quartiles on stdout,
// writes one CSV line per run, and can update worlds/best_known/<world>.json.
#include "rope/planner/planner_registry.h"
#include "rope/planner/rrt_rope.h"
#include "bench_stats.h"
#include "build_info.h"
#include "cli_parse.h"
#include "rope/sim/core/atomic_file.h"
#include "rope/sim/core/cli.h"
#include "rope/sim/core/limits.h"
#include "rope/records/ompl_benchmark_log.h"
#include "rope/records/run_stamp.h"
#ifdef ROPE_HAVE_CHARTS
#include "rope/charts/chart.h"
#include "paper_report.h"
#endif
#include "rope/sim/core/errors.h"
#include "rope/records/experiment.h"
#include "rope/sim/map/planning_map.h"
#include "rope/sim/scenario/scenario.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using rope::planner::PlannerStatus;
using rope::planner::Vec3;
using rope::sim::InputError;

struct Method {
  std::string label;    // as printed: "rrt-rope d=0.6"
  std::string planner;  // registry name
  double delta_m;
  bool anytime;
  std::uint32_t restarts = 0;  // RrtRopeOptions::restarts (rrt-rope only)
  bool taut = false;           // ShortenOptions::taut_corners (rrt-rope only)
  bool informed = false;       // RrtRopeOptions::informed_continuation (rrt-rope only)
  std::string departure{};     // --rope-departures token (rrt-rope only), empty for none
};

// The departures of the default rope shortening from the paper's Algorithms 1-2 (see
// ShortenOptions::paperExact), one at a time: "no-X" is the default with X off, "paper+X" the
// paper-exact preset with X on. X: restart (the default continues at i + 1 and repeats passes;
// "no-restart" is not a token: "restart" turns the paper's restart on in the default), gain
// (min_gain_m), refine (corner refinement), shift (wrap shifts).
const std::vector<std::string>& departureTokens() {
  static const std::vector<std::string> tokens{"restart",      "no-gain",    "no-refine",
                                               "no-shift",     "paper+continue", "paper+gain",
                                               "paper+refine", "paper+shift"};
  return tokens;
}

rope::planner::ShortenOptions withDeparture(const std::string& token, double delta_m) {
  using rope::planner::ShortenOptions;
  const ShortenOptions defaults;
  if (token.rfind("paper+", 0) != 0) {
    ShortenOptions o = defaults;
    if (token == "restart") o.restart_after_shortcut = true;
    if (token == "no-gain") o.min_gain_m = 0.0;
    if (token == "no-refine") o.refine_corners = false;
    if (token == "no-shift") o.shift_wraps_m = 0.0;
    return o;
  }
  ShortenOptions o = ShortenOptions::paperExact(delta_m);
  if (token == "paper+continue") {  // continue at i + 1, passes until one gains <= the ratio
    o.restart_after_shortcut = false;
    o.converge = true;
    o.max_passes = 1000;
  }
  if (token == "paper+gain") o.min_gain_m = defaults.min_gain_m;
  if (token == "paper+refine") {
    o.converge = true;
    o.refine_corners = true;
  }
  if (token == "paper+shift") {
    o.converge = true;
    o.shift_wraps_m = defaults.shift_wraps_m;
  }
  return o;
}

struct Run {
  std::string world;
  std::string method;
  std::uint64_t seed;
  PlannerStatus status;
  rope::planner::PlannerStats stats;
};

using rope::sim::bench::median;
using rope::sim::bench::quantile;
using rope::sim::bench::splitList;

// The stored best-known cost, when it was measured on the map with this hash (costs on another
// map are not comparable: another lidar run, mapper or checker).
std::optional<double> readBestKnown(const fs::path& file, const std::string& map_hash) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  try {
    const auto j = nlohmann::json::parse(in);
    const double c = j.at("cost_m").get<double>();
    if (!std::isfinite(c) || c <= 0.0) throw InputError(file.string(), "cost_m", std::to_string(c), "must be positive");
    const std::string stored = j.value("map_fnv1a64", std::string());
    if (stored != map_hash) {
      std::cout << file.string() << ": measured on another map (map_fnv1a64 '" << stored
                << "', this map " << map_hash << "): not used; this run's best is the reference\n";
      return std::nullopt;
    }
    return c;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string(), "cost_m", "", std::string("unreadable best-known file: ") + e.what());
  }
}

rope::planner::PlanResult runOne(const rope::sim::BenchWorld& w, const Method& m, std::uint64_t seed,
                                 double time_limit_s, double anytime_budget_s) {
  std::unique_ptr<rope::planner::Planner> planner;
  if (m.planner == "rrt-rope" && !m.departure.empty()) {
    rope::planner::RrtRopeOptions o;
    o.delta_m = m.delta_m;
    o.seed = seed;
    o.shortening = withDeparture(m.departure, m.delta_m);
    planner = std::make_unique<rope::planner::RrtRope>(o, m.planner);
  } else if (m.planner == "rrt-rope" && (m.restarts > 0 || m.taut || m.informed)) {
    rope::planner::RrtRopeOptions o;
    o.delta_m = m.delta_m;
    o.seed = seed;
    o.restarts = m.restarts;
    o.shortening.taut_corners = m.taut;
    o.informed_continuation = m.informed;
    planner = std::make_unique<rope::planner::RrtRope>(o, m.planner);
  } else {
    planner = rope::planner::makePlanner(m.planner, {m.delta_m, seed});
  }
  const auto termination = rope::planner::TerminationCondition::afterSeconds(
      m.anytime ? anytime_budget_s : time_limit_s);
  // The return flight: from the mission's end back home.
  return planner->solve(w.checker(), w.start, w.goal, termination);
}

// Least-squares slope of log(y) against log(x).
double logLogSlope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double lx = std::log(x[i]);
    const double ly = std::log(y[i]);
    sx += lx; sy += ly; sxx += lx * lx; sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}


// Where the OMPL log of `world` goes: FILE itself for a single world, else FILE with ".<world>"
// before its extension (the log format holds one experiment, one world, per file).
std::string omplLogPath(const std::string& file, const std::string& world, std::size_t n_worlds) {
  if (n_worlds <= 1) return file;
  const fs::path p(file);
  return (p.parent_path() / (p.stem().string() + "." + world + p.extension().string())).string();
}

std::string vecText(const Vec3& v) {
  std::ostringstream out;
  out << std::setprecision(10) << v.x() << " " << v.y() << " " << v.z();
  return out.str();
}

// One world's runs as an OMPL benchmark log (rope/records/ompl_benchmark_log.h): one planner per
// method, one row per seed, the best cost over time as progress data when a method records it.
rope::sim::OmplBenchmarkLog omplLog(const std::string& world, const std::vector<Method>& methods,
                                    const std::vector<Run>& runs,
                                    const rope::sim::RunStamp& stamp, const std::string& map_file,
                                    const std::string& map_hash, const Vec3& start,
                                    const Vec3& goal, std::size_t seeds, double time_limit_s,
                                    double anytime_budget_s, double total_s) {
  using rope::sim::omplReal;
  rope::sim::OmplBenchmarkLog log;
  log.version = stamp.commit;
  log.experiment = "rope_bench_planner_" + world;
  log.properties = {{"rope_commit", "TEXT", stamp.commit},
                    {"rope_command", "TEXT", stamp.command},
                    {"rope_world", "TEXT", world},
                    {"rope_map", "TEXT", map_file},
                    {"rope_map_fnv1a64", "TEXT", map_hash},
                    {"rope_start", "TEXT", vecText(start)},
                    {"rope_goal", "TEXT", vecText(goal)}};
  log.host = stamp.host;
  log.date = stamp.date_utc;
  std::ostringstream setup;
  setup << "rope_bench_planner: the return flight mission_end -> home of world " << world
        << " on its lidar-built map, one PlanningMap checker (scenario radius + margin) for every "
           "planner\n"
        << "map: " << map_file << " (FNV-1a 64 " << map_hash << ")\n"
        << "start: " << vecText(start) << "\ngoal: " << vecText(goal) << "\n"
        << "commit: " << stamp.commit << "\ncommand: " << stamp.command << "\n";
  log.setup = setup.str();
  log.cpu_info = stamp.cpu + "\n";
  log.seed = 1;
  log.time_limit_s = time_limit_s;
  log.memory_limit_mb = 0.0;
  log.runs_per_planner = seeds;
  log.total_time_s = total_s;
  const auto u = [](std::uint64_t v) { return std::to_string(v); };
  for (const auto& m : methods) {
    rope::sim::OmplLogPlanner p;
    p.name = m.label;
    std::ostringstream d;
    d << m.delta_m;
    p.common = {{"planner", m.planner},
                {"delta_m", d.str()},
                {"restarts", std::to_string(m.restarts)},
                {"taut_corners", m.taut ? "1" : "0"},
                {"time_limit_s", omplReal(m.anytime ? anytime_budget_s : time_limit_s)}};
    p.run_properties = {"time REAL", "solved BOOLEAN", "status ENUM", "approximate solution BOOLEAN",
                        "solution length REAL", "first solution length REAL", "find time REAL",
                        "shorten time REAL", "seed INTEGER", "iterations INTEGER",
                        "samples INTEGER", "graph states INTEGER", "tree a nodes INTEGER",
                        "tree b nodes INTEGER", "first solution waypoints INTEGER",
                        "waypoints INTEGER", "segment checks INTEGER",
                        "shorten segment checks INTEGER", "point checks INTEGER",
                        "shortcuts INTEGER", "shorten passes INTEGER"};
    bool any_progress = false;
    std::vector<std::vector<std::vector<std::string>>> progress;
    for (const auto& r : runs) {
      if (r.world != world || r.method != m.label) continue;
      const auto& s = r.stats;
      const bool exact = r.status == PlannerStatus::kExact;
      p.runs.push_back({omplReal(s.find_s + s.shorten_s), exact ? "1" : "0",
                        std::to_string(rope::sim::omplStatusIndex(r.status)), "0",
                        exact ? omplReal(s.cost_m) : "", exact ? omplReal(s.cost_found_m) : "",
                        omplReal(s.find_s), omplReal(s.shorten_s), u(r.seed), u(s.iterations),
                        u(s.samples), u(s.nodes_a + s.nodes_b), u(s.nodes_a), u(s.nodes_b),
                        u(s.waypoints_found), u(s.waypoints), u(s.segment_checks),
                        u(s.shorten_segment_checks), u(s.point_checks), u(s.shortcuts),
                        u(s.shorten_passes)});
      std::vector<std::vector<std::string>> series;
      for (const auto& c : s.cost_over_time) {
        // The progress table is keyed by (run, time): a second cost at the same time replaces it.
        const std::string t = omplReal(c.t_s);
        if (!series.empty() && series.back()[0] == t) series.pop_back();
        series.push_back({t, omplReal(c.cost_m)});
      }
      any_progress = any_progress || !series.empty();
      progress.push_back(std::move(series));
    }
    if (any_progress) {
      p.progress_properties = {"time REAL", "best cost REAL"};
      p.progress = std::move(progress);
    }
    log.planners.push_back(std::move(p));
  }
  return log;
}

#ifdef ROPE_HAVE_CHARTS
// Fig. 9 of the paper for one world: processing time (find, shorten, total), path cost, and cost
// against total time, each over delta, as the moving average of `window` runs (ordered by delta)
// with its standard deviation shaded; the runs themselves as dots. Exact runs of the plain
// RRT-Rope methods (one per --deltas value) only. Times span orders of magnitude over delta: they
// are drawn on log axes, their moving average and deviation taken on log10(time) (a geometric
// mean, times/divided by the geometric standard deviation), which is what a log axis shows.
void writeFig9(const std::string& path, const std::string& world, const std::vector<Method>& methods,
               const std::vector<Run>& runs, std::size_t seeds, std::size_t window,
               const rope::sim::RunStamp& stamp) {
  namespace ch = rope::charts;
  std::vector<double> delta, find_ms, shorten_ms, total_ms, cost;
  std::size_t failed = 0;
  for (const auto& r : runs) {
    if (r.world != world) continue;
    const auto m = std::find_if(methods.begin(), methods.end(),
                                [&](const Method& x) { return x.label == r.method; });
    if (m == methods.end() || m->planner != "rrt-rope" || m->restarts != 0 || m->taut ||
        m->informed) {
      continue;
    }
    if (r.status != PlannerStatus::kExact) {
      ++failed;
      continue;
    }
    delta.push_back(m->delta_m);
    find_ms.push_back(1e3 * r.stats.find_s);
    shorten_ms.push_back(1e3 * r.stats.shorten_s);
    total_ms.push_back(1e3 * (r.stats.find_s + r.stats.shorten_s));
    cost.push_back(r.stats.cost_m);
  }
  if (delta.size() < 2) {
    throw rope::sim::OutputError(path, "Fig. 9 needs at least 2 exact RRT-Rope runs on " + world +
                                           " (got " + std::to_string(delta.size()) + ")");
  }
  if (window == 0) window = 3 * seeds;
  rope::paper::Fig9Data data;
  data.world = world;
  data.delta = std::move(delta);
  data.find_ms = std::move(find_ms);
  data.shorten_ms = std::move(shorten_ms);
  data.total_ms = std::move(total_ms);
  data.cost = std::move(cost);
  data.failed = failed;
  const std::string avg = "moving average of " + std::to_string(window) + " runs, +/- 1 s.d. shaded";
  std::vector<ch::Chart> panels;
  try {
    panels = rope::paper::fig9Panels(data, window);
  } catch (const ch::ChartError& e) {
    throw rope::sim::OutputError(path, e.what());
  }

  ch::FigureOptions f;
  f.width_px = 2400;
  f.height_px = 800;
  f.columns = 3;
  std::ostringstream title;
  title << "Fig. 9, RRT-Rope on " << world << ": delta trades processing time for path cost ("
        << data.delta.size() << " exact runs" << (failed ? ", " + std::to_string(failed) + " failed" : "")
        << "; " << avg << ")";
  f.title = title.str();
  f.footer = rope::paper::stampFooter(stamp);
  rope::paper::writeFigure(path, panels, f);
}
#endif

// The command line.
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
    return splitList(growth ? growth_text : worlds_text);
  }
};

void addFlags(CLI::App& app, Settings& s) {
  app.add_option("--worlds", s.worlds_text, "comma-separated world names")->capture_default_str();
  app.add_option("--worlds-dir", s.worlds_dir, "directory of the scenario files")->capture_default_str();
  app.add_option("--map-dir", s.map_dir, "directory of the maps, MAP_DIR/<world>/map.bt")->capture_default_str();
  app.add_option("--best-known-dir", s.best_dir, "directory of <world>.json best-known costs")->capture_default_str();
  app.add_option("--seeds", s.seeds, "seeds per method and world (1..N)")->capture_default_str();
  app.add_option("--deltas", s.deltas_text, "RRT-Rope delta values, metres")->capture_default_str();
  app.add_option("--rope-variants", s.rope_variants_text,
                 "more RRT-Rope settings at the first delta: R (that many restarts, "
                 "RrtRopeOptions::restarts), R+taut (and taut corners), R+informed (and the "
                 "paper's Sec. VI informed continuation) or R+taut+informed, comma-separated")
      ->capture_default_str();
  app.add_option("--rope-departures", s.departures_text,
                 "RRT-Rope at the first delta with one departure from the paper toggled: "
                 "restart, no-gain, no-refine, no-shift (the default with it off) or "
                 "paper+continue, paper+gain, paper+refine, paper+shift (the paper-exact preset "
                 "with it on), comma-separated")
      ->capture_default_str();
  app.add_option("--peers", s.peers_text, "other planners (see rope_plan --help); empty for none")->capture_default_str();
  app.add_option("--time-limit", s.time_limit_s, "deadline of each non-anytime run, seconds")->capture_default_str();
  app.add_option("--anytime-budget", s.anytime_budget_s, "budget of InformedRRT* and BIT*, seconds")->capture_default_str();
  app.add_option("--csv", s.csv_path, "write one line per run here");
  app.add_option("--anytime-csv", s.anytime_csv_path,
                 "write the best cost over time here: world,method,seed,t_s,cost_m, one line per "
                 "improvement (RRT-Rope with restarts)");
  app.add_option("--ompl-log", s.ompl_log_path,
                 "write the runs in OMPL's benchmark log format here (ompl_benchmark_statistics.py "
                 "makes Planner Arena's database of it), stamped with the commit, host, CPU, date "
                 "and command; with several worlds, one file per world: FILE with .<world> before "
                 "its extension");
  app.add_option("--fig9", s.fig9_path,
                 "draw the paper's Fig. 9 (processing time, path cost, and cost against time over "
                 "delta, moving average with the standard deviation shaded) from the plain "
                 "RRT-Rope runs, as PNG; with several worlds, FILE with .<world> before its "
                 "extension");
  app.add_option("--fig9-window", s.fig9_window,
                 "runs in each moving average of --fig9, ordered by delta (0: 3 x --seeds)")
      ->capture_default_str();
  app.add_option("--delta-sweep", s.delta_sweep_text,
                 "FROM:TO:N, N evenly spaced RRT-Rope delta values from FROM to TO metres "
                 "(instead of --deltas), e.g. 0.05:2.05:41 as in the paper");
  app.add_flag("--update-best-known", s.update_best,
               "lower BEST_KNOWN_DIR/<world>.json to the best cost of this run");
  app.add_option("--long-runs", s.long_runs, "extra InformedRRT* runs per world for the best-known")->capture_default_str();
  app.add_option("--long-budget", s.long_budget_s, "budget of each extra InformedRRT* run, seconds")->capture_default_str();
  app.add_flag("--growth", s.growth, "growth mode: RRT-Rope over the depth worlds, fitted exponents");
  app.add_option("--growth-worlds", s.growth_text, "worlds of the growth mode")->capture_default_str();
}

// The ranges of the numeric flags.
void checkSettings(CLI::App& app, const Settings& s) {
  using namespace rope::sim;
  checkUnsignedFlag(app, "--seeds", 1'000'000);
  checkUnsignedFlag(app, "--fig9-window", 1'000'000);
  checkUnsignedFlag(app, "--long-runs", 1'000'000);
  if (s.seeds == 0) throw InputError("", "--seeds", "0", "must be at least 1");
  checkFlag(app, "--time-limit", s.time_limit_s, limits::kTimeLimit_s);
  checkFlag(app, "--anytime-budget", s.anytime_budget_s, limits::kTimeLimit_s);
  checkFlag(app, "--long-budget", s.long_budget_s, limits::kTimeLimit_s);
}

// --deltas, or the FROM:TO:N of --delta-sweep in its place.
std::vector<double> parseDeltas(const Settings& s) {
  using namespace rope::sim;
  std::vector<double> deltas;
  for (const auto& d : splitList(s.deltas_text)) {
    char* end = nullptr;
    const double v = std::strtod(d.c_str(), &end);
    if (end == d.c_str() || *end != '\0') throw InputError("", "--deltas", d, "expected numbers");
    checkRange(limits::kDelta_m, v, d, "", "--deltas");
    deltas.push_back(v);
  }
  const std::string& sweep = s.delta_sweep_text;
  if (sweep.empty()) return deltas;
  const auto colon1 = sweep.find(':');
  const auto colon2 = colon1 == std::string::npos ? colon1 : sweep.find(':', colon1 + 1);
  if (colon2 == std::string::npos) throw InputError("", "--delta-sweep", sweep, "expected FROM:TO:N");
  const std::string a = sweep.substr(0, colon1);
  const std::string b = sweep.substr(colon1 + 1, colon2 - colon1 - 1);
  const std::string c = sweep.substr(colon2 + 1);
  char* end = nullptr;
  const double from = std::strtod(a.c_str(), &end);
  if (a.empty() || *end != '\0') throw InputError("", "--delta-sweep", sweep, "FROM is not a number");
  const double to = std::strtod(b.c_str(), &end);
  if (b.empty() || *end != '\0') throw InputError("", "--delta-sweep", sweep, "TO is not a number");
  const unsigned long n = std::strtoul(c.c_str(), &end, 10);
  if (c.empty() || *end != '\0' || n < 2 || n > 10'000) {
    throw InputError("", "--delta-sweep", sweep, "N must be an integer in [2, 10000]");
  }
  checkRange(limits::kDelta_m, from, a, "", "--delta-sweep");
  checkRange(limits::kDelta_m, to, b, "", "--delta-sweep");
  if (!(from < to)) throw InputError("", "--delta-sweep", sweep, "FROM must be below TO");
  deltas.clear();
  for (unsigned long k = 0; k < n; ++k) {
    // Rounded to 1e-6 m so that the labels read as typed (0.1, not 0.10000000000000001).
    const double d = from + (to - from) * static_cast<double>(k) / static_cast<double>(n - 1);
    deltas.push_back(std::round(d * 1e6) / 1e6);
  }
  return deltas;
}

// The methods of the run, in table order: RRT-Rope at each delta, its variants and departures
// at the first delta, then the peers.
std::vector<Method> buildMethods(const Settings& s, const std::vector<double>& deltas) {
  std::vector<Method> methods;
  for (const double d : deltas) {
    std::ostringstream label;
    label << "rrt-rope d=" << d;
    methods.push_back({label.str(), "rrt-rope", d, false});
  }
  // More RRT-Rope settings at the first delta: "R" restarts (escape from local minima),
  // "R+taut" restarts and taut corners on the kept path; "0+taut" taut corners alone.
  for (const auto& v : splitList(s.rope_variants_text)) {
    if (deltas.empty()) break;
    std::string r = v;
    auto suffix = [&r](const std::string& tail) {
      if (r.size() <= tail.size() || r.compare(r.size() - tail.size(), tail.size(), tail) != 0) {
        return false;
      }
      r.resize(r.size() - tail.size());
      return true;
    };
    const bool informed = suffix("+informed");
    const bool taut = suffix("+taut");
    char* end = nullptr;
    const unsigned long n = std::strtoul(r.c_str(), &end, 10);
    if (r.empty() || end == r.c_str() || *end != '\0' || n > 1000) {
      throw InputError("", "--rope-variants", v,
                       "expected R, R+taut, R+informed or R+taut+informed with R in [0, 1000]");
    }
    std::ostringstream label;
    label << "rrt-rope d=" << deltas.front() << " r=" << n << (taut ? " taut" : "")
          << (informed ? " informed" : "");
    Method m{label.str(), "rrt-rope", deltas.front(), false, static_cast<std::uint32_t>(n), taut};
    m.informed = informed;
    methods.push_back(m);
  }
  for (const auto& v : splitList(s.departures_text)) {
    if (deltas.empty()) break;
    const auto& tokens = departureTokens();
    if (std::find(tokens.begin(), tokens.end(), v) == tokens.end()) {
      throw InputError("", "--rope-departures", v,
                       "expected restart, no-gain, no-refine, no-shift, paper+continue, "
                       "paper+gain, paper+refine or paper+shift");
    }
    std::ostringstream label;
    label << "rrt-rope d=" << deltas.front() << " " << v;
    Method m{label.str(), "rrt-rope", deltas.front(), false};
    m.departure = v;
    methods.push_back(m);
  }
  std::vector<std::string> peers = splitList(s.peers_text);
  if (s.growth) peers.clear();
  const auto known = rope::planner::plannerNames();
  for (const auto& p : peers) {
    if (std::find(known.begin(), known.end(), p) == known.end()) {
      throw InputError("", "--peers", p, "unknown planner");
    }
    methods.push_back({p, p, 0.6, rope::planner::isAnytimePlanner(p)});
  }
  return methods;
}

// The output files, opened before the runs (an earlier run's go first: a run that fails leaves
// none) and committed after them, each whole or not at all.
struct Outputs {
  std::optional<rope::sim::AtomicFile> csv;
  std::optional<rope::sim::AtomicFile> anytime;
  std::map<std::string, std::unique_ptr<rope::sim::AtomicFile>> ompl;  // per world

  explicit Outputs(const Settings& s) {
    using rope::sim::removeStaleOutputs;
    if (!s.csv_path.empty()) {
      removeStaleOutputs(fs::path(s.csv_path).parent_path(), {fs::path(s.csv_path).filename().c_str()});
    }
    if (!s.anytime_csv_path.empty()) {
      removeStaleOutputs(fs::path(s.anytime_csv_path).parent_path(),
                         {fs::path(s.anytime_csv_path).filename().c_str()});
    }
    const auto names = s.worldNames();
    if (!s.ompl_log_path.empty()) {
      for (const auto& name : names) {
        const fs::path p = omplLogPath(s.ompl_log_path, name, names.size());
        removeStaleOutputs(p.parent_path(), {p.filename().c_str()});
      }
      for (const auto& name : names) {
        ompl[name] = std::make_unique<rope::sim::AtomicFile>(
            omplLogPath(s.ompl_log_path, name, names.size()));
      }
    }
    if (!s.fig9_path.empty()) {
#ifndef ROPE_HAVE_CHARTS
      throw InputError("", "--fig9", s.fig9_path, "this build has no charts (ROPE_BUILD_CHARTS=OFF)");
#endif
      for (const auto& name : names) {
        const fs::path p = omplLogPath(s.fig9_path, name, names.size());
        removeStaleOutputs(p.parent_path(), {p.filename().c_str()});
      }
    }
  }

  // The headers of the CSVs; after the flags are checked, so that a usage error writes none.
  void open(const Settings& s) {
    if (!s.csv_path.empty()) {
      csv.emplace(s.csv_path);
      csv->stream() << "world,method,planner,delta_m,seed,status,cost_m,cost_found_m,find_s,"
                       "shorten_s,total_s,segment_checks,shorten_segment_checks,point_checks,"
                       "samples,waypoints_found,waypoints,nodes_a_found,nodes_b_found,nodes_a,"
                       "nodes_b,shortcuts,passes\n"
                    << std::setprecision(10);
    }
    if (!s.anytime_csv_path.empty()) {
      anytime.emplace(s.anytime_csv_path);
      anytime->stream() << "world,method,seed,t_s,cost_m\n" << std::setprecision(10);
    }
  }

  void write(const Run& r, const Method& m) {
    const auto& st = r.stats;
    if (csv) {
      csv->stream() << r.world << "," << m.label << "," << m.planner << "," << m.delta_m << ","
                    << r.seed << "," << rope::planner::toString(r.status) << "," << st.cost_m
                    << "," << st.cost_found_m << "," << st.find_s << "," << st.shorten_s << ","
                    << st.find_s + st.shorten_s << "," << st.segment_checks << ","
                    << st.shorten_segment_checks << "," << st.point_checks << "," << st.samples
                    << "," << st.waypoints_found << "," << st.waypoints << ","
                    << st.nodes_a_found << "," << st.nodes_b_found << "," << st.nodes_a << ","
                    << st.nodes_b << "," << st.shortcuts << "," << st.shorten_passes << "\n";
    }
    if (anytime && r.status == PlannerStatus::kExact) {
      for (const auto& p : st.cost_over_time) {
        anytime->stream() << r.world << "," << m.label << "," << r.seed << "," << p.t_s << ","
                          << p.cost_m << "\n";
      }
    }
  }

  void commit() {
    if (csv) csv->commit();
    if (anytime) anytime->commit();
    for (auto& [name, file] : ompl) file->commit();
  }
};

// What the runs found, per world.
struct Results {
  std::vector<Run> runs;
  std::map<std::string, double> best_cost;
  std::map<std::string, std::string> best_how;
  std::map<std::string, double> prior_best;
  std::map<std::string, Vec3> start;
  std::map<std::string, Vec3> goal;
  std::map<std::string, std::string> map_hash;
  std::map<std::string, double> seconds;  // wall time of each world's runs

  void offer(const std::string& world, const rope::planner::PlanResult& r, const std::string& how) {
    if (r.status == PlannerStatus::kExact && r.stats.cost_m < best_cost[world]) {
      best_cost[world] = r.stats.cost_m;
      best_how[world] = how;
    }
  }
};

// Every method and seed on every world, then the long InformedRRT* runs of the best-known.
Results runWorlds(const Settings& s, const std::vector<Method>& methods,
                  const std::vector<std::string>& world_names, Outputs& out) {
  const fs::path bin_dir = fs::canonical("/proc/self/exe").parent_path();
  Results res;
  const double total_runs =
      static_cast<double>(world_names.size() * (s.seeds * methods.size() + s.long_runs));
  rope::sim::Progress progress("rope_bench_planner", total_runs);
  double done = 0;
  for (const auto& name : world_names) {
    const auto world0 = std::chrono::steady_clock::now();
    const rope::sim::BenchWorld w =
        rope::sim::loadBenchWorld(name, s.worlds_dir, s.map_dir, bin_dir / "rope_map", std::cout);
    res.start[name] = w.start;
    res.goal[name] = w.goal;
    res.map_hash[name] = w.map_hash;
    if (auto b = readBestKnown(fs::path(s.best_dir) / (name + ".json"), w.map_hash)) {
      res.prior_best[name] = *b;
    }
    res.best_cost[name] = std::numeric_limits<double>::infinity();
    // The sub-millisecond methods first, interleaved per seed so that machine load affects
    // all of them alike; then the anytime ones. An anytime run in between changes what the next
    // runs find in the caches and the heap: with 0.2 s InformedRRT* runs interleaved on env2,
    // RRT-Rope's search took 3.5x as long and simplifyMax 1.3x.
    for (const bool anytime_group : {false, true}) {
      for (std::uint64_t seed = 1; seed <= s.seeds; ++seed) {
        for (const auto& m : methods) {
          if (m.anytime != anytime_group) continue;
          const auto r = runOne(w, m, seed, s.time_limit_s, s.anytime_budget_s);
          res.runs.push_back({name, m.label, seed, r.status, r.stats});
          res.offer(name, r, m.label + " seed " + std::to_string(seed));
          out.write(res.runs.back(), m);
          progress.update(++done, name + " " + m.label);
        }
      }
    }
    for (std::size_t k = 0; k < s.long_runs; ++k) {
      const Method m{"ompl-informedrrtstar long", "ompl-informedrrtstar", 0.6, true};
      const auto r = runOne(w, m, 1000 + k, s.time_limit_s, s.long_budget_s);
      std::ostringstream how;
      how << "ompl-informedrrtstar " << s.long_budget_s << " s run " << k;
      res.offer(name, r, how.str());
      progress.update(++done, name + " long InformedRRT*");
    }
    res.seconds[name] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - world0).count();
  }
  progress.finish();
  return res;
}

// The medians of one method's exact runs on one world, for the growth fit.
struct Medians {
  double cost = 0.0;
  double total_ms = 0.0;
  double segment_checks = 0.0;
};

// The anytime methods (InformedRRT*, BIT*, RRT*) against each RRT-Rope setting: the time at
// which each seed's best cost first reaches the setting's median cost (from cost_over_time; a
// seed that never does within its budget counts as later than every other), and its median.
void printTimeToReach(const std::string& name, const std::vector<Method>& methods,
                      const Results& res, const std::map<std::string, double>& median_cost,
                      const std::map<std::string, double>& median_total) {
  for (const auto& rope : methods) {
    if (rope.planner != "rrt-rope" || !std::isfinite(median_cost.at(rope.label))) continue;
    const double target = median_cost.at(rope.label);
    for (const auto& m : methods) {
      if (!m.anytime) continue;
      std::vector<double> reach_ms;
      std::size_t reached = 0;
      for (const auto& r : res.runs) {
        if (r.world != name || r.method != m.label) continue;
        double t = std::numeric_limits<double>::infinity();
        for (const auto& p : r.stats.cost_over_time) {
          if (p.cost_m <= target) {
            t = 1e3 * p.t_s;
            break;
          }
        }
        if (std::isfinite(t)) ++reached;
        reach_ms.push_back(t);
      }
      if (reach_ms.empty()) continue;
      std::sort(reach_ms.begin(), reach_ms.end());  // quantile() would drop the infinities
      const std::size_t n = reach_ms.size();
      const double median =
          n % 2 == 1 ? reach_ms[n / 2] : 0.5 * (reach_ms[n / 2 - 1] + reach_ms[n / 2]);
      std::cout << std::setprecision(4) << m.label << " reaches " << rope.label
                << "'s median cost " << target << " m in " << reached << "/" << reach_ms.size()
                << " seeds, at a median ";
      if (std::isfinite(median)) {
        std::cout << median << " ms";
      } else {
        std::cout << "beyond its budget";
      }
      std::cout << " (" << rope.label << ": median total " << median_total.at(rope.label)
                << " ms)\n";
    }
  }
}

// One world's table: a line per method (medians and quartiles), then each RRT-Rope setting
// against RRTConnect + simplifyMax. Returns the first method's medians.
Medians printWorldTable(const std::string& name, const std::vector<Method>& methods,
                        const Results& res, std::size_t seeds) {
  double best = res.best_cost.at(name);
  std::string how = res.best_how.count(name) != 0 ? res.best_how.at(name) : "";
  if (res.prior_best.count(name) != 0 && res.prior_best.at(name) < best) {
    best = res.prior_best.at(name);
    how = "worlds/best_known/" + name + ".json";
  }
  std::cout << "\n== " << name << ": best-known cost " << std::setprecision(4) << best << " m ("
            << how << "), " << seeds << " seeds ==\n";
  std::cout << std::left << std::setw(30) << "method" << std::right << std::setw(6) << "ok"
            << std::setw(25) << "cost m [q1,q3]" << std::setw(20) << "above best % [q3]"
            << std::setw(12) << "find ms" << std::setw(12) << "short ms" << std::setw(30)
            << "total ms [q1,q3]" << std::setw(11) << "seg chk" << std::setw(11) << "pt chk"
            << "\n";
  std::map<std::string, double> median_total, median_above, median_cost;
  Medians first;
  for (const auto& m : methods) {
    std::vector<double> cost, above, find, shorten, total, seg, pt;
    std::size_t ok = 0;
    for (const auto& r : res.runs) {
      if (r.world != name || r.method != m.label) continue;
      if (r.status != PlannerStatus::kExact) continue;
      ++ok;
      cost.push_back(r.stats.cost_m);
      above.push_back(100.0 * (r.stats.cost_m / best - 1.0));
      find.push_back(1e3 * r.stats.find_s);
      shorten.push_back(1e3 * r.stats.shorten_s);
      total.push_back(1e3 * (r.stats.find_s + r.stats.shorten_s));
      seg.push_back(static_cast<double>(r.stats.segment_checks));
      pt.push_back(static_cast<double>(r.stats.point_checks));
    }
    std::ostringstream c, a, t;
    c << std::fixed << std::setprecision(3) << quantile(cost, 0.5) << " [" << quantile(cost, 0.25)
      << "," << quantile(cost, 0.75) << "]";
    a << std::fixed << std::setprecision(3) << quantile(above, 0.5) << " [" << quantile(above, 0.75) << "]";
    t << std::fixed << std::setprecision(3) << quantile(total, 0.5) << " [" << quantile(total, 0.25)
      << "," << quantile(total, 0.75) << "]";
    std::cout << std::left << std::setw(30) << m.label << std::right << std::setw(3) << ok << "/"
              << std::left << std::setw(3) << seeds << std::right << std::setw(25) << c.str() << std::setw(20) << a.str()
              << std::setw(12) << std::setprecision(3) << quantile(find, 0.5) << std::setw(12)
              << quantile(shorten, 0.5) << std::setw(30) << t.str() << std::setw(11)
              << std::setprecision(0) << quantile(seg, 0.5) << std::setw(11) << quantile(pt, 0.5)
              << "\n";
    median_total[m.label] = quantile(total, 0.5);
    median_above[m.label] = quantile(above, 0.5);
    median_cost[m.label] = quantile(cost, 0.5);
    if (&m == &methods.front()) {
      first = {quantile(cost, 0.5), quantile(total, 0.5), quantile(seg, 0.5)};
    }
  }
  // The side-by-side figures: each RRT-Rope setting against RRTConnect + simplifyMax.
  const std::string peer = "ompl-rrtconnect-simplifymax";
  if (median_total.count(peer) != 0) {
    for (const auto& m : methods) {
      if (m.planner != "rrt-rope") continue;
      std::cout << std::setprecision(3) << m.label << ": median cost " << median_above[m.label]
                << "% above the best-known, median total time "
                << median_total[m.label] / median_total[peer] << "x that of " << peer << "\n";
    }
  }
  printTimeToReach(name, methods, res, median_cost, median_total);
  return first;
}

// Lowers BEST_KNOWN_DIR/<world>.json to this run's best when it is lower (or there is none).
void updateBestKnown(const std::string& name, const Settings& s, const Results& res) {
  const double cost = res.best_cost.at(name);
  if (!std::isfinite(cost) || (res.prior_best.count(name) != 0 && cost >= res.prior_best.at(name))) {
    return;
  }
  // The map as the source tree names it, when it lies in the source tree.
  const fs::path map_file = fs::absolute(fs::path(s.map_dir) / name / "map.bt");
  const fs::path rel = map_file.lexically_relative(fs::absolute(ROPE_SOURCE_DIR));
  const std::string map_name = !rel.empty() && *rel.begin() != ".." ? rel.string() : map_file.string();
  nlohmann::json j;
  j["world"] = name;
  j["cost_m"] = cost;
  std::ostringstream how;
  how << "minimum over all methods of one rope_bench_planner run (" << s.seeds << " seeds; plus "
      << s.long_runs << " InformedRRT* runs of " << s.long_budget_s << " s; map " << map_name
      << ", PlanningMap with the scenario's radius + margin); best: " << res.best_how.at(name);
  j["how"] = how.str();
  const Vec3& start = res.start.at(name);
  const Vec3& goal = res.goal.at(name);
  j["start"] = {start.x(), start.y(), start.z()};
  j["goal"] = {goal.x(), goal.y(), goal.z()};
  j["query"] = "mission_end -> home";
  j["map"] = map_name;
  j["map_fnv1a64"] = res.map_hash.at(name);
  fs::create_directories(s.best_dir);
  const std::string file = (fs::path(s.best_dir) / (name + ".json")).string();
  rope::sim::writeFileAtomically(file, [&](std::ostream& out) { out << j.dump(2) << "\n"; });
  std::cout << "best-known updated: " << file << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rope::sim;
  CLI::App app{
      "Benchmarks RRT-Rope (several delta) against OMPL peers on the same PlanningMap checker, "
      "for the return flight mission_end -> home of each world. Maps are read from "
      "MAP_DIR/<world>/map.bt; a missing map is built by running rope_map (next to this binary)."};
  Settings s;
  addFlags(app, s);
  if (const auto code = parseCommandLine(app, argc, argv, "rope_bench_planner")) return *code;

  return runMain("rope_bench_planner", [&]() {
    Outputs out(s);
    const RunStamp stamp = RunStamp::now(rope::buildCommit(), std::vector<std::string>(argv, argv + argc));
    checkSettings(app, s);
    const std::vector<Method> methods = buildMethods(s, parseDeltas(s));
    const auto world_names = s.worldNames();
    out.open(s);
    const Results res = runWorlds(s, methods, world_names, out);
    for (auto& [name, file] : out.ompl) {
      writeOmplBenchmarkLog(file->stream(),
                            omplLog(name, methods, res.runs, stamp,
                                    (fs::path(s.map_dir) / name / "map.bt").string(),
                                    res.map_hash.at(name), res.start.at(name), res.goal.at(name),
                                    s.seeds, s.time_limit_s, s.anytime_budget_s,
                                    res.seconds.at(name)));
    }
    std::cout << std::fixed;
    std::vector<double> len, tot, seg;
    for (const auto& name : world_names) {
      const Medians first = printWorldTable(name, methods, res, s.seeds);
      len.push_back(first.cost);
      tot.push_back(first.total_ms);
      seg.push_back(first.segment_checks);
      if (s.update_best) updateBestKnown(name, s, res);
    }
    if (s.growth && world_names.size() >= 2 && !methods.empty()) {
      std::cout << std::setprecision(3) << "\ngrowth (" << methods.front().label
                << ", medians): total time ~ length^" << logLogSlope(len, tot)
                << ", segment checks ~ length^" << logLogSlope(len, seg) << "\n";
    }
#ifdef ROPE_HAVE_CHARTS
    if (!s.fig9_path.empty()) {
      for (const auto& name : world_names) {
        const std::string p = omplLogPath(s.fig9_path, name, world_names.size());
        writeFig9(p, name, methods, res.runs, s.seeds, s.fig9_window, stamp);
        std::cout << "Fig. 9 of " << name << ": " << p << "\n";
      }
    }
#endif
    out.commit();
    return int{kExitOk};
  });
}
