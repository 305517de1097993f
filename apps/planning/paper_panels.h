#pragma once
// The panels of the paper's Figs. 6-11, one per world (Fig. 11 one for all), and the text panel
// of the verdicts, drawn with rope::charts from run records.

#include "paper_experiments.h"
#include "paper_statistics.h"
#include "rope/charts/chart.h"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace rope::paper {

/// The data of one Fig. 9 (one world): per exact run, delta and its times and cost.
struct Fig9Data {
  std::string world;
  std::vector<double> delta, find_ms, shorten_ms, total_ms, cost;
  std::size_t failed = 0;  ///< runs that found no certified path (not drawn)
};

/// Fig. 9's data from the default RRT-Rope runs of the delta experiment on `world`.
[[nodiscard]] Fig9Data fig9Data(const Runs& runs, const std::string& world);

/// Fig. 9's three panels (processing time, path cost, cost against time, each over delta as the
/// moving average of `window` runs with the standard deviation shaded).
/// @throws rope::charts::ChartError with fewer than 2 runs.
[[nodiscard]] std::vector<rope::charts::Chart> fig9Panels(const Fig9Data& data, std::size_t window);

/// Fig. 6 on `world`: path cost against processing time, the rope on Informed RRT*'s path as
/// the moving average of `window` runs, the anytime planners per budget, the one-shot ones.
[[nodiscard]] rope::charts::Chart fig6Panel(const Runs& runs, const std::string& world,
                                            std::size_t window);
/// Fig. 7 on `world`: each shortener's standard-error ellipses per iteration count, RRT-Rope's.
[[nodiscard]] rope::charts::Chart fig7Panel(const Runs& runs, const std::string& world);
/// Fig. 8 on `world`: n_rope and m_rope over delta (geometric moving average of `window`
/// runs), with eq. 4 and the fit of eq. 6.
[[nodiscard]] rope::charts::Chart fig8Panel(const Runs& runs, const std::string& world,
                                            std::size_t window);
/// Fig. 10 on `world`: standardised g_t over delta, one curve per speed of the config.
[[nodiscard]] rope::charts::Chart fig10Panel(const Runs& runs, const PaperConfig& cfg,
                                             const std::string& world);
/// Fig. 11: delta* against the UAV speed, one curve per world.
[[nodiscard]] rope::charts::Chart fig11Panel(const Runs& runs, const PaperConfig& cfg);
/// The verdicts (computeVerdicts) as a text panel.
[[nodiscard]] rope::charts::Chart verdictPanel(const nlohmann::json& verdicts);

}  // namespace rope::paper
