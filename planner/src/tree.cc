#include "rope/planner/tree.h"

#include "pieces.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rope::planner {

Tree::Tree(TreeId id, const Vec3& root_m) : id_(id) { nodes_.push_back({root_m, -1, 0.0}); }

std::int32_t Tree::add(const Vec3& p, std::int32_t parent) {
  const double cost = nodes_[static_cast<std::size_t>(parent)].cost_m +
                      (p - nodes_[static_cast<std::size_t>(parent)].position_m).norm();
  nodes_.push_back({p, parent, cost});
  return static_cast<std::int32_t>(nodes_.size() - 1);
}

std::int32_t Tree::addBranch(std::int32_t parent, const Vec3& p, double delta_m) {
  const Vec3 from = nodes_[static_cast<std::size_t>(parent)].position_m;
  const auto pieces = detail::piecesOf((p - from).norm(), delta_m, kMaxNodes - nodes_.size());
  if (!pieces) {
    throw std::length_error("Tree::addBranch: a branch of " + std::to_string((p - from).norm()) +
                            " m at delta_m " + std::to_string(delta_m) +
                            " would exceed the tree's node limit");
  }
  const TerminationCondition never = TerminationCondition::never();
  TerminationPoll poll(never);
  return addBranch(parent, p, *pieces, poll);
}

std::int32_t Tree::addBranch(std::int32_t parent, const Vec3& p, std::uint64_t pieces,
                             TerminationPoll& poll) {
  if (pieces == 0 || pieces > kMaxNodes - nodes_.size()) {
    throw std::length_error("Tree::addBranch: " + std::to_string(pieces) +
                            " nodes would exceed the tree's node limit");
  }
  const Vec3 from = nodes_[static_cast<std::size_t>(parent)].position_m;
  const auto n = static_cast<double>(pieces);
  std::int32_t last = parent;
  for (std::uint64_t k = 1; k < pieces; ++k) {
    if (poll.stop()) return -1;
    last = add(from + (p - from) * (static_cast<double>(k) / n), last);
  }
  return add(p, last);
}

void Tree::setParent(std::int32_t i, std::int32_t parent) {
  auto& n = nodes_[static_cast<std::size_t>(i)];
  n.parent = parent;
  const auto& p = nodes_[static_cast<std::size_t>(parent)];
  n.cost_m = p.cost_m + (n.position_m - p.position_m).norm();
}

void Tree::recomputeCosts() {
  // Children lists from the parents, then a depth-first walk from the root.
  std::vector<std::int32_t> first_child(nodes_.size(), -1);
  std::vector<std::int32_t> next_sibling(nodes_.size(), -1);
  for (std::size_t i = 1; i < nodes_.size(); ++i) {
    const auto p = static_cast<std::size_t>(nodes_[i].parent);
    next_sibling[i] = first_child[p];
    first_child[p] = static_cast<std::int32_t>(i);
  }
  std::vector<std::int32_t> stack{0};
  nodes_[0].cost_m = 0.0;
  while (!stack.empty()) {
    const auto i = static_cast<std::size_t>(stack.back());
    stack.pop_back();
    for (auto c = first_child[i]; c >= 0; c = next_sibling[static_cast<std::size_t>(c)]) {
      auto& n = nodes_[static_cast<std::size_t>(c)];
      n.cost_m = nodes_[i].cost_m + (n.position_m - nodes_[i].position_m).norm();
      stack.push_back(c);
    }
  }
}

std::int32_t Tree::nearest(const Vec3& q) const {
  // Same insertion order as eager indexing, so the same k-d tree and the same answers.
  while (index_.size() < nodes_.size()) index_.add(nodes_[index_.size()].position_m);
  return static_cast<std::int32_t>(index_.nearest(q));
}

std::int32_t Tree::nearest(const Vec3& q, TerminationPoll& poll) const {
  while (index_.size() < nodes_.size()) {
    if (poll.stop()) return -1;
    index_.add(nodes_[index_.size()].position_m);
  }
  return static_cast<std::int32_t>(index_.nearest(q));
}

std::vector<std::int32_t> Tree::pathToRoot(std::int32_t i) const {
  std::vector<std::int32_t> out;
  for (; i >= 0; i = nodes_[static_cast<std::size_t>(i)].parent) out.push_back(i);
  return out;
}

}  // namespace rope::planner
