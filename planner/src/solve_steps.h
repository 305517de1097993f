#pragma once
// Private: the steps every planner's solve() shares.

#include "counting_checker.h"
#include "rope/planner/certify.h"
#include "rope/planner/plan_result.h"
#include "rope/planner/planner.h"
#include "rope/planner/rng.h"

#include <chrono>
#include <cstdint>
#include <utility>
#include <vector>

namespace rope::planner::detail {

inline double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Appends (t_s, cost_m) to stats.cost_over_time when it is below the last point (anytime curves
// only go down; a phase that keeps the path as it was records nothing).
inline void recordBest(PlannerStats& stats, double t_s, double cost_m) {
  if (stats.cost_over_time.empty() || cost_m < stats.cost_over_time.back().cost_m) {
    stats.cost_over_time.push_back({t_s, cost_m});
  }
}

// Copies the counted checks into the result's stats and returns the result.
inline PlanResult finishCounted(PlanResult& result, const CountingChecker& counted) {
  result.stats.point_checks = counted.point_checks;
  result.stats.segment_checks = counted.segment_checks;
  return result;
}

// What every solve() begins with: the checker wrapped to count its calls (for PlannerStats)
// and the endpoints checked through it (result.status: kExact when both are valid, else
// kInvalidStart or kInvalidGoal). finish() copies the counts into the result and returns it.
class SolveRun {
 public:
  SolveRun(const CollisionChecker& checker, const Vec3& start, const Vec3& goal)
      : counted(checker) {
    result.status = checkEndpoints(counted, start, goal);
  }
  SolveRun(const SolveRun&) = delete;
  SolveRun& operator=(const SolveRun&) = delete;

  [[nodiscard]] bool endpointsValid() const { return result.status == PlannerStatus::kExact; }
  [[nodiscard]] PlanResult finish() { return finishCounted(result, counted); }

  CountingChecker counted;
  PlanResult result;
};

// The prologue of a solve(): SolveRun on the query.
inline SolveRun beginSolve(const CollisionChecker& checker, const Vec3& start, const Vec3& goal) {
  return SolveRun(checker, start, goal);
}

// The same for a seeded planner, whose engine starts again from `seed` (one query with one seed
// always gives the same path).
inline SolveRun beginSolve(const CollisionChecker& checker, const Vec3& start, const Vec3& goal,
                           SplitMix64& rng, std::uint64_t seed) {
  rng = SplitMix64(seed);
  return SolveRun(checker, start, goal);
}

// certify.h's certifyFoundPath on a path found, its grace recorded in `stats`.
inline FoundPathCertification certifyFound(const CollisionChecker& checker, std::vector<Vec3>& path,
                                           TerminationPoll& poll, PlannerStats& stats) {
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
