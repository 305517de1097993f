#include "rope/planner/plan_result.h"

namespace rope::planner {

const char* toString(PlannerStatus status) {
  switch (status) {
    case PlannerStatus::kExact:
      return "exact";
    case PlannerStatus::kTimeout:
      return "timeout";
    case PlannerStatus::kInvalidStart:
      return "invalid_start";
    case PlannerStatus::kInvalidGoal:
      return "invalid_goal";
    case PlannerStatus::kUncertified:
      return "uncertified";
  }
  return "unknown";
}

double pathCost_m(const std::vector<Vec3>& waypoints) {
  double c = 0.0;
  for (std::size_t i = 1; i < waypoints.size(); ++i) c += (waypoints[i] - waypoints[i - 1]).norm();
  return c;
}

}  // namespace rope::planner
