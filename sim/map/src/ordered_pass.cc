#include "map_blocks.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <vector>

// The ordered pass: a sweep's hits and misses applied to the tree, subtree by subtree in parallel.

namespace rope::sim::mapping {
namespace {

// Applies one log-odds change per key, keys in ascending Morton order, walking the subtree under
// `top` (a node at depth `top_depth`; `top_created`: made empty for this pass) once. Like
// OccupancyOcTreeBase::updateNode, a change that clamping would undo (a miss on a voxel, or a
// pruned leaf, already at the lower clamp; a hit at the upper one) is skipped without expanding
// anything. Inner nodes are updated, and pruned when their children are equal leaves, as the walk
// leaves them, `top` last. Nodes are made and deleted through `ops`, which counts them.
class OrderedUpdater {
 public:
  OrderedUpdater(MapTree& ops, float lo, float hi, octomap::OcTreeNode* top, int top_depth,
                 bool top_created)
      : ops_(ops), lo_(lo), hi_(hi), top_(top_depth), depth_(top_depth - 1) {
    nodes_[top_] = top;
    created_[top_] = top_created;
  }

  void apply(std::uint64_t m, float delta) {
    int from = top_;
    if (depth_ >= top_) {
      const std::uint64_t x = m ^ prev_;
      const int level = (63 - std::countl_zero(x)) / 3;  // highest level where the paths split
      from = std::min(15 - level, depth_);
      for (int d = depth_ - 1; d > from; --d) finish(nodes_[d]);
    }
    prev_ = m;
    for (int d = from; d < 16; ++d) {
      octomap::OcTreeNode* node = nodes_[d];
      const unsigned pos = static_cast<unsigned>((m >> (3 * (15 - d))) & 7u);
      created_[d + 1] = false;
      if (!ops_.nodeChildExists(node, pos)) {
        if (!ops_.nodeHasChildren(node) && !created_[d]) {
          if (saturated(node, delta)) {  // a pruned leaf the change cannot alter
            depth_ = d;
            return;
          }
          ops_.expandNode(node);  // split the pruned leaf into eight equal children
        } else {
          ops_.createNodeChild(node, pos);
          created_[d + 1] = true;
        }
      }
      nodes_[d + 1] = ops_.getNodeChild(node, pos);
    }
    depth_ = 16;
    octomap::OcTreeNode* leaf = nodes_[16];
    if (!created_[16] && saturated(leaf, delta)) return;
    leaf->setLogOdds(std::clamp(leaf->getLogOdds() + delta, lo_, hi_));
  }

  void close() {
    for (int d = depth_ - 1; d >= top_; --d) finish(nodes_[d]);
    depth_ = top_ - 1;
  }

 private:
  [[nodiscard]] bool saturated(const octomap::OcTreeNode* node, float delta) const {
    return (delta < 0.0f && node->getLogOdds() <= lo_) ||
           (delta > 0.0f && node->getLogOdds() >= hi_);
  }
  void finish(octomap::OcTreeNode* node) {
    if (!ops_.pruneNode(node)) node->updateOccupancyChildren();
  }

