#pragma once
// The paper's figures and verdicts from run records: one PNG per figure (fig6.png ... fig11.png,
// one panel per world), the verdict of each claim (a)-(f) computed from the records (never typed
// in, paper_verdicts.h), the delta model (paper_json.h), and the summary page paper.png. The
// panels are paper_panels.h's, their statistics paper_statistics.h's.

#include "paper_experiments.h"
#include "paper_json.h"
#include "paper_panels.h"
#include "paper_verdicts.h"
#include "rope/charts/chart.h"
#include "rope/records/experiment.h"
#include "rope/records/run_stamp.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace rope::paper {

/// Draws `panels` on one page (rope::charts::writeFigurePng) written to `path` whole or not at
/// all. @throws rope::sim::OutputError naming the file when the chart cannot be drawn or written.
void writeFigure(const std::string& path, const std::vector<rope::charts::Chart>& panels,
                 const rope::charts::FigureOptions& options);

/// The "rope <commit> | host | cpu | date | command" footer of every figure.
[[nodiscard]] std::string stampFooter(const rope::sim::RunStamp& stamp);

/// Writes DIR/fig6.png ... fig11.png and DIR/paper.png (each whole or not at all).
/// @throws rope::sim::OutputError naming the file when a chart cannot be drawn or written.
void writeFigures(const std::string& dir, const std::vector<rope::sim::RunRecord>& runs,
                  const PaperConfig& config, const nlohmann::json& verdicts,
                  const rope::sim::RunStamp& stamp);

}  // namespace rope::paper
