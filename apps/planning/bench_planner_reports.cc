#include "bench_planner_reports.h"

#include "bench_stats.h"
#include "number_format.h"
#include "rope/sim/core/atomic_file.h"
#include "rope/sim/core/errors.h"
#ifdef ROPE_HAVE_CHARTS
#include "paper_report.h"
#include "rope/charts/chart.h"
#endif

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>

namespace rope::bench_planner {

namespace {

namespace fs = std::filesystem;
using rope::planner::PlannerStatus;
using rope::planner::Vec3;
using rope::sim::bench::midpointMedian;
using rope::sim::bench::quantile;

std::string vecText(const Vec3& v) {
  std::ostringstream out;
  out << std::setprecision(10) << v.x() << " " << v.y() << " " << v.z();
  return out.str();
}

// The OMPL log's properties of each run, in the order of omplPlanner's rows.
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
                                              "samples INTEGER",
                                              "graph states INTEGER",
                                              "tree a nodes INTEGER",
                                              "tree b nodes INTEGER",
                                              "first solution waypoints INTEGER",
                                              "waypoints INTEGER",
                                              "segment checks INTEGER",
                                              "shorten segment checks INTEGER",
                                              "point checks INTEGER",
                                              "shortcuts INTEGER",
                                              "shorten passes INTEGER"};

// One method's planner entry of the OMPL log: a row per run on `world`, and the best cost over
// time as progress data when its runs record it.
rope::sim::OmplLogPlanner omplPlanner(const std::string& world, const Method& m,
                                      const std::vector<Run>& runs, const Settings& s) {
  using rope::sim::omplReal;
  const auto u = [](std::uint64_t v) { return std::to_string(v); };
  rope::sim::OmplLogPlanner p;
  p.name = m.label;
  p.common = {{"planner", m.planner},
              {"delta_m", rope::sim::bench::streamed(m.delta_m)},
              {"restarts", std::to_string(m.restarts)},
              {"taut_corners", m.taut ? "1" : "0"},
              {"time_limit_s", omplReal(m.anytime ? s.anytime_budget_s : s.time_limit_s)}};
  p.run_properties = kRunProperties;
  bool any_progress = false;
  std::vector<std::vector<std::vector<std::string>>> progress;
  for (const auto& r : runs) {
    if (r.world != world || r.method != m.label) continue;
    const auto& st = r.stats;
    const bool exact = r.status == PlannerStatus::kExact;
    p.runs.push_back({omplReal(st.find_s + st.shorten_s),
                      exact ? "1" : "0",
                      std::to_string(rope::sim::omplStatusIndex(r.status)),
                      "0",
                      exact ? omplReal(st.cost_m) : "",
                      exact ? omplReal(st.cost_found_m) : "",
                      omplReal(st.find_s),
                      omplReal(st.shorten_s),
                      u(r.seed),
                      u(st.iterations),
                      u(st.samples),
                      u(st.nodes_a + st.nodes_b),
                      u(st.nodes_a),
                      u(st.nodes_b),
                      u(st.waypoints_found),
                      u(st.waypoints),
                      u(st.segment_checks),
                      u(st.shorten_segment_checks),
                      u(st.point_checks),
                      u(st.shortcuts),
                      u(st.shorten_passes)});
    std::vector<std::vector<std::string>> series;
    for (const auto& c : st.cost_over_time) {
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
  return p;
}

#ifdef ROPE_HAVE_CHARTS
// Fig. 9's data on `world`: the runs of the plain RRT-Rope methods, the exact ones' delta,
// times and cost, the others counted as failed.
rope::paper::Fig9Data fig9DataOf(const std::string& world, const std::vector<Method>& methods,
                                 const std::vector<Run>& runs) {
  rope::paper::Fig9Data data;
  data.world = world;
  for (const auto& r : runs) {
    if (r.world != world) continue;
    const auto m = std::find_if(methods.begin(), methods.end(),
                                [&](const Method& x) { return x.label == r.method; });
    if (m == methods.end() || m->planner != "rrt-rope" || m->variant || !m->departure.empty()) {
      continue;
    }
    if (r.status != PlannerStatus::kExact) {
      ++data.failed;
      continue;
    }
    data.delta.push_back(m->delta_m);
    data.find_ms.push_back(1e3 * r.stats.find_s);
    data.shorten_ms.push_back(1e3 * r.stats.shorten_s);
    data.total_ms.push_back(1e3 * (r.stats.find_s + r.stats.shorten_s));
    data.cost.push_back(r.stats.cost_m);
  }
  return data;
}
#endif

// The quantiles of one method's exact runs on one world, its line of the table printed.
struct MethodLine {
  double cost, above, total, segment_checks;
};
MethodLine printMethodLine(const std::string& name, const Method& m, const Results& res,
                           double best, std::size_t seeds) {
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
  a << std::fixed << std::setprecision(3) << quantile(above, 0.5) << " [" << quantile(above, 0.75)
    << "]";
  t << std::fixed << std::setprecision(3) << quantile(total, 0.5) << " [" << quantile(total, 0.25)
    << "," << quantile(total, 0.75) << "]";
  std::cout << std::left << std::setw(30) << m.label << std::right << std::setw(3) << ok << "/"
            << std::left << std::setw(3) << seeds << std::right << std::setw(25) << c.str()
            << std::setw(20) << a.str() << std::setw(12) << std::setprecision(3)
            << quantile(find, 0.5) << std::setw(12) << quantile(shorten, 0.5) << std::setw(30)
            << t.str() << std::setw(11) << std::setprecision(0) << quantile(seg, 0.5)
            << std::setw(11) << quantile(pt, 0.5) << "\n";
  return {quantile(cost, 0.5), quantile(above, 0.5), quantile(total, 0.5), quantile(seg, 0.5)};
}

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
      const double median = midpointMedian(reach_ms);  // quantile() would drop the infinities
      std::cout << std::setprecision(4) << m.label << " reaches " << rope.label << "'s median cost "
                << target << " m in " << reached << "/" << reach_ms.size()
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

}  // namespace

rope::sim::OmplBenchmarkLog omplLog(const std::string& world, const std::vector<Method>& methods,
                                    const Results& res, const Settings& s,
                                    const rope::sim::RunStamp& stamp) {
  const std::string map_file = (fs::path(s.map_dir) / world / "map.bt").string();
  const std::string& map_hash = res.map_hash.at(world);
  const Vec3& start = res.start.at(world);
  const Vec3& goal = res.goal.at(world);
  rope::sim::OmplBenchmarkLog log;
  log.version = stamp.commit;
  log.experiment = "rope_bench_planner_" + world;
  log.properties = {{"rope_commit", "TEXT", stamp.commit},  {"rope_command", "TEXT", stamp.command},
                    {"rope_world", "TEXT", world},          {"rope_map", "TEXT", map_file},
                    {"rope_map_fnv1a64", "TEXT", map_hash}, {"rope_start", "TEXT", vecText(start)},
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
  log.time_limit_s = s.time_limit_s;
  log.memory_limit_mb = 0.0;
  log.runs_per_planner = s.seeds;
  log.total_time_s = res.seconds.at(world);
  for (const auto& m : methods) log.planners.push_back(omplPlanner(world, m, res.runs, s));
  return log;
}

#ifdef ROPE_HAVE_CHARTS
void writeFig9(const std::string& path, const std::string& world,
               const std::vector<Method>& methods, const std::vector<Run>& runs, std::size_t seeds,
               std::size_t window, const rope::sim::RunStamp& stamp) {
  namespace ch = rope::charts;
  const rope::paper::Fig9Data data = fig9DataOf(world, methods, runs);
  if (data.delta.size() < 2) {
    throw rope::sim::OutputError(path, "Fig. 9 needs at least 2 exact RRT-Rope runs on " + world +
                                           " (got " + std::to_string(data.delta.size()) + ")");
  }
  if (window == 0) window = 3 * seeds;
  const std::string avg =
      "moving average of " + std::to_string(window) + " runs, +/- 1 s.d. shaded";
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
  const std::size_t failed = data.failed;
  std::ostringstream title;
  title << "Fig. 9, RRT-Rope on " << world << ": delta trades processing time for path cost ("
        << data.delta.size() << " exact runs"
        << (failed ? ", " + std::to_string(failed) + " failed" : "") << "; " << avg << ")";
  f.title = title.str();
  f.footer = rope::paper::stampFooter(stamp);
  rope::paper::writeFigure(path, panels, f);
}
#endif

// Least-squares slope of log(y) against log(x).
double logLogSlope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double lx = std::log(x[i]);
    const double ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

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
    const MethodLine line = printMethodLine(name, m, res, best, seeds);
    median_total[m.label] = line.total;
    median_above[m.label] = line.above;
    median_cost[m.label] = line.cost;
    if (&m == &methods.front()) first = {line.cost, line.total, line.segment_checks};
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

void updateBestKnown(const std::string& name, const Settings& s, const Results& res) {
  const double cost = res.best_cost.at(name);
  if (!std::isfinite(cost) ||
      (res.prior_best.count(name) != 0 && cost >= res.prior_best.at(name))) {
    return;
  }
  // The map as the source tree names it, when it lies in the source tree.
  const fs::path map_file = fs::absolute(fs::path(s.map_dir) / name / "map.bt");
  const fs::path rel = map_file.lexically_relative(fs::absolute(ROPE_SOURCE_DIR));
  const std::string map_name =
      !rel.empty() && *rel.begin() != ".." ? rel.string() : map_file.string();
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

}  // namespace rope::bench_planner
