// rope_bench_planner: RRT-Rope against its OMPL peers on the lidar-built maps of the worlds, on
// one and the same checker (PlanningMap). Prints a table of medians and quartiles on stdout,
// writes one CSV line per run, and can update worlds/best_known/<world>.json. Its flags are
// bench_planner_flags.h's, its runs bench_planner_runs.h's, its reports
// bench_planner_reports.h's.
#include "bench_planner_flags.h"
#include "bench_planner_reports.h"
#include "bench_planner_runs.h"
#include "build_info.h"
#include "cli_parse.h"
#include "rope/records/ompl_benchmark_log.h"
#include "rope/records/run_stamp.h"
#include "rope/sim/core/cli.h"

#include <CLI/CLI.hpp>

#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  using namespace rope::sim;
  using namespace rope::bench_planner;
  CLI::App app{
      "Benchmarks RRT-Rope (several delta) against OMPL peers on the same PlanningMap checker, "
      "for the return flight mission_end -> home of each world. Maps are read from "
      "MAP_DIR/<world>/map.bt; a missing map is built by running rope_map (next to this binary)."};
  Settings s;
  addFlags(app, s);
  if (const auto code = parseCommandLine(app, argc, argv, "rope_bench_planner")) return *code;

  return runMain("rope_bench_planner", [&]() {
    Outputs out(s);
    const RunStamp stamp =
        RunStamp::now(rope::buildCommit(), std::vector<std::string>(argv, argv + argc));
    checkSettings(app, s);
    const std::vector<Method> methods = buildMethods(s, parseDeltas(s));
    const auto world_names = s.worldNames();
    out.open(s);
    const Results res = runWorlds(s, methods, world_names, out);
    for (auto& [name, file] : out.ompl) {
      writeOmplBenchmarkLog(file->stream(), omplLog(name, methods, res, s, stamp));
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
