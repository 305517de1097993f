#include "rope/planner/rrt_connect.h"

#include "rope/planner/planner.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace rope::planner {
namespace {

void requirePositive(const char* where, const char* field, double v) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw std::invalid_argument(std::string(where) + ": " + field +
                                ": must be positive and finite (got " + std::to_string(v) + ")");
  }
}

// A branch from -> to is usable when the segment is free and so is each intermediate node it will
// get: a checker's clearance is only a lower bound, so a point of a free segment may still fail
// isFree, and such a node would make the path fail its final certification.
bool branchFree(const CollisionChecker& checker, const Vec3& from, const Vec3& to, double delta) {
  if (!checker.isSegmentFree(from, to)) return false;
  const auto pieces = std::max<long>(1, static_cast<long>(std::ceil((to - from).norm() / delta)));
  for (long k = 1; k < pieces; ++k) {
    if (!checker.isFree(from + (to - from) * (static_cast<double>(k) / static_cast<double>(pieces)))) {
      return false;
    }
  }
  return true;
}

Vec3 sampleIn(const Bounds& b, SplitMix64& rng) {
  return {rng.uniform(b.min_m.x(), b.max_m.x()), rng.uniform(b.min_m.y(), b.max_m.y()),
          rng.uniform(b.min_m.z(), b.max_m.z())};
}

}  // namespace

void RrtConnectOptions::validate() const {
  requirePositive("RrtConnectOptions", "delta_m", delta_m);
  if (use_epsilon) requirePositive("RrtConnectOptions", "epsilon_m", epsilon_m);
}

PlannerStatus checkEndpoints(const CollisionChecker& checker, const Vec3& start,
                             const Vec3& goal) {
  const Bounds b = checker.bounds();
  if (!start.allFinite() || !b.contains(start) || !checker.isFree(start)) {
    return PlannerStatus::kInvalidStart;
  }
  if (!goal.allFinite() || !b.contains(goal) || !checker.isFree(goal)) {
    return PlannerStatus::kInvalidGoal;
  }
  return PlannerStatus::kExact;
}

PlannerStatus growRrtConnect(const CollisionChecker& checker, const RrtConnectOptions& options,
                             const TerminationCondition& termination, SplitMix64& rng,
                             Forest& forest, PlannerStats& stats) {
  options.validate();
  const Bounds bounds = checker.bounds();
  Tree* grow = &forest.a;
  Tree* other = &forest.b;
  const double delta = options.delta_m;
  while (!termination.shouldStop(stats.iterations)) {
    ++stats.iterations;
    const Vec3 q = sampleIn(bounds, rng);
    ++stats.samples;
    std::int32_t joined_grow = -1;
    std::int32_t joined_other = -1;
    if (!options.use_epsilon) {
      if (checker.isFree(q)) {
        const std::int32_t near = grow->nearest(q);
        if (branchFree(checker, grow->node(near).position_m, q, delta)) {
          const std::int32_t added = grow->addBranch(near, q, delta);
          const std::int32_t near_other = other->nearest(q);
          if (branchFree(checker, other->node(near_other).position_m, q, delta)) {
            joined_grow = added;
            joined_other = other->addBranch(near_other, q, delta);
          }
        }
      }
    } else {
      const double eps = options.epsilon_m;
      const std::int32_t near = grow->nearest(q);
      const Vec3 from = grow->node(near).position_m;
      const double d = (q - from).norm();
      const Vec3 target = d > eps ? Vec3(from + (q - from) * (eps / d)) : q;
      if (d > 0.0 && branchFree(checker, from, target, delta)) {
        const std::int32_t added = grow->addBranch(near, target, delta);
        // Connect: repeated epsilon steps from the other tree's nearest node to the new node.
        std::int32_t cur = other->nearest(target);
        while (true) {
          const Vec3 at = other->node(cur).position_m;
          const double left = (target - at).norm();
          const Vec3 next = left > eps ? Vec3(at + (target - at) * (eps / left)) : target;
          if (!branchFree(checker, at, next, delta)) break;
          cur = other->addBranch(cur, next, delta);
          if (left <= eps) {
            joined_grow = added;
            joined_other = cur;
            break;
          }
        }
      }
    }
    if (joined_grow >= 0) {
      if (grow == &forest.a) {
        forest.connect_a = joined_grow;
        forest.connect_b = joined_other;
      } else {
        forest.connect_a = joined_other;
        forest.connect_b = joined_grow;
      }
      return PlannerStatus::kExact;
    }
    std::swap(grow, other);
  }
  return PlannerStatus::kTimeout;
}

std::vector<Vec3> rawPath(const Forest& forest) {
  std::vector<Vec3> out;
  auto a = forest.a.pathToRoot(forest.connect_a);
  for (auto it = a.rbegin(); it != a.rend(); ++it) {
    out.push_back(forest.a.node(static_cast<std::size_t>(*it)).position_m);
  }
  const auto b = forest.b.pathToRoot(forest.connect_b);
  for (std::size_t k = 1; k < b.size(); ++k) {
    out.push_back(forest.b.node(static_cast<std::size_t>(b[k])).position_m);
  }
  return out;
}

}  // namespace rope::planner
