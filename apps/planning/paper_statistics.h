#pragma once
// The statistics of the paper's figures and verdicts over run records: which runs an experiment
// holds, the rows of the delta experiment, the fit of eq. 6, the g_t curve of eq. 7, and the
// mean points of Fig. 7. The figure panels (paper_panels.h) and the verdicts
// (paper_verdicts.h) draw and judge the same numbers from here.

#include "rope/records/experiment.h"

#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace rope::paper {

using Runs = std::vector<rope::sim::RunRecord>;

/// The methods of the experiments as run records name them.
inline constexpr const char* kRopeOnInformed = "rrt-rope on informed-rrt-star";
inline const std::vector<std::string> kAnytime{"rrt-star", "informed-rrt-star",
                                               "informed-rrt-star-noeps"};
inline const std::vector<std::string> kOneShot{"rrt", "rrt-connect-eps", "a-star"};
inline const std::vector<std::string> kShorteners{"partial-shortcut", "partial-shortcut-noeps",
                                                  "partial-shortcut-rrt", "node-pruning",
                                                  "elastic-strips"};
inline const std::vector<std::string> kRopes{"rrt-rope", "rrt-rope-paper"};

/// A run that found a certified path (the only ones charted or judged).
[[nodiscard]] bool isExact(const rope::sim::RunRecord& r);

/// The runs of one experiment, world and method, in record order.
[[nodiscard]] std::vector<const rope::sim::RunRecord*> pick(const Runs& runs,
                                                            const std::string& experiment,
                                                            const std::string& world,
                                                            const std::string& method);

/// Whether `experiment` has an exact run on `world`.
[[nodiscard]] bool anyExact(const Runs& runs, const std::string& experiment,
                            const std::string& world);

/// The runs grouped by their swept value (Fig. 7's iteration count), in increasing order.
[[nodiscard]] std::map<double, std::vector<const rope::sim::RunRecord*>> byValue(
    const std::vector<const rope::sim::RunRecord*>& rs);

/// Mean and one standard deviation either side of (x, y) samples grouped by x.
struct Grouped {
  std::vector<double> x, mean, lo, hi;
};
[[nodiscard]] Grouped groupByX(const std::vector<std::pair<double, double>>& xy);

/// The mean time (ms, search + shortening) and cost of the exact runs, with the samples.
struct MeanPoint {
  double t_ms = 0, cost = 0;
  std::vector<double> ts, cs;
};
[[nodiscard]] MeanPoint meanPoint(const std::vector<const rope::sim::RunRecord*>& rs);

/// One exact run of the delta experiment: its delta, cost, time (at least 1 us), the tree
/// nodes before and after the rope, and the waypoints found and kept.
struct DeltaRow {
  double delta, cost, total_s, n_before, n_rope, m_found, m_rope;
};
[[nodiscard]] std::vector<DeltaRow> deltaRows(const Runs& runs, const std::string& world,
                                              const std::string& method);

/// Least-squares n(delta) = k2 / delta + k3 / delta^2 over the rows (eq. 6's upper form) and
/// its R^2; NaN with fewer than 3 rows or a singular system.
struct Eq6Fit {
  double k2 = std::nan(""), k3 = std::nan(""), r2 = std::nan("");
};
[[nodiscard]] Eq6Fit fitEq6(const std::vector<DeltaRow>& rows);

/// g_t = c / v + t (eq. 7) per delta, averaged over the seeds; delta* its minimiser.
struct GCurve {
  std::vector<double> delta, g;
  double delta_star = std::nan(""), g_star = std::nan("");
};
[[nodiscard]] GCurve gCurve(const std::vector<DeltaRow>& rows, double v);

}  // namespace rope::paper
