#pragma once
/// @file
/// A search tree of RRT-Connect / RRT-Rope: nodes with a position, a parent and a cost to the
/// root, indexed for nearest-neighbour queries.

#include "rope/planner/collision_checker.h"
#include "rope/planner/nearest_neighbors.h"
#include "rope/planner/termination.h"

#include <cstdint>
#include <vector>

namespace rope::planner {

/// Which tree: A grows from the start q_I, B from the goal q_G (Algorithm 1).
enum class TreeId : std::uint8_t { kA = 0, kB = 1 };

/// One node. parent is -1 at the root.
struct TreeNode {
  Vec3 position_m;
  std::int32_t parent = -1;
  double cost_m = 0.0;  ///< path length from the root through the parents
};

/// A rooted tree. Not copyable (it owns a k-d tree); movable. Nodes enter the k-d tree lazily, at
/// the next nearest() call, so that nodes added after the search (by the shortener) cost no
/// index insertion; nearest() is therefore not safe to call from several threads at once.
class Tree {
 public:
  /// Node indices are 32-bit: a tree never holds more nodes than this.
  static constexpr std::size_t kMaxNodes = 0x7fffffff;

  Tree(TreeId id, const Vec3& root_m);

  [[nodiscard]] TreeId id() const { return id_; }
  [[nodiscard]] std::size_t size() const { return nodes_.size(); }
  [[nodiscard]] const TreeNode& node(std::size_t i) const { return nodes_[i]; }

  /// Adds a node under `parent` (cost = parent cost + distance) and returns its index.
  std::int32_t add(const Vec3& p, std::int32_t parent);
  /// Adds the branch parent -> p with intermediate nodes every delta_m at most (the last node
  /// is p itself; ceil(|p - parent| / delta_m) nodes in all, eq. 2). Returns the index of p.
  /// @throws std::length_error when the branch would take the tree past kMaxNodes (planners
  ///         check their own, smaller caps before adding).
  std::int32_t addBranch(std::int32_t parent, const Vec3& p, double delta_m);
  /// The same in exactly `pieces` (>= 1) equal pieces, polling `poll` once per node: returns -1
  /// when it fired (the nodes added so far stay, hanging from parent).
  /// @throws std::length_error as addBranch.
  std::int32_t addBranch(std::int32_t parent, const Vec3& p, std::uint64_t pieces,
                         TerminationPoll& poll);
  /// Re-parents node i (its cost, not its descendants', is updated; see recomputeCosts).
  void setParent(std::int32_t i, std::int32_t parent);
  /// Recomputes every cost from the root through the parents.
  void recomputeCosts();

  /// Index of the node nearest to q.
  [[nodiscard]] std::int32_t nearest(const Vec3& q) const;
  /// The same, polling `poll` once per node entering the k-d tree (a branch of many nodes
  /// costs one insertion each): -1 when it fired.
  [[nodiscard]] std::int32_t nearest(const Vec3& q, TerminationPoll& poll) const;
  /// Node indices from node i up to the root (i first).
  [[nodiscard]] std::vector<std::int32_t> pathToRoot(std::int32_t i) const;

 private:
  TreeId id_;
  std::vector<TreeNode> nodes_;
  mutable NearestNeighbors index_;  ///< holds nodes_[0 .. index_.size())
};

}  // namespace rope::planner
