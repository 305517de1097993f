#include "fly_format.h"

#include "fly_outputs.h"

#include <filesystem>
#include <iomanip>
#include <sstream>

namespace rope::sim::fly {

std::string join(const std::string& dir, const std::string& name) {
  return (std::filesystem::path(dir) / name).string();
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

std::string xyz(const Eigen::Vector3d& p) {
  return fixed(p.x(), 2) + ", " + fixed(p.y(), 2) + ", " + fixed(p.z(), 2);
}

nlohmann::json vec3Json(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

const PlanAttempt* firstPlan(const FlightReport& report) {
  return report.plans.empty() ? nullptr : &report.plans.front();
}

double plannedDelta_m(const FlyRun& run, const PlanAttempt* plan) {
  if (!run.scenario.planner.delta_auto) return run.scenario.planner.delta_m;
  if (plan == nullptr || !plan->delta_selection || plan->delta_selection->chosen < 0) return 0.0;
  return plan->delta_selection->chosen_delta_m;
}

std::string deltaText(const FlyRun& run, const PlanAttempt* plan) {
  const double d = plannedDelta_m(run, plan);
  if (!run.scenario.planner.delta_auto) return fixed(d, 2) + " m";
  return d > 0.0 ? "auto: " + fixed(d, 2) + " m" : std::string("auto");
}

}  // namespace rope::sim::fly
