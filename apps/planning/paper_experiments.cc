#include "paper_experiments.h"

#include "rope/planner/certify.h"
#include "rope/planner/path_shorteners.h"
#include "rope/planner_ompl/planner_registry.h"
#include "rope/planner/rope_shortener.h"
#include "rope/planner/rrt_star.h"
#include "rope/planner/termination.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/core/limits.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

namespace rope::paper {

namespace {

using rope::planner::PlannerStatus;
using rope::planner::PlanResult;
using rope::planner::TerminationCondition;
using rope::planner::Vec3;
using rope::sim::BenchWorld;
using rope::sim::RunRecord;

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<double> evenly(double from, double to, std::size_t n) {
  std::vector<double> v;
  for (std::size_t k = 0; k < n; ++k) {
    const double d = from + (to - from) * static_cast<double>(k) / static_cast<double>(n - 1);
    v.push_back(std::round(d * 1e6) / 1e6);  // reads as typed: 0.1, not 0.10000000000000001
  }
  return v;
}

RunRecord record(const std::string& experiment, const BenchWorld& w, const std::string& method,
                 const std::string& param, double value, std::uint64_t seed, const PlanResult& r) {
  RunRecord rec;
  rec.experiment = experiment;
  rec.world = w.name;
  rec.method = method;
  rec.param = param;
  rec.value = value;
  rec.seed = seed;
  rec.status = r.status;
  rec.stats = r.stats;
  rec.stats.cost_over_time.clear();
  rec.total_s = r.stats.find_s + r.stats.shorten_s;
  return rec;
}

std::string label(const std::string& what, double v) {
  std::ostringstream o;
  o << what << v;
  return o.str();
}

// The shortening charged to a path that another planner found: rope (path-only form), then the
// exact re-check every planner's output gets. Fills the shortening's part of `r`.
void ropeShortenInto(const BenchWorld& w, const rope::planner::ShortenOptions& o,
                     double time_limit_s, PlanResult& r) {
  const auto t0 = std::chrono::steady_clock::now();
  rope::planner::ShortenStats ss;
  std::vector<Vec3> path = rope::planner::shortenPath(
      w.checker(), r.path, o, TerminationCondition::afterSeconds(time_limit_s), &ss);
  const bool certified = rope::planner::certifyPathRepairing(w.checker(), path);
  r.stats.cost_found_m = r.stats.cost_m;
  r.stats.waypoints_found = r.path.size();
  r.stats.find_s += r.stats.shorten_s;  // the finder's whole time, its own certification included
  r.stats.shorten_s = since(t0);
  r.stats.shortcuts = ss.shortcuts;
  r.stats.shorten_passes = ss.passes;
  r.stats.shorten_segment_checks = ss.segment_checks;
  r.stats.stopped_shortening = ss.stopped;
  if (!certified) {
    r.status = PlannerStatus::kUncertified;
    r.path.clear();
    return;
  }
  r.path = std::move(path);
  r.stats.cost_m = rope::planner::pathCost_m(r.path);
  r.stats.waypoints = r.path.size();
}

// Fig. 6: the positive budgets up to `run_budget_s`, ascending.
std::vector<double> budgetsUpTo(const PaperConfig& c, double run_budget_s) {
  std::vector<double> b;
  for (const double x : c.fig6_budgets_s) {
    if (x > 0.0 && x <= run_budget_s) b.push_back(x);
  }
  std::sort(b.begin(), b.end());
  return b;
}

// Fig. 6, an anytime planner's best cost at each budget up to its run's, from the cost it had
// certified by then (r.stats.cost_over_time).
std::vector<RunRecord> atBudgets(const BenchWorld& w, const std::string& planner,
                                 std::uint64_t seed, const std::vector<double>& budgets,
                                 const PlanResult& r) {
  std::vector<RunRecord> out;
  for (const double b : budgets) {
    PlanResult at;
    at.status = PlannerStatus::kTimeout;
    at.stats = r.stats;
    for (const auto& pt : r.stats.cost_over_time) {
      if (pt.t_s > b) break;
      at.status = PlannerStatus::kExact;
      at.stats.cost_m = pt.cost_m;
    }
    if (r.status != PlannerStatus::kExact) at.status = r.status;
    RunRecord rec = record("fig6", w, planner, "budget_s", b, seed, at);
    rec.total_s = b;
    out.push_back(std::move(rec));
  }
  return out;
}

// Fig. 6, an anytime planner run for `run_budget_s`; its best cost at each budget up to that.
std::vector<RunRecord> anytimeAtBudgets(const PaperConfig& c, const BenchWorld& w,
                                        const std::string& planner, std::uint64_t seed,
                                        double run_budget_s) {
  auto p = rope::planner::makePlanner(planner, {c.delta_m, seed});
  const PlanResult r =
      p->solve(w.checker(), w.start, w.goal, TerminationCondition::afterSeconds(run_budget_s));
  return atBudgets(w, planner, seed, budgetsUpTo(c, run_budget_s), r);
}

// Fig. 6, one Informed RRT* run (epsilon delta: the paper's "with intermediate nodes") for
// `run_budget_s`, which gives two methods: Informed RRT*'s best cost at each budget up to that,
// and RRT-Rope applied to the path Informed RRT* held when it first found one (budget 0, charged
// the time of that moment) and at each budget b (charged b), each path shortened after the run
// ends. The rope's records carry the finder's time and the rope's counters only (the tree's size
// at the moment a path was taken is not kept).
std::vector<RunRecord> informedAndRope(const PaperConfig& c, const BenchWorld& w,
                                       std::uint64_t seed, double run_budget_s) {
  const std::vector<double> budgets = budgetsUpTo(c, run_budget_s);
  struct Held {
    double t_s = 0.0;
    std::vector<Vec3> path;
  };
  Held first, current;
  std::vector<Held> at_budget;  // at_budget[k]: the path held at budgets[k]
  rope::planner::RrtStarOptions o;
  o.epsilon_m = c.delta_m;
  o.informed = true;
  o.seed = seed;
  o.stop_at_first_path = budgets.empty();  // no budget: the first path is all it is run for
  o.on_improved = [&](double t_s, const std::vector<Vec3>& path) {
    if (first.path.empty()) first = {t_s, path};
    while (at_budget.size() < budgets.size() && budgets[at_budget.size()] < t_s) {
      at_budget.push_back(current);
    }
    current = {t_s, path};
  };
  rope::planner::RrtStar finder(o, "informed-rrt-star");
  const PlanResult r =
      finder.solve(w.checker(), w.start, w.goal, TerminationCondition::afterSeconds(run_budget_s));
  while (at_budget.size() < budgets.size()) at_budget.push_back(current);

  std::vector<RunRecord> out = atBudgets(w, "informed-rrt-star", seed, budgets, r);
  const auto rope = [&](double budget_s, const Held& h, double charged_s) {
    PlanResult q;
    q.status = h.path.empty() ? PlannerStatus::kTimeout : PlannerStatus::kExact;
    q.stats.find_s = charged_s;
    if (!h.path.empty()) {
      q.path = h.path;
      q.stats.cost_m = rope::planner::pathCost_m(q.path);
      q.stats.waypoints = q.path.size();
      rope::planner::ShortenOptions so;
      so.delta_m = c.delta_m;
      ropeShortenInto(w, so, c.time_limit_s, q);
    }
    out.push_back(
        record("fig6", w, "rrt-rope on informed-rrt-star", "budget_s", budget_s, seed, q));
  };
  rope(0.0, first, first.t_s);
  for (std::size_t k = 0; k < budgets.size(); ++k) rope(budgets[k], at_budget[k], budgets[k]);
  return out;
}

std::vector<RunRecord> oneShot(const PaperConfig& c, const BenchWorld& w,
                               const std::string& planner, std::uint64_t seed) {
  auto p = rope::planner::makePlanner(planner, {c.delta_m, seed});
  const PlanResult r =
      p->solve(w.checker(), w.start, w.goal, TerminationCondition::afterSeconds(c.time_limit_s));
  return {record("fig6", w, planner, "", 0.0, seed, r)};
}

// Fig. 7's shorteners.
enum class ShortenerKind { kPartial, kPruning, kElastic };

// One shortener of `kind` at `it` iterations on the search's result `found`: the search's
// figures with the shortener's time, shortcuts and (when the result certifies) cost and
// waypoints; a search that found no path is returned as it is.
PlanResult shortenFound(const PaperConfig& c, const BenchWorld& w, const PlanResult& found,
                        ShortenerKind kind, std::uint64_t it, std::uint64_t seed) {
  PlanResult r = found;
  if (found.status != PlannerStatus::kExact) return r;
  rope::planner::SplitMix64 rng(seed);
  rope::planner::PlannerStats st;
  const auto termination = TerminationCondition::afterSeconds(c.time_limit_s);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Vec3> path;
  if (kind == ShortenerKind::kPartial) {
    rope::planner::PartialShortcutOptions o;
    o.attempts = it;
    path = rope::planner::partialShortcut(w.checker(), found.path, o, rng, termination, &st);
  } else if (kind == ShortenerKind::kPruning) {
    rope::planner::NodePruningOptions o;
    o.attempts = it;
    path = rope::planner::randomNodePruning(w.checker(), found.path, o, rng, termination, &st);
  } else {
    rope::planner::ElasticStripsOptions o;
    o.iterations = it;
    path = rope::planner::elasticStrips(w.checker(), found.path, o, termination, &st);
  }
  const bool certified = rope::planner::certifyPathRepairing(w.checker(), path);
  r.stats.cost_found_m = found.stats.cost_m;
  r.stats.waypoints_found = found.path.size();
  r.stats.find_s = found.stats.find_s + found.stats.shorten_s;
  r.stats.shorten_s = since(t0);
  r.stats.shortcuts = st.shortcuts;
  r.stats.shorten_passes = st.shorten_passes;
  if (certified) {
    r.stats.cost_m = rope::planner::pathCost_m(path);
    r.stats.waypoints = path.size();
  } else {
    r.status = PlannerStatus::kUncertified;
  }
  return r;
}

// Fig. 7: one search's first path, then every shortener that the figure applies to it, at every
// iteration count. `search` is a registry name; the records' methods are the figure's legend.
std::vector<RunRecord> shortenersOnSearch(const PaperConfig& c, const BenchWorld& w,
                                          const std::string& search, std::uint64_t seed) {
  auto p = rope::planner::makePlanner(search, {c.delta_m, seed});
  const PlanResult found =
      p->solve(w.checker(), w.start, w.goal, TerminationCondition::afterSeconds(c.time_limit_s));
  std::vector<RunRecord> out;
  out.push_back(record("fig7", w, "search " + search, "", 0.0, seed, found));
  std::vector<std::pair<std::string, ShortenerKind>> shorteners;
  if (search == "rrt-connect-eps") {
    shorteners = {{"partial-shortcut", ShortenerKind::kPartial},
                  {"node-pruning", ShortenerKind::kPruning},
                  {"elastic-strips", ShortenerKind::kElastic}};
  } else if (search == "rrt-connect") {
    shorteners = {{"partial-shortcut-noeps", ShortenerKind::kPartial}};
  } else {
    shorteners = {{"partial-shortcut-rrt", ShortenerKind::kPartial}};
  }
  for (const auto& [method, kind] : shorteners) {
    for (const std::uint64_t it : c.fig7_iterations) {
      const PlanResult r = shortenFound(c, w, found, kind, it, seed);
      out.push_back(record("fig7", w, method, "iterations", static_cast<double>(it), seed, r));
    }
  }
  return out;
}

std::vector<RunRecord> ropeRun(const PaperConfig& c, const BenchWorld& w,
                               const std::string& experiment, const std::string& planner,
                               const std::string& param, double delta_m, std::uint64_t seed) {
  auto p = rope::planner::makePlanner(planner, {delta_m, seed});
  const PlanResult r =
      p->solve(w.checker(), w.start, w.goal, TerminationCondition::afterSeconds(c.time_limit_s));
  return {record(experiment, w, planner, param, param.empty() ? 0.0 : delta_m, seed, r)};
}

}  // namespace

PaperConfig PaperConfig::full() {
  PaperConfig c;
  c.deltas = evenly(0.05, 2.05, 41);
  return c;
}

PaperConfig PaperConfig::quick() {
  PaperConfig c;
  c.fig6_seeds = 6;
  c.fig6_budgets_s = {0.0, 0.1, 0.3, 1.0};
  c.fig7_seeds = 6;
  c.fig7_iterations = {50, 200, 800};
  c.delta_seeds = 5;
  c.deltas = evenly(0.05, 2.05, 9);
  return c;
}

void PaperConfig::validate(const std::string& file) const {
  using rope::sim::InputError;
  namespace limits = rope::sim::limits;
  if (worlds.empty()) throw InputError(file, "worlds", "", "names no world");
  std::set<std::string> names;
  for (const auto& w : worlds) {
    if (w.empty() || w.find_first_of(",\"\n\r/ ") != std::string::npos) {
      throw InputError(file, "worlds", w, "a world name has no comma, quote, slash or space");
    }
    if (!names.insert(w).second) throw InputError(file, "worlds", w, "named twice");
  }
  rope::sim::checkRange(limits::kDelta_m, delta_m, rope::sim::numberText(delta_m), file, "delta_m");
  rope::sim::checkRange(limits::kTimeLimit_s, time_limit_s, rope::sim::numberText(time_limit_s),
                        file, "time_limit_s");
  for (const auto& [field, n] : {std::pair<const char*, std::size_t>{"fig6_seeds", fig6_seeds},
                                 {"fig7_seeds", fig7_seeds},
                                 {"delta_seeds", delta_seeds}}) {
    if (n < 1 || n > 100'000) {
      throw InputError(file, field, std::to_string(n), "must be in [1, 100000]");
    }
  }
  const auto values = [&](const char* field, const std::vector<double>& v,
                          const rope::sim::Range& r) {
    if (v.empty()) throw InputError(file, field, "", "is empty");
    std::set<double> seen;
    for (const double x : v) {
      rope::sim::checkRange(r, x, rope::sim::numberText(x), file, field);
      if (!seen.insert(x).second) {
        throw InputError(file, field, rope::sim::numberText(x), "a value given twice");
      }
    }
  };
  values("fig6_budgets_s", fig6_budgets_s, rope::sim::Range{0.0, 1e6, "s"});
  values("deltas_m", deltas, limits::kDelta_m);
  values("speeds_mps", speeds_mps, limits::kSpeed_mps);
  std::vector<double> its(fig7_iterations.begin(), fig7_iterations.end());
  values("fig7_iterations", its, rope::sim::Range{1.0, 1e7, ""});
}

namespace {

// The YAML file of experiment settings: null when empty, else a mapping of known keys.
// @throws rope::sim::InputError naming the file (and an unknown key).
YAML::Node settingsYaml(const std::string& file) {
  using rope::sim::InputError;
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw InputError(file, "", "", "cannot be read");
  } catch (const YAML::Exception& e) {
    throw InputError(file, "", "", std::string("not valid YAML: ") + e.what());
  }
  if (root.IsNull()) return root;
  if (!root.IsMap()) throw InputError(file, "", "", "expected a mapping of experiment settings");
  static const std::set<std::string> known{
      "worlds",          "delta_m",     "fig6_seeds", "fig6_budgets_s", "fig7_seeds",
      "fig7_iterations", "delta_seeds", "deltas_m",   "speeds_mps",     "time_limit_s"};
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>("");
    if (!known.count(key)) throw InputError(file, key, "", "unknown setting");
  }
  return root;
}

}  // namespace

