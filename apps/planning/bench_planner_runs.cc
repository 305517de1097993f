#include "bench_planner_runs.h"

#include "best_known.h"
#include "rope/planner_ompl/planner_registry.h"
#include "rope/planner/rrt_rope.h"
#include "rope/sim/core/cli.h"
#include "rope/sim/core/errors.h"

#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>

namespace rope::bench_planner {

namespace {

namespace fs = std::filesystem;
using rope::planner::PlannerStatus;
using rope::sim::InputError;

}  // namespace

rope::planner::PlanResult runOne(const rope::sim::BenchWorld& w, const Method& m,
                                 std::uint64_t seed, double time_limit_s, double anytime_budget_s) {
  std::unique_ptr<rope::planner::Planner> planner;
  if (m.planner == "rrt-rope" && !m.departure.empty()) {
    rope::planner::RrtRopeOptions o;
    o.delta_m = m.delta_m;
    o.seed = seed;
    o.shortening = withDeparture(m.departure, m.delta_m);
    planner = std::make_unique<rope::planner::RrtRope>(o, m.planner);
  } else if (m.variant) {
    rope::planner::RrtRopeOptions o = rope::planner::RrtRopeOptions::fast(m.delta_m, seed);
    o.restarts = m.restarts;
    o.shortening.taut_corners = m.taut;
    o.informed_continuation = m.informed;
    o.escape_when_promising = m.gate;
    planner = std::make_unique<rope::planner::RrtRope>(o, m.planner);
  } else {
    planner = rope::planner::makePlanner(m.planner, {m.delta_m, seed});
  }
  const auto termination = rope::planner::TerminationCondition::afterSeconds(
      m.anytime ? anytime_budget_s : time_limit_s);
  // The return flight: from the mission's end back home.
  return planner->solve(w.checker(), w.start, w.goal, termination);
}

Outputs::Outputs(const Settings& s) {
  using rope::sim::removeStaleOutputs;
  if (!s.csv_path.empty()) {
    removeStaleOutputs(fs::path(s.csv_path).parent_path(),
                       {fs::path(s.csv_path).filename().c_str()});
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
      ompl[name] =
          std::make_unique<rope::sim::AtomicFile>(omplLogPath(s.ompl_log_path, name, names.size()));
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

void Outputs::open(const Settings& s) {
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

void Outputs::write(const Run& r, const Method& m) {
  const auto& st = r.stats;
  if (csv) {
    csv->stream() << r.world << "," << m.label << "," << m.planner << "," << m.delta_m << ","
                  << r.seed << "," << rope::planner::toString(r.status) << "," << st.cost_m << ","
                  << st.cost_found_m << "," << st.find_s << "," << st.shorten_s << ","
                  << st.find_s + st.shorten_s << "," << st.segment_checks << ","
                  << st.shorten_segment_checks << "," << st.point_checks << "," << st.samples << ","
                  << st.waypoints_found << "," << st.waypoints << "," << st.nodes_a_found << ","
                  << st.nodes_b_found << "," << st.nodes_a << "," << st.nodes_b << ","
                  << st.shortcuts << "," << st.shorten_passes << "\n";
  }
  if (anytime && r.status == PlannerStatus::kExact) {
    for (const auto& p : st.cost_over_time) {
      anytime->stream() << r.world << "," << m.label << "," << r.seed << "," << p.t_s << ","
                        << p.cost_m << "\n";
    }
  }
}

void Outputs::commit() {
  if (csv) csv->commit();
  if (anytime) anytime->commit();
  for (auto& [name, file] : ompl) file->commit();
}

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
    if (auto b =
            rope::sim::bench::readBestKnown(fs::path(s.best_dir) / (name + ".json"), w.map_hash)) {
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

}  // namespace rope::bench_planner
