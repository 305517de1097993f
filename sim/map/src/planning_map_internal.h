// What the planning map's files share: the block and cluster geometry, the cells' verdicts, and
// the scratch and block types private to PlanningMap.
#pragma once

#include "rope/sim/map/planning_map.h"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <tuple>
#include <vector>

namespace rope::sim::planning_map_detail {

constexpr float kFar = std::numeric_limits<float>::infinity();
constexpr int kB = PlanningMap::kBlockVoxels;  // block edge, voxels
constexpr int kBlockCells = kB * kB * kB;
constexpr int kC = 2 * kB;       // cluster edge, voxels (2 x 2 x 2 blocks)
constexpr int kTreeDepth = 16;   // octomap's key depth
constexpr int kBlockDepth = 12;  // tree depth of a block's node (16^3 voxels)
constexpr std::size_t kMaxTableBlocks = std::size_t{1} << 25;  // 512 MiB of block table
constexpr std::size_t kBatch = 4096;                           // blocks read per batch

inline int localIndex(int x, int y, int z) { return x | (y << 4) | (z << 8); }

// Below this excess clearance a point counts as blocked: keeps isSegmentFree's steps finite.
inline double minStep(double resolution_m) { return 0.05 * resolution_m; }

// isFree's verdict on a cell, from the cell's stored distance alone (PlanningMap::storeVerdicts).
enum Verdict : std::uint8_t { kVerdictBlocked = 0, kVerdictFree = 1, kVerdictUnsure = 2 };

inline Verdict verdictAt(const float* block, int index) {
  const auto* tail = reinterpret_cast<const std::uint8_t*>(block + kBlockCells);
  return static_cast<Verdict>((tail[index >> 2] >> (2 * (index & 3))) & 3u);
}

// One line of the separable squared distance transform from cell centres to blocked voxel *boxes*
// (half-size 1/2 in grid units): d[x] = min_q f[q] + g(x - q) with g(0) = 0 and
// g(n) = (|n| - 1/2)^2. For q < x, g(x - q) = (y - q)^2 at y = x - 1/2, and for q > x at
// y = x + 1/2 (the other half-offset only gives more), so d[x] = min(f[x], E(x - 1/2), E(x + 1/2))
// where E(y) = min_q f[q] + (y - q)^2 is the lower envelope of parabolas of Felzenszwalb and
// Huttenlocher ("Distance transforms of sampled functions", 2012). Reads f[0..n), writes
// d[x - lo] for x in [lo, hi). The inputs are sums of squared half-integers (exact in float and
// double at these sizes), the envelope is evaluated at half-integers, and a rounding error in an
// intersection s only matters where two parabolas differ by less than it, i.e. tie: each output
// is the exact minimum over the line, whatever lines the caller cuts out of the grid.
struct LineScratch {
  std::vector<int> v;
  std::vector<double> z;
  std::vector<double> env;
};

void boxDistanceTransform1d(const float* f, int n, float* d, int lo, int hi, LineScratch& s);

// Blocks and clusters in z, y, x order.
inline bool zyxLess(const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
  return std::tie(a.z(), a.y(), a.x()) < std::tie(b.z(), b.y(), b.x());
}

}  // namespace rope::sim::planning_map_detail

namespace rope::sim {

/// One thread's buffers for transformCluster.
struct PlanningMap::ClusterScratch {
  std::vector<float> d1, d2, line;
  planning_map_detail::LineScratch fh;
};

/// A transformed cluster's blocks as they will be stored (convertCluster, storeCluster).
struct PlanningMap::ConvertedCluster {
  enum class Kind : unsigned char { kOwn, kAllZero, kAllCap };
  std::array<Distances, 8> blocks;  // bx + 2 (by + 2 bz)
  std::array<Kind, 8> kind{};
};

/// The voxel states of one block: bit localIndex(x, y, z) set where the voxel is blocked.
struct PlanningMap::Mask {
  std::array<std::uint64_t, planning_map_detail::kBlockCells / 64> bits{};
  [[nodiscard]] bool blocked(int local) const {
    return ((bits[local >> 6] >> (local & 63)) & 1u) != 0;
  }
  void set(int local) { bits[local >> 6] |= std::uint64_t{1} << (local & 63); }
  void clear(int local) { bits[local >> 6] &= ~(std::uint64_t{1} << (local & 63)); }
  bool operator==(const Mask& o) const { return bits == o.bits; }
};

}  // namespace rope::sim