void PaperConfig::applyYaml(const std::string& file) {
  using rope::sim::InputError;
  YAML::Node root = settingsYaml(file);
  if (root.IsNull()) return validate(file);
  const auto scalarText = [](const YAML::Node& n) {
    return n.IsScalar() ? n.Scalar() : std::string("<not a scalar>");
  };
  const auto number = [&](const YAML::Node& n, const std::string& field) {
    try {
      if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
      return n.as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(file, field, scalarText(n), "expected a number");
    }
  };
  const auto count = [&](const YAML::Node& n, const std::string& field) -> std::uint64_t {
    const double v = number(n, field);
    if (!(v >= 0.0 && v <= 1e15) || v != std::floor(v)) {
      throw InputError(file, field, scalarText(n), "expected a non-negative integer");
    }
    return static_cast<std::uint64_t>(v);
  };
  const auto list = [&](const char* field) {
    const YAML::Node n = root[field];
    if (!n.IsSequence()) throw InputError(file, field, scalarText(n), "expected a list");
    return n;
  };
  if (root["worlds"]) {
    worlds.clear();
    for (const auto& w : list("worlds")) {
      if (!w.IsScalar()) throw InputError(file, "worlds", "", "expected names");
      worlds.push_back(w.Scalar());
    }
  }
  if (root["delta_m"]) delta_m = number(root["delta_m"], "delta_m");
  if (root["time_limit_s"]) time_limit_s = number(root["time_limit_s"], "time_limit_s");
  if (root["fig6_seeds"]) fig6_seeds = count(root["fig6_seeds"], "fig6_seeds");
  if (root["fig7_seeds"]) fig7_seeds = count(root["fig7_seeds"], "fig7_seeds");
  if (root["delta_seeds"]) delta_seeds = count(root["delta_seeds"], "delta_seeds");
  const auto numbers = [&](const char* field, std::vector<double>& out) {
    if (!root[field]) return;
    out.clear();
    for (const auto& v : list(field)) out.push_back(number(v, field));
  };
  numbers("fig6_budgets_s", fig6_budgets_s);
  numbers("deltas_m", deltas);
  numbers("speeds_mps", speeds_mps);
  if (root["fig7_iterations"]) {
    fig7_iterations.clear();
    for (const auto& v : list("fig7_iterations"))
      fig7_iterations.push_back(count(v, "fig7_iterations"));
  }
  validate(file);
}

