#include "bench_planner_flags.h"

#include "cli_parse.h"
#include "number_format.h"
#include "rope/planner_ompl/planner_registry.h"
#include "rope/sim/core/cli.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/core/limits.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace rope::bench_planner {

namespace {

namespace fs = std::filesystem;
using rope::sim::InputError;
using rope::sim::bench::splitList;
using rope::sim::bench::streamed;

// FROM:TO:N of --delta-sweep: N evenly spaced deltas from FROM to TO.
std::vector<double> deltaSweep(const std::string& sweep) {
  using namespace rope::sim;
  const auto colon1 = sweep.find(':');
  const auto colon2 = colon1 == std::string::npos ? colon1 : sweep.find(':', colon1 + 1);
  if (colon2 == std::string::npos)
    throw InputError("", "--delta-sweep", sweep, "expected FROM:TO:N");
  const std::string a = sweep.substr(0, colon1);
  const std::string b = sweep.substr(colon1 + 1, colon2 - colon1 - 1);
  const std::string c = sweep.substr(colon2 + 1);
  char* end = nullptr;
  const double from = std::strtod(a.c_str(), &end);
  if (a.empty() || *end != '\0')
    throw InputError("", "--delta-sweep", sweep, "FROM is not a number");
  const double to = std::strtod(b.c_str(), &end);
  if (b.empty() || *end != '\0') throw InputError("", "--delta-sweep", sweep, "TO is not a number");
  const unsigned long n = std::strtoul(c.c_str(), &end, 10);
  if (c.empty() || *end != '\0' || n < 2 || n > 10'000) {
    throw InputError("", "--delta-sweep", sweep, "N must be an integer in [2, 10000]");
  }
  checkRange(limits::kDelta_m, from, a, "", "--delta-sweep");
  checkRange(limits::kDelta_m, to, b, "", "--delta-sweep");
  if (!(from < to)) throw InputError("", "--delta-sweep", sweep, "FROM must be below TO");
  std::vector<double> deltas;
  for (unsigned long k = 0; k < n; ++k) {
    // Rounded to 1e-6 m so that the labels read as typed (0.1, not 0.10000000000000001).
    const double d = from + (to - from) * static_cast<double>(k) / static_cast<double>(n - 1);
    deltas.push_back(std::round(d * 1e6) / 1e6);
  }
  return deltas;
}

// A --rope-variants value at `delta`: R[+TOKEN...], R restarts of the fast preset
// (RrtRopeOptions::fast, planner rrt-rope-fast) and, in any order, each at most once: taut (the
// taut step), informed (the paper's Sec. VI informed continuation), gate (restarts and the
// continuation only when the first rope could escape, RrtRopeOptions::escape_when_promising).
// "0" is rrt-rope-fast itself; "3+taut+informed+gate" is the default rrt-rope.
Method ropeVariant(const std::string& v, double delta) {
  const std::string grammar =
      "expected R[+taut][+informed][+gate] (tokens in any order, each once) with R in [0, 1000]";
  const std::size_t plus = v.find('+');
  const std::string r = v.substr(0, plus);
  char* end = nullptr;
  const unsigned long n = std::strtoul(r.c_str(), &end, 10);
  if (r.empty() || r[0] == '-' || end == r.c_str() || *end != '\0' || n > 1000) {
    throw InputError("", "--rope-variants", v, grammar);
  }
  bool taut = false, informed = false, gate = false;
  for (std::size_t at = plus; at != std::string::npos;) {
    const std::size_t next = v.find('+', at + 1);
    const std::string token = v.substr(at + 1, next == std::string::npos ? next : next - at - 1);
    bool* flag = token == "taut"       ? &taut
                 : token == "informed" ? &informed
                 : token == "gate"     ? &gate
                                       : nullptr;
    if (flag == nullptr || *flag) throw InputError("", "--rope-variants", v, grammar);
    *flag = true;
    at = next;
  }
  const std::string label = "rrt-rope d=" + streamed(delta) + " r=" + std::to_string(n) +
                            (taut ? " taut" : "") + (informed ? " informed" : "") +
                            (gate ? " gate" : "");
  Method m{label, "rrt-rope", delta, false, static_cast<std::uint32_t>(n), taut};
  m.informed = informed;
  m.gate = gate;
  m.variant = true;
  return m;
}

}  // namespace

