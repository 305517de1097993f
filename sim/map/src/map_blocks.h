// What the mapper's files share: Morton codes of octomap keys, the blocks of free voxels a sweep
// clears, the tree type the mapper grows, and the ordered pass that applies a sweep to it.
#pragma once

#include "rope/sim/map/mapper.h"

#include <octomap/OcTree.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace rope::sim::mapping {

// Morton code of an octomap key: bit 3i holds bit i of k[0], 3i+1 of k[1], 3i+2 of k[2], so the
// three bits of level i are octomap's child index at that level and ascending codes visit the tree
// depth first.
struct MortonTable {
  std::array<std::uint64_t, 256> spread{};
  MortonTable() {
    for (std::uint64_t v = 0; v < 256; ++v) {
      std::uint64_t s = 0;
      for (int b = 0; b < 8; ++b) s |= ((v >> b) & 1u) << (3 * b);
      spread[v] = s;
    }
  }
};
inline const MortonTable kMorton;

inline std::uint64_t spread16(std::uint16_t v) {
  return kMorton.spread[v & 0xFF] | (kMorton.spread[v >> 8] << 24);
}
inline std::uint64_t morton(const octomap::OcTreeKey& k) {
  return spread16(k[0]) | (spread16(k[1]) << 1) | (spread16(k[2]) << 2);
}
inline std::uint16_t compact16(std::uint64_t m) {
  std::uint16_t v = 0;
  for (int b = 0; b < 16; ++b) v |= static_cast<std::uint16_t>(((m >> (3 * b)) & 1u) << b);
  return v;
}
inline octomap::OcTreeKey unmorton(std::uint64_t m) {
  return octomap::OcTreeKey(compact16(m), compact16(m >> 1), compact16(m >> 2));
}

// 16^3 voxels, one bit each, indexed by the low 12 Morton bits: an aligned subtree of depth 4.
struct Block {
  std::array<std::uint64_t, 64> bits{};
};

// The free voxels one thread found: blocks keyed by the Morton code's upper 36 bits.
struct BlockSet {
  std::unordered_map<std::uint64_t, std::uint32_t> index;
  std::vector<Block> blocks;
  std::vector<std::uint64_t> keys;
  std::uint64_t cached_key = ~0ull;
  Block* cached = nullptr;

  void set(std::uint64_t m) {
    const std::uint64_t bk = m >> 12;
    if (bk != cached_key) {
      auto [it, fresh] = index.try_emplace(bk, static_cast<std::uint32_t>(blocks.size()));
      if (fresh) {
        blocks.emplace_back();
        keys.push_back(bk);
      }
      cached_key = bk;
      cached = &blocks[it->second];
    }
    const std::uint64_t local = m & 0xFFF;
    cached->bits[local >> 6] |= 1ull << (local & 63);
  }
};

// Grants the mapper the one protected step octomap lacks in its public API: creating the root.
class MapTree final : public octomap::OcTree {
 public:
  using octomap::OcTree::OcTree;
  octomap::OcTreeNode* ensureRoot(bool& created) {
    created = root == nullptr;
    if (created) {
      root = new octomap::OcTreeNode();
      ++tree_size;
      size_changed = true;
    }
    return root;
  }
  // A worker's node operations (createNodeChild, expandNode, pruneNode) change the nodes they are
  // given but count the change on the tree object they are called on. Workers that update
  // disjoint subtrees of this tree call them on a counter of their own, a MapTree that holds no
  // nodes; this adds a counter's count to this tree's and clears it.
  void absorbCount(MapTree& counter) {
    tree_size +=
        counter.tree_size;  // unsigned: a counter that lost nodes wrapped, the sum is right
    size_changed = size_changed || counter.size_changed;
    counter.tree_size = 0;
    counter.size_changed = false;
  }
};

// Key coordinates of the cells of 8^3 voxels (a voxel key >> kCellBits on each axis).
constexpr int kCellBits = 3;
constexpr double kCellVoxels = 1 << kCellBits;

constexpr std::uint64_t kNoKey = ~0ull;
// A return beyond max_range_m: no hit, its ray clears up to max_range_m.
constexpr std::uint64_t kFarKey = ~0ull - 1;

// Runs body(range) over [0, count) in grains of `grain`, on `threads` threads (0: all cores).
template <class Body>
void parallelFor(int threads, std::size_t count, std::size_t grain, const Body& body) {
  const tbb::blocked_range<std::size_t> all(0, count, grain);
  if (threads > 0) {
    tbb::task_arena arena(threads);
    arena.execute([&] { tbb::parallel_for(all, body); });
  } else {
    tbb::parallel_for(all, body);
  }
}

// The free voxels of a sweep: blocks in ascending key order.
struct FreeBlocks {
  std::vector<std::uint64_t> keys;
  std::vector<Block> blocks;

  Block* find(std::uint64_t key) {
    const auto it = std::lower_bound(keys.begin(), keys.end(), key);
    if (it == keys.end() || *it != key) return nullptr;
    return &blocks[static_cast<std::size_t>(it - keys.begin())];
  }
};

// One ordered pass over the union of hits and misses, as if one walk applied them all in
// ascending Morton order. A serial descent finds (or makes) the top of every group's subtree, the
// groups' subtrees are updated in parallel (each one walk, as OrderedUpdater), and the inner nodes
// above them are finished last, deepest first. Each node is changed by one thread only, and each
// subtree's result depends on its own changes only: the map is the same for any thread count.
void orderedPass(MapTree& tree, const FreeBlocks& free, const std::vector<std::uint64_t>& hits,
                 int threads, InsertStats& stats);

}  // namespace rope::sim::mapping
