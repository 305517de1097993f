#include "rope/planner/rrt.h"

#include "solve_steps.h"
#include "rope/planner/certify.h"
#include "rope/planner/tree.h"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace rope::planner {
namespace {

std::vector<Vec3> treePath(const Tree& tree, std::int32_t leaf) {
  const auto up = tree.pathToRoot(leaf);
  std::vector<Vec3> out;
  out.reserve(up.size());
  for (auto it = up.rbegin(); it != up.rend(); ++it) {
    out.push_back(tree.node(static_cast<std::size_t>(*it)).position_m);
  }
  return out;
}

}  // namespace

void RrtOptions::validate() const {
  if (!std::isfinite(epsilon_m) || epsilon_m <= 0.0) {
    throw std::invalid_argument("RrtOptions: epsilon_m: must be positive and finite (got " +
                                std::to_string(epsilon_m) + ")");
  }
  if (!(goal_bias >= 0.0 && goal_bias <= 1.0)) {
    throw std::invalid_argument("RrtOptions: goal_bias: must be in [0, 1] (got " +
                                std::to_string(goal_bias) + ")");
  }
}

Rrt::Rrt(RrtOptions options, std::string name)
    : options_(options), name_(std::move(name)), rng_(options.seed) {
  options_.validate();
}

PlanResult Rrt::solve(const CollisionChecker& checker, const Vec3& start, const Vec3& goal,
                      const TerminationCondition& termination) {
  detail::SolveRun run = detail::beginSolve(checker, start, goal, rng_, options_.seed);
  if (!run.endpointsValid()) return run.finish();
  PlanResult& result = run.result;
  const detail::CountingChecker& counted = run.counted;

  const auto t0 = std::chrono::steady_clock::now();
  const Bounds bounds = counted.bounds();
  const double eps = options_.epsilon_m;
  Tree tree(TreeId::kA, start);
  std::int32_t reached = -1;
  // The start itself may already see the goal.
  if ((goal - start).norm() <= eps && counted.isSegmentFree(start, goal)) {
    reached = tree.add(goal, 0);
  }
  while (reached < 0 && !termination.shouldStop(result.stats.iterations)) {
    ++result.stats.iterations;
    ++result.stats.samples;
    Vec3 q;
    if (rng_.uniform01() < options_.goal_bias) {
      q = goal;
    } else {
      q = Vec3(rng_.uniform(bounds.min_m.x(), bounds.max_m.x()),
               rng_.uniform(bounds.min_m.y(), bounds.max_m.y()),
               rng_.uniform(bounds.min_m.z(), bounds.max_m.z()));
    }
    const std::int32_t near = tree.nearest(q);
    const Vec3 from = tree.node(static_cast<std::size_t>(near)).position_m;
    const double d = (q - from).norm();
    if (d <= 0.0) continue;
    const Vec3 to = d > eps ? Vec3(from + (q - from) * (eps / d)) : q;
    if (!counted.isSegmentFree(from, to)) continue;
    const std::int32_t added = tree.add(to, near);
    if (to == goal) {
      reached = added;
    } else if ((goal - to).norm() <= eps && counted.isSegmentFree(to, goal)) {
      reached = tree.add(goal, added);
    }
  }
  result.stats.find_s = detail::secondsSince(t0);
  result.stats.nodes_a_found = tree.size();
  result.stats.nodes_a = tree.size();
  if (reached < 0) {
    result.status = PlannerStatus::kTimeout;
    return run.finish();
  }
  const auto t1 = std::chrono::steady_clock::now();
  std::vector<Vec3> path = treePath(tree, reached);
  result.stats.waypoints_found = path.size();
  result.stats.cost_found_m = pathCost_m(path);
  TerminationPoll poll(termination);
  detail::recordPath(checker, options_.certify, std::move(path), t1, result, poll);
  return run.finish();
}

}  // namespace rope::planner
