#pragma once
// Private: the steps every planner's solve() shares.

#include "counting_checker.h"
#include "rope/planner/certify.h"
#include "rope/planner/plan_result.h"

#include <chrono>
#include <utility>
#include <vector>

namespace rope::planner::detail {

inline double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Copies the counted checks into the result's stats and returns the result.
inline PlanResult finishCounted(PlanResult& result, const CountingChecker& counted) {
  result.stats.point_checks = counted.point_checks;
  result.stats.segment_checks = counted.segment_checks;
  return result;
}

// certify.h's certifyFoundPath on a path found, its grace recorded in `stats`.
inline FoundPathCertification certifyFound(const CollisionChecker& checker,
                                           std::vector<Vec3>& path, TerminationPoll& poll,
                                           PlannerStats& stats) {
  std::uint32_t grace = 0;
  const FoundPathCertification c = certifyFoundPath(checker, path, poll, &grace);
  stats.certify_grace_units += grace;
  stats.certified_after_stop |= c == FoundPathCertification::kCertifiedAfterStop;
  return c;
}

// Certifies `path` when asked (certify.h's certifyFoundPath: a failure gives kUncertified and no
// path; the termination condition firing first leaves the grace, and past it kTimeout and no
// path), then records it in the result: shorten_s from t1 (certification counts as
// shortening), waypoints, cost_m.
inline void recordPath(const CollisionChecker& checker, bool certify, std::vector<Vec3> path,
                       std::chrono::steady_clock::time_point t1, PlanResult& result,
                       TerminationPoll& poll) {
  if (certify) {
    const FoundPathCertification c = certifyFound(checker, path, poll, result.stats);
    if (c == FoundPathCertification::kStopped || c == FoundPathCertification::kFailed) {
      result.status = c == FoundPathCertification::kStopped ? PlannerStatus::kTimeout
                                                            : PlannerStatus::kUncertified;
      path.clear();
    }
  }
  result.stats.shorten_s = secondsSince(t1);
  result.stats.waypoints = path.size();
  result.stats.cost_m = pathCost_m(path);
  result.path = std::move(path);
}

}  // namespace rope::planner::detail
