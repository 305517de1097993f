#include "paper_json.h"

#include "paper_statistics.h"

#include <array>
#include <cmath>
#include <string>

namespace rope::paper {

namespace {

using nlohmann::json;

// The planners of the delta experiment that the delta model is fitted for.
constexpr std::array<const char*, 2> kModelPlanners{"rrt-rope", "rrt-rope-escape"};

}  // namespace

json deltaModelJson(const Runs& runs, const PaperConfig& config,
                    const std::vector<double>& start_goal_m) {
  json points = json::array();
  for (const char* planner : kModelPlanners) {
    for (std::size_t wi = 0; wi < config.worlds.size() && wi < start_goal_m.size(); ++wi) {
      const std::string& w = config.worlds[wi];
      const auto rows = deltaRows(runs, w, planner);
      if (rows.empty()) continue;
      for (const double v : config.speeds_mps) {
        const GCurve g = gCurve(rows, v);
        if (!std::isfinite(g.delta_star)) continue;
        points.push_back({{"planner", planner},
                          {"world", w},
                          {"distance_m", start_goal_m[wi]},
                          {"speed_mps", v},
                          {"delta_m", g.delta_star},
                          {"g_t_s", g.g_star}});
      }
    }
  }
  return {{"format", "rope-delta-model"},
          {"version", 1},
          {"fitted_from",
           {{"experiment", "delta"},
            {"planners", kModelPlanners},
            {"seeds", config.delta_seeds},
            {"deltas_m", config.deltas},
            {"statistic",
             "per world and speed, the delta of least mean g_t = c / v + t over the "
             "seeds' exact runs (eq. 7; t the run's find + shorten time)"}}},
          {"points", points}};
}

}  // namespace rope::paper
