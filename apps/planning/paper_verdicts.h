#pragma once
// The verdicts of the paper's claims (a)-(f), computed from the run records (never typed in).

#include "paper_experiments.h"
#include "rope/records/experiment.h"

#include <nlohmann/json.hpp>

#include <vector>

namespace rope::paper {

/// The verdicts of the six claims, computed from `runs`:
/// {"claims": [{"id", "figure", "claim", "paper", "test", "ours", "verdict", "numbers"}, ...]},
/// verdict one of "holds", "holds partly", "does not hold", "not measured" (no runs for it).
/// `config.worlds` gives the order; `start_goal_m` the straight distance of each world's query.
[[nodiscard]] nlohmann::json computeVerdicts(const std::vector<rope::sim::RunRecord>& runs,
                                             const PaperConfig& config,
                                             const std::vector<double>& start_goal_m);

}  // namespace rope::paper
