#pragma once
// Private: the tree of RRT* (Karaman & Frazzoli 2011) and its insertion with rewiring, shared by
// RrtStar and RRT-Rope's informed continuation (rrt_rope.cc).

#include "rope/planner/collision_checker.h"
#include "rope/planner/nearest_neighbors.h"
#include "rope/planner/termination.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>
#include <vector>

namespace rope::planner::detail {

// Volume (m^3) of the informed set of Gammell et al. (IROS 2014): the prolate hyperspheroid with
// foci c_min_m apart and transverse diameter c_best_m.
inline double informedSetVolume(double c_best_m, double c_min_m) {
  const double conj = std::sqrt(std::max(0.0, c_best_m * c_best_m - c_min_m * c_min_m)) / 2.0;
  return 4.0 * std::numbers::pi / 3.0 * (c_best_m / 2.0) * conj * conj;
}

// 1.1 gamma*_RRT* (Karaman & Frazzoli 2011, Theorem 38) in 3-D for a sampled set of volume_m3:
// 2 (1 + 1/3)^(1/3) (V / (4 pi / 3))^(1/3), metres.
inline double rrtStarGamma(double volume_m3) {
  return 1.1 * 2.0 * std::cbrt(4.0 / 3.0) * std::cbrt(volume_m3 / (4.0 * std::numbers::pi / 3.0));
}

// Rewiring moves whole subtrees, so each node keeps its children.
struct StarTree {
  std::vector<Vec3> position;
  std::vector<std::int32_t> parent;
  std::vector<double> cost;
  std::vector<std::vector<std::int32_t>> children;
  NearestNeighbors index;

  std::int32_t add(const Vec3& p, std::int32_t par) {
    const auto i = static_cast<std::int32_t>(position.size());
    position.push_back(p);
    parent.push_back(par);
    cost.push_back(par < 0 ? 0.0 : cost[static_cast<std::size_t>(par)] + (p - at(par)).norm());
    children.emplace_back();
    if (par >= 0) children[static_cast<std::size_t>(par)].push_back(i);
    index.add(p);
    return i;
  }
  [[nodiscard]] std::size_t size() const { return position.size(); }
  [[nodiscard]] const Vec3& at(std::int32_t i) const {
    return position[static_cast<std::size_t>(i)];
  }
  [[nodiscard]] double costOf(std::int32_t i) const { return cost[static_cast<std::size_t>(i)]; }

  void reparent(std::int32_t i, std::int32_t par) {
    auto& old = children[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    old.erase(std::find(old.begin(), old.end(), i));
    parent[static_cast<std::size_t>(i)] = par;
    children[static_cast<std::size_t>(par)].push_back(i);
    const double delta = costOf(par) + (at(i) - at(par)).norm() - costOf(i);
    std::vector<std::int32_t> stack{i};
    while (!stack.empty()) {
      const auto k = static_cast<std::size_t>(stack.back());
      stack.pop_back();
      cost[k] += delta;
      for (const auto c : children[k]) stack.push_back(c);
    }
  }
  [[nodiscard]] std::vector<Vec3> pathTo(std::int32_t i) const {
    std::vector<Vec3> out;
    for (; i >= 0; i = parent[static_cast<std::size_t>(i)]) out.push_back(at(i));
    std::reverse(out.begin(), out.end());
    return out;
  }
};

// Adds x under its cheapest neighbour within radius_m (its nearest node `near` always among the
// candidates) that sees it, then rewires every candidate that x reaches more cheaply. Returns the
// new node, or -1 when no candidate sees x or `poll` fired first. A node whose cost to come plus
// its distance to `goal` would exceed `cost_bound_m` is not added (-1): no path through it can
// beat the bound (pass infinity for none).
inline std::int32_t insertWithRewiring(StarTree& tree, const Vec3& x, std::int32_t near,
                                       double radius_m, const CollisionChecker& checker,
                                       TerminationPoll& poll, const Vec3& goal,
                                       double cost_bound_m) {
  std::vector<std::size_t> hood = tree.index.withinRadius(x, radius_m);
  if (std::find(hood.begin(), hood.end(), static_cast<std::size_t>(near)) == hood.end()) {
    hood.push_back(static_cast<std::size_t>(near));
  }
  std::vector<std::pair<double, std::int32_t>> by_cost;
  by_cost.reserve(hood.size());
  for (const auto h : hood) {
    const auto i = static_cast<std::int32_t>(h);
    by_cost.emplace_back(tree.costOf(i) + (x - tree.at(i)).norm(), i);
  }
  std::sort(by_cost.begin(), by_cost.end());
  const double to_goal = (goal - x).norm();
  std::int32_t parent = -1;
  for (const auto& [c, i] : by_cost) {
    if (c + to_goal > cost_bound_m) return -1;  // sorted: no later candidate does better
    if (poll.stop()) return -1;
    if (checker.isSegmentFree(tree.at(i), x)) {
      parent = i;
      break;
    }
  }
  if (parent < 0) return -1;
  const std::int32_t added = tree.add(x, parent);
  const double cost_new = tree.costOf(added);
  for (const auto& [c, i] : by_cost) {
    if (i == parent) continue;
    if (poll.stop()) break;  // the node is in; the rewiring left undone only costs quality
    const double via = cost_new + (tree.at(i) - x).norm();
    if (via < tree.costOf(i) - 1e-12 && checker.isSegmentFree(x, tree.at(i))) {
      tree.reparent(i, added);
    }
  }
  return added;
}

}  // namespace rope::planner::detail