namespace {

using JobFn = std::function<std::vector<RunRecord>(const BenchWorld&)>;

void addJob(std::vector<Job>& jobs, const std::string& experiment, const std::string& world,
            std::string name, double weight, JobFn fn) {
  jobs.push_back({experiment, world, std::move(name), weight, std::move(fn)});
}

// Fig. 6's jobs on `world`. Each seed's anytime runs end at one budget, the seeds cycling
// through the positive budgets, and record every budget up to theirs: fig6_seeds runs per
// method, spread over the processing times as the paper's samples are (their moving average is
// Fig. 6).
void fig6Jobs(const PaperConfig& c, const std::string& world, std::vector<Job>& jobs) {
  const std::vector<double> positive = budgetsUpTo(c, std::numeric_limits<double>::infinity());
  for (std::uint64_t seed = 1; seed <= c.fig6_seeds; ++seed) {
    const std::string s = " seed " + std::to_string(seed);
    // With no positive budget, Informed RRT* runs until its first path (time_limit_s).
    const double run_s = positive.empty() ? 0.0 : positive[(seed - 1) % positive.size()];
    const std::string run = label(" to ", run_s) + " s";
    addJob(jobs, "fig6", world, "informed-rrt-star and rrt-rope on it" + run + s, run_s + 0.1,
           [c, seed, run_s](const BenchWorld& w) {
             return informedAndRope(c, w, seed, run_s > 0.0 ? run_s : c.time_limit_s);
           });
    if (run_s > 0.0) {
      for (const char* p : {"rrt-star", "informed-rrt-star-noeps"}) {
        addJob(jobs, "fig6", world, std::string(p) + run + s, run_s,
               [c, seed, p, run_s](const BenchWorld& w) {
                 return anytimeAtBudgets(c, w, p, seed, run_s);
               });
      }
    }
    for (const char* p : {"rrt", "rrt-connect-eps"}) {
      addJob(jobs, "fig6", world, std::string(p) + s, 0.2,
             [c, seed, p](const BenchWorld& w) { return oneShot(c, w, p, seed); });
    }
  }
  // A* draws no random numbers: one run is its every sample.
  addJob(jobs, "fig6", world, "a-star", 2.0,
         [c](const BenchWorld& w) { return oneShot(c, w, "a-star", 1); });
}

// Fig. 7's jobs on `world`: the shorteners on each search's path, and RRT-Rope's presets.
void fig7Jobs(const PaperConfig& c, const std::string& world, std::vector<Job>& jobs) {
  for (std::uint64_t seed = 1; seed <= c.fig7_seeds; ++seed) {
    const std::string s = " seed " + std::to_string(seed);
    for (const char* search : {"rrt-connect-eps", "rrt-connect", "rrt"}) {
      addJob(jobs, "fig7", world, std::string("shorteners on ") + search + s, 1.0,
             [c, seed, search](const BenchWorld& w) {
               return shortenersOnSearch(c, w, search, seed);
             });
    }
    for (const char* p : {"rrt-rope", "rrt-rope-paper"}) {
      addJob(jobs, "fig7", world, std::string(p) + s, 0.1, [c, seed, p](const BenchWorld& w) {
        return ropeRun(c, w, "fig7", p, "", c.delta_m, seed);
      });
    }
  }
}

// The delta experiment's jobs on `world`. Figs. 8-11 chart the default and the paper-exact
// presets; the delta model (delta: auto) is fitted on the default and on rrt-rope-escape (the
// planner env3's scenario flies).
void deltaJobs(const PaperConfig& c, const std::string& world, std::vector<Job>& jobs) {
  for (std::uint64_t seed = 1; seed <= c.delta_seeds; ++seed) {
    for (const double d : c.deltas) {
      for (const char* p : {"rrt-rope", "rrt-rope-paper", "rrt-rope-escape"}) {
        addJob(jobs, "delta", world,
               label(std::string(p) + " d=", d) + " seed " + std::to_string(seed), 0.05 + 0.01 / d,
               [c, seed, p, d](const BenchWorld& w) {
                 return ropeRun(c, w, "delta", p, "delta_m", d, seed);
               });
      }
    }
  }
}

}  // namespace

std::vector<Job> paperJobs(const PaperConfig& c) {
  std::vector<Job> jobs;
  for (const auto& world : c.worlds) {
    fig6Jobs(c, world, jobs);
    fig7Jobs(c, world, jobs);
    deltaJobs(c, world, jobs);
  }
  return jobs;
}

}  // namespace rope::paper
