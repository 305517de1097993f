#pragma once
// The paper's figures and verdicts from run records (issue #11, items 3 and 7): one PNG per
// figure (fig6.png ... fig11.png, one panel per world), the verdict of each claim (a)-(f)
// computed from the records (never typed in), and the summary page paper.png.

#include "paper_experiments.h"
#include "rope/charts/chart.h"
#include "rope/records/experiment.h"
#include "rope/records/run_stamp.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace rope::paper {

/// The data of one Fig. 9 (one world): per exact run, delta and its times and cost.
struct Fig9Data {
  std::string world;
  std::vector<double> delta, find_ms, shorten_ms, total_ms, cost;
  std::size_t failed = 0;  ///< runs that found no certified path (not drawn)
};

/// Fig. 9's three panels (processing time, path cost, cost against time, each over delta as the
/// moving average of `window` runs with the standard deviation shaded).
/// @throws rope::charts::ChartError with fewer than 2 runs.
[[nodiscard]] std::vector<rope::charts::Chart> fig9Panels(const Fig9Data& data,
                                                          std::size_t window);

/// Draws `panels` on one page (rope::charts::writeFigurePng) written to `path` whole or not at
/// all. @throws rope::sim::OutputError naming the file when the chart cannot be drawn or written.
void writeFigure(const std::string& path, const std::vector<rope::charts::Chart>& panels,
                 const rope::charts::FigureOptions& options);

/// The "rope <commit> | host | cpu | date | command" footer of every figure.
[[nodiscard]] std::string stampFooter(const rope::sim::RunStamp& stamp);

/// The verdicts of the six claims, computed from `runs`:
/// {"claims": [{"id", "figure", "claim", "paper", "ours", "verdict", "numbers"}, ...]}, verdict
/// one of "holds", "holds partly", "does not hold", "not measured" (no runs for it).
/// `worlds` gives the order; `start_goal_m` the straight distance of each world's query.
[[nodiscard]] nlohmann::json computeVerdicts(const std::vector<rope::sim::RunRecord>& runs,
                                             const PaperConfig& config,
                                             const std::vector<double>& start_goal_m);

/// The delta model of `delta: auto` (rope/sim/scenario/delta_model.h) fitted on the delta experiment:
/// per planner (rrt-rope, rrt-rope-escape), world (its query's straight distance,
/// `start_goal_m`) and speed of config.speeds_mps, delta* = the delta of least mean g_t over the
/// seeds, as Figs. 10-11 show it for rrt-rope.
/// {"format": "rope-delta-model", "version": 1, "fitted_from": {...}, "points": [{"planner",
/// "world", "distance_m", "speed_mps", "delta_m", "g_t_s"}, ...]}; no points without delta runs.
[[nodiscard]] nlohmann::json deltaModelJson(const std::vector<rope::sim::RunRecord>& runs,
                                            const PaperConfig& config,
                                            const std::vector<double>& start_goal_m);

/// Writes DIR/fig6.png ... fig11.png and DIR/paper.png (each whole or not at all).
/// @throws rope::sim::OutputError naming the file when a chart cannot be drawn or written.
void writeFigures(const std::string& dir, const std::vector<rope::sim::RunRecord>& runs,
                  const PaperConfig& config, const nlohmann::json& verdicts,
                  const rope::sim::RunStamp& stamp);

}  // namespace rope::paper