// The departures of the default rope shortening from the paper's Algorithms 1-2 (see
// ShortenOptions::paperExact), one at a time: "no-X" is the default with X off, "paper+X" the
// paper-exact preset with X on. X: restart (the default continues at i + 1 and repeats passes;
// "no-restart" is not a token: "restart" turns the paper's restart on in the default), gain
// (min_gain_m), refine (corner refinement), shift (wrap shifts).
const std::vector<std::string>& departureTokens() {
  static const std::vector<std::string> tokens{"restart",      "no-gain",        "no-refine",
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

void addFlags(CLI::App& app, Settings& s) {
  app.add_option("--worlds", s.worlds_text, "comma-separated world names")->capture_default_str();
  app.add_option("--worlds-dir", s.worlds_dir, "directory of the scenario files")
      ->capture_default_str();
  app.add_option("--map-dir", s.map_dir, "directory of the maps, MAP_DIR/<world>/map.bt")
      ->capture_default_str();
  app.add_option("--best-known-dir", s.best_dir, "directory of <world>.json best-known costs")
      ->capture_default_str();
  app.add_option("--seeds", s.seeds, "seeds per method and world (1..N)")->capture_default_str();
  app.add_option("--deltas", s.deltas_text, "RRT-Rope delta values, metres")->capture_default_str();
  app.add_option("--rope-variants", s.rope_variants_text,
                 "more RRT-Rope settings at the first delta, comma-separated, each "
                 "R[+taut][+informed][+gate]: the fast preset (rrt-rope-fast) with R restarts "
                 "(RrtRopeOptions::restarts) and, in any order, taut (the taut step), informed "
                 "(the paper's Sec. VI informed continuation), gate (restarts and continuation "
                 "only when the first rope could escape); 0 is rrt-rope-fast, "
                 "3+taut+informed+gate the default rrt-rope")
      ->capture_default_str();
  app.add_option("--rope-departures", s.departures_text,
                 "RRT-Rope at the first delta with one departure from the paper toggled: "
                 "restart, no-gain, no-refine, no-shift (the default with it off) or "
                 "paper+continue, paper+gain, paper+refine, paper+shift (the paper-exact preset "
                 "with it on), comma-separated")
      ->capture_default_str();
  app.add_option("--peers", s.peers_text, "other planners (see rope_plan --help); empty for none")
      ->capture_default_str();
  app.add_option("--time-limit", s.time_limit_s, "deadline of each non-anytime run, seconds")
      ->capture_default_str();
  app.add_option("--anytime-budget", s.anytime_budget_s, "budget of InformedRRT* and BIT*, seconds")
      ->capture_default_str();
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
  app.add_option("--long-runs", s.long_runs, "extra InformedRRT* runs per world for the best-known")
      ->capture_default_str();
  app.add_option("--long-budget", s.long_budget_s, "budget of each extra InformedRRT* run, seconds")
      ->capture_default_str();
  app.add_flag("--growth", s.growth,
               "growth mode: RRT-Rope over the depth worlds, fitted exponents");
  app.add_option("--growth-worlds", s.growth_text, "worlds of the growth mode")
      ->capture_default_str();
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
  if (s.delta_sweep_text.empty()) return deltas;
  return deltaSweep(s.delta_sweep_text);
}

std::vector<Method> buildMethods(const Settings& s, const std::vector<double>& deltas) {
  std::vector<Method> methods;
  for (const double d : deltas)
    methods.push_back({"rrt-rope d=" + streamed(d), "rrt-rope", d, false});
  for (const auto& v : splitList(s.rope_variants_text)) {
    if (deltas.empty()) break;
    methods.push_back(ropeVariant(v, deltas.front()));
  }
  for (const auto& v : splitList(s.departures_text)) {
    if (deltas.empty()) break;
    const auto& tokens = departureTokens();
    if (std::find(tokens.begin(), tokens.end(), v) == tokens.end()) {
      throw InputError("", "--rope-departures", v,
                       "expected restart, no-gain, no-refine, no-shift, paper+continue, "
                       "paper+gain, paper+refine or paper+shift");
    }
    Method m{"rrt-rope d=" + streamed(deltas.front()) + " " + v, "rrt-rope", deltas.front(), false};
    m.departure = v;
    methods.push_back(m);
  }
  std::vector<std::string> peers = splitList(s.peers_text);
  if (s.growth) peers.clear();
  const auto known = rope::planner::plannerNames();
  for (const auto& p : peers) {
    if (std::find(known.begin(), known.end(), rope::planner::canonicalPlannerName(p)) ==
        known.end()) {
      throw InputError("", "--peers", p, "unknown planner");
    }
    methods.push_back({p, p, 0.6, rope::planner::isAnytimePlanner(p)});
  }
  return methods;
}

std::string omplLogPath(const std::string& file, const std::string& world, std::size_t n_worlds) {
  if (n_worlds <= 1) return file;
  const fs::path p(file);
  return (p.parent_path() / (p.stem().string() + "." + world + p.extension().string())).string();
}

}  // namespace rope::bench_planner