  MapTree& ops_;
  float lo_, hi_;
  int top_;
  std::array<octomap::OcTreeNode*, 17> nodes_{};
  std::array<bool, 17> created_{};
  std::uint64_t prev_ = 0;
  int depth_;  // nodes_[top_..depth_] hold the path of the previous key; top_ - 1 before the first
};

// Depth of the subtrees that the ordered pass updates in parallel: 32^3 voxels each (6.4 m at
// 0.2 m), 8 blocks. At most 12, so that a block lies in one subtree.
constexpr int kGroupDepth = 11;
constexpr int kGroupShift = 3 * (16 - kGroupDepth);  // a voxel's Morton code >> this: its group

// The updates under one subtree of depth kGroupDepth: free blocks [block_begin, block_end) and
// hits [hit_begin, hit_end), with their counts, and where the pass found the subtree's top.
struct UpdateGroup {
  std::uint64_t key = 0;
  std::size_t block_begin = 0, block_end = 0, hit_begin = 0, hit_end = 0;
  std::size_t misses = 0;
  octomap::OcTreeNode* top = nullptr;  // null: nothing to do (empty, or under a pruned leaf that
                                       // none of its changes can alter)
  bool top_created = false;
};

std::vector<UpdateGroup> updateGroups(const FreeBlocks& free,
                                      const std::vector<std::uint64_t>& hits) {
  std::vector<UpdateGroup> groups;
  std::size_t b = 0, h = 0;
  constexpr int kBlockShift = kGroupShift - 12;
  while (b < free.keys.size() || h < hits.size()) {
    const std::uint64_t kb = b < free.keys.size() ? free.keys[b] >> kBlockShift : kNoKey;
    const std::uint64_t kh = h < hits.size() ? hits[h] >> kGroupShift : kNoKey;
    UpdateGroup g;
    g.key = std::min(kb, kh);
    g.block_begin = b;
    while (b < free.keys.size() && (free.keys[b] >> kBlockShift) == g.key) {
      for (const std::uint64_t w : free.blocks[b].bits)
        g.misses += static_cast<std::size_t>(std::popcount(w));
      ++b;
    }
    g.block_end = b;
    g.hit_begin = h;
    while (h < hits.size() && (hits[h] >> kGroupShift) == g.key) ++h;
    g.hit_end = h;
    groups.push_back(g);
  }
  return groups;
}

}  // namespace

void orderedPass(MapTree& tree, const FreeBlocks& free, const std::vector<std::uint64_t>& hits,
                 int threads, InsertStats& stats) {
  const float hit = tree.getProbHitLog();
  const float miss = tree.getProbMissLog();
  const float lo = tree.getClampingThresMinLog();
  const float hi = tree.getClampingThresMaxLog();
  std::vector<UpdateGroup> groups = updateGroups(free, hits);

  // The descent to each group's top, in ascending order, with OrderedUpdater's rules: a missing
  // child is made, a pruned leaf is split unless none of the group's changes can alter it.
  std::array<std::vector<octomap::OcTreeNode*>, kGroupDepth> above;  // inner nodes to finish
  for (UpdateGroup& g : groups) {
    stats.free_updates += g.misses;
    stats.occupied_updates += g.hit_end - g.hit_begin;
    if (g.misses == 0 && g.hit_end == g.hit_begin) continue;
    bool created = false;
    octomap::OcTreeNode* node = tree.ensureRoot(created);
    for (int d = 0; d < kGroupDepth && node != nullptr; ++d) {
      const unsigned pos = static_cast<unsigned>((g.key >> (3 * (kGroupDepth - 1 - d))) & 7u);
      bool child_created = false;
      if (!tree.nodeChildExists(node, pos)) {
        if (!tree.nodeHasChildren(node) && !created) {
          const float v = node->getLogOdds();
          const bool unaltered =
              (g.hit_end == g.hit_begin && v <= lo) || (g.misses == 0 && v >= hi);
          if (unaltered) {
            node = nullptr;  // a pruned leaf none of the group's changes can alter
            break;
          }
          tree.expandNode(node);
        } else {
          tree.createNodeChild(node, pos);
          child_created = true;
        }
      }
      if (above[d].empty() || above[d].back() != node) above[d].push_back(node);
      node = tree.getNodeChild(node, pos);
      created = child_created;
    }
    g.top = node;
    g.top_created = created;
  }

  tbb::enumerable_thread_specific<std::unique_ptr<MapTree>> counters;
  parallelFor(threads, groups.size(), 1, [&](const tbb::blocked_range<std::size_t>& r) {
    std::unique_ptr<MapTree>& counter = counters.local();
    if (!counter) counter = std::make_unique<MapTree>(tree.getResolution());
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const UpdateGroup& g = groups[i];
      if (g.top == nullptr) continue;
      OrderedUpdater updater(*counter, lo, hi, g.top, kGroupDepth, g.top_created);
      std::size_t h = g.hit_begin;
      for (std::size_t b = g.block_begin; b < g.block_end; ++b) {
        const std::uint64_t base = free.keys[b] << 12;
        for (int w = 0; w < 64; ++w) {
          std::uint64_t bits = free.blocks[b].bits[w];
          while (bits != 0) {
            const std::uint64_t m = base | (static_cast<std::uint64_t>(w) << 6) |
                                    static_cast<std::uint64_t>(std::countr_zero(bits));
            bits &= bits - 1;
            while (h < g.hit_end && hits[h] < m) updater.apply(hits[h++], hit);
            updater.apply(m, miss);
          }
        }
      }
      while (h < g.hit_end) updater.apply(hits[h++], hit);
      updater.close();
    }
  });
  for (std::unique_ptr<MapTree>& counter : counters) {
    if (counter) tree.absorbCount(*counter);
  }
  for (int d = kGroupDepth - 1; d >= 0; --d) {
    for (octomap::OcTreeNode* node : above[d]) {
      if (!tree.pruneNode(node)) node->updateOccupancyChildren();
    }
  }
}

}  // namespace rope::sim::mapping
