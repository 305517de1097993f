#include "rope/planner/rrt_connect.h"

#include "pieces.h"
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

enum class Branch { kFree, kBlocked, kTooMany, kStopped };

// A branch from -> to is usable when the segment is free and so is each intermediate node it will
// get: a checker's clearance is only a lower bound, so a point of a free segment may still fail
// isFree, and such a node would make the path fail its final certification. `pieces` gets the
// node count of the branch; one that would take `tree` past max_nodes is kTooMany, before any
// check.
Branch branchFree(const CollisionChecker& checker, const Tree& tree, const Vec3& from,
                  const Vec3& to, double delta, std::uint64_t max_nodes, TerminationPoll& poll,
                  std::uint64_t& pieces) {
  const std::uint64_t room = max_nodes > tree.size() ? max_nodes - tree.size() : 0;
  const auto n = detail::piecesOf((to - from).norm(), delta, room);
  if (!n) return Branch::kTooMany;
  pieces = *n;
  if (poll.stop()) return Branch::kStopped;
  if (!checker.isSegmentFree(from, to)) return Branch::kBlocked;
  const auto count = static_cast<double>(pieces);
  for (std::uint64_t k = 1; k < pieces; ++k) {
    if (poll.stop()) return Branch::kStopped;
    if (!checker.isFree(from + (to - from) * (static_cast<double>(k) / count))) {
      return Branch::kBlocked;
    }
  }
  return Branch::kFree;
}

Vec3 sampleIn(const Bounds& b, SplitMix64& rng) {
  return {rng.uniform(b.min_m.x(), b.max_m.x()), rng.uniform(b.min_m.y(), b.max_m.y()),
          rng.uniform(b.min_m.z(), b.max_m.z())};
}

}  // namespace

void RrtConnectOptions::validate() const {
  requirePositive("RrtConnectOptions", "delta_m", delta_m);
  if (use_epsilon) requirePositive("RrtConnectOptions", "epsilon_m", epsilon_m);
  if (max_tree_nodes < 2 || max_tree_nodes > Tree::kMaxNodes) {
    throw std::invalid_argument("RrtConnectOptions: max_tree_nodes: must be in [2, " +
                                std::to_string(Tree::kMaxNodes) + "] (got " +
                                std::to_string(max_tree_nodes) + ")");
  }
}

PlannerStatus checkEndpoints(const CollisionChecker& checker, const Vec3& start, const Vec3& goal) {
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
  const std::uint64_t cap = options.max_tree_nodes;
  TerminationPoll poll(termination, &stats.iterations);
  // Checks a branch and adds it; -1 when blocked, -2 when the search must stop.
  auto extend = [&](Tree& tree, std::int32_t near, const Vec3& to) -> std::int32_t {
    std::uint64_t pieces = 0;
    switch (branchFree(checker, tree, tree.node(static_cast<std::size_t>(near)).position_m, to,
                       delta, cap, poll, pieces)) {
      case Branch::kFree:
        break;
      case Branch::kBlocked:
        return -1;
      case Branch::kTooMany:
        stats.node_limit_reached = true;
        return -2;
      case Branch::kStopped:
        return -2;
    }
    const std::int32_t added = tree.addBranch(near, to, pieces, poll);
    return added < 0 ? -2 : added;
  };
  while (!poll.stopNow()) {
    ++stats.iterations;
    const Vec3 q = sampleIn(bounds, rng);
    ++stats.samples;
    std::int32_t joined_grow = -1;
    std::int32_t joined_other = -1;
    if (!options.use_epsilon) {
      if (checker.isFree(q)) {
        const std::int32_t near = grow->nearest(q, poll);
        if (near < 0) break;
        const std::int32_t added = extend(*grow, near, q);
        if (added == -2) break;
        if (added >= 0) {
          const std::int32_t near_other = other->nearest(q, poll);
          if (near_other < 0) break;
          const std::int32_t joined = extend(*other, near_other, q);
          if (joined == -2) break;
          if (joined >= 0) {
            joined_grow = added;
            joined_other = joined;
          }
        }
      }
    } else {
      const double eps = options.epsilon_m;
      const std::int32_t near = grow->nearest(q, poll);
      if (near < 0) break;
      const Vec3 from = grow->node(static_cast<std::size_t>(near)).position_m;
      const double d = (q - from).norm();
      const Vec3 target = d > eps ? Vec3(from + (q - from) * (eps / d)) : q;
      const std::int32_t added = d > 0.0 ? extend(*grow, near, target) : -1;
      if (added == -2) break;
      if (added >= 0) {
        // Connect: repeated epsilon steps from the other tree's nearest node to the new node.
        std::int32_t cur = other->nearest(target, poll);
        if (cur < 0) break;
        bool stop = false;
        while (true) {
          const Vec3 at = other->node(static_cast<std::size_t>(cur)).position_m;
          const double left = (target - at).norm();
          const Vec3 next = left > eps ? Vec3(at + (target - at) * (eps / left)) : target;
          const std::int32_t step = extend(*other, cur, next);
          if (step == -2) stop = true;
          if (step < 0) break;
          cur = step;
          if (left <= eps) {
            joined_grow = added;
            joined_other = cur;
            break;
          }
        }
        if (stop) break;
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
