#include "rope/sim/map/planning_map.h"

#include "rope/sim/core/errors.h"
#include "rope/sim/core/limits.h"
#include "rope/sim/map/octree_file.h"

#include <octomap/OcTree.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <tuple>

// The cell lookups of the point queries, inlined into them: g++ 12 at -O3 kept them as calls
// from lowerBound and isFree, about a sixth of the samples of env2's planning benchmark.
#define ROPE_HOT_INLINE [[gnu::always_inline]] inline

namespace rope::sim {
namespace {

constexpr float kFar = std::numeric_limits<float>::infinity();
constexpr int kB = PlanningMap::kBlockVoxels;  // block edge, voxels
constexpr int kBlockCells = kB * kB * kB;
constexpr int kC = 2 * kB;                     // cluster edge, voxels (2 x 2 x 2 blocks)
constexpr int kTreeDepth = 16;                 // octomap's key depth
constexpr int kBlockDepth = 12;                // tree depth of a block's node (16^3 voxels)
constexpr std::size_t kMaxTableBlocks = std::size_t{1} << 25;  // 512 MiB of block table
constexpr std::size_t kBatch = 4096;                              // blocks read per batch

int localIndex(int x, int y, int z) { return x | (y << 4) | (z << 8); }

// Below this excess clearance a point counts as blocked: keeps isSegmentFree's steps finite.
double minStep(double resolution_m) { return 0.05 * resolution_m; }

// isFree's verdict on a cell, from the cell's stored distance alone (PlanningMap::storeVerdicts).
enum Verdict : std::uint8_t { kVerdictBlocked = 0, kVerdictFree = 1, kVerdictUnsure = 2 };

Verdict verdictAt(const float* block, int index) {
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

void boxDistanceTransform1d(const float* f, int n, float* d, int lo, int hi, LineScratch& s) {
  // Blocked all along the output range (inside the rock): 0, as d[x] <= f[x] = 0.
  bool zeros = true;
  for (int q = lo; q < hi && zeros; ++q) zeros = f[q] == 0.0f;
  if (zeros) {
    std::fill(d, d + (hi - lo), 0.0f);
    return;
  }
  s.v.resize(n);
  s.z.resize(n + 1);
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!std::isfinite(f[q])) continue;
    const double fq = f[q] + static_cast<double>(q) * q;
    double sq = -std::numeric_limits<double>::infinity();
    while (k >= 0) {
      const int p = s.v[k];
      sq = (fq - (f[p] + static_cast<double>(p) * p)) / (2.0 * (q - p));
      if (sq > s.z[k]) break;
      --k;
    }
    ++k;
    s.v[k] = q;
    s.z[k] = k == 0 ? -std::numeric_limits<double>::infinity() : sq;
    s.z[k + 1] = std::numeric_limits<double>::infinity();
  }
  if (k < 0) {
    for (int q = lo; q < hi; ++q) d[q - lo] = kFar;
    return;
  }
  // The envelope at the half-integers y = m - 1/2, m = lo..hi.
  s.env.resize(hi - lo + 1);
  int j = 0;
  for (int m = lo; m <= hi; ++m) {
    const double y = m - 0.5;
    while (s.z[j + 1] < y) ++j;
    const double dy = y - s.v[j];
    s.env[m - lo] = dy * dy + f[s.v[j]];
  }
  for (int q = lo; q < hi; ++q) {
    const double here = f[q];
    d[q - lo] = static_cast<float>(std::min({here, s.env[q - lo], s.env[q - lo + 1]}));
  }
}

// A cluster's transform: scratch of one thread.
// Blocks and clusters in z, y, x order.
bool zyxLess(const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
  return std::tie(a.z(), a.y(), a.x()) < std::tie(b.z(), b.y(), b.x());
}

}  // namespace

/// One thread's buffers for transformCluster.
struct PlanningMap::ClusterScratch {
  std::vector<float> d1, d2, line;
  LineScratch fh;
};

/// A transformed cluster's blocks as they will be stored (convertCluster, storeCluster).
struct PlanningMap::ConvertedCluster {
  enum class Kind : unsigned char { kOwn, kAllZero, kAllCap };
  std::array<Distances, 8> blocks;  // bx + 2 (by + 2 bz)
  std::array<Kind, 8> kind{};
};

/// The voxel states of one block: bit localIndex(x, y, z) set where the voxel is blocked.
struct PlanningMap::Mask {
  std::array<std::uint64_t, kBlockCells / 64> bits{};
  [[nodiscard]] bool blocked(int local) const { return ((bits[local >> 6] >> (local & 63)) & 1u) != 0; }
  void set(int local) { bits[local >> 6] |= std::uint64_t{1} << (local & 63); }
  void clear(int local) { bits[local >> 6] &= ~(std::uint64_t{1} << (local & 63)); }
  bool operator==(const Mask& o) const { return bits == o.bits; }
};

void PlanningMapOptions::validate(const std::string& where) const {
  if (!std::isfinite(radius_m) || radius_m < 0.0) {
    throw InputError(where, "planning_map.radius_m", std::to_string(radius_m), "must be >= 0");
  }
  if (!std::isfinite(margin_m) || margin_m < 0.0) {
    throw InputError(where, "planning_map.margin_m", std::to_string(margin_m), "must be >= 0");
  }
  if (!std::isfinite(max_distance_m) || max_distance_m < 0.0 ||
      (max_distance_m > 0.0 && max_distance_m <= radius_m + margin_m)) {
    throw InputError(where, "planning_map.max_distance_m", std::to_string(max_distance_m),
                     "must be 0 (automatic) or above radius_m + margin_m");
  }
  if (max_known_blocks == 0) {
    throw InputError(where, "planning_map.max_known_blocks", "0", "must be positive");
  }
}

double PlanningMapOptions::distanceCap_m() const {
  return max_distance_m > 0.0 ? max_distance_m : radius_m + margin_m + kAutoCapExtra_m;
}

PlanningMap::PlanningMap(const octomap::OcTree& tree, PlanningMapOptions options)
    : options_(options) {
  options_.validate();
  if (tree.getRoot() == nullptr || tree.size() == 0) {
    throw InputError("", "map", "", "the OcTree is empty");
  }
  if (tree.getTreeDepth() != static_cast<unsigned>(kTreeDepth)) {
    throw InputError("", "map", std::to_string(tree.getTreeDepth()), "the OcTree depth must be 16");
  }
  resolution_m_ = tree.getResolution();
  inflation_m_ = options_.radius_m + options_.margin_m;
  const double h = resolution_m_;
  // The cap in voxels: every box at a centre-to-box distance d <= pad - 1/2 has its voxel within
  // pad voxels of the centre along each axis (|n| - 1/2 <= d).
  pad_cells_ = static_cast<int>(std::ceil(options_.distanceCap_m() / h + 0.5));
  cap_cells2_ = (pad_cells_ - 0.5) * (pad_cells_ - 0.5);
  cap_m_ = static_cast<float>(std::sqrt(cap_cells2_) * h * (1.0 - 1e-6));
  reach_blocks_ = (pad_cells_ + kB - 1) / kB;
  inv_resolution_ = 1.0 / h;
  half_diagonal_m_ = 0.5 * std::sqrt(3.0) * h;
  free_threshold_m_ = inflation_m_ + minStep(h);
  pad_ = options_.unknown_is_blocked ? 1 : 0;

  all_blocked_ = std::make_unique<Mask>();
  all_blocked_->bits.fill(~std::uint64_t{0});
  all_free_ = std::make_unique<Mask>();
  all_zero_ = std::make_unique<Distances>();
  all_zero_->fill(0.0f);
  all_cap_ = std::make_unique<Distances>();
  all_cap_->fill(static_cast<float>(cap_m_));
  storeVerdicts(all_zero_->data());
  storeVerdicts(all_cap_->data());

  // Every block holding a leaf, in the leaf iterator's depth-first order, without neighbours'
  // repeats; a pruned leaf larger than a block names all its blocks.
  std::vector<Eigen::Vector3i> blocks;
  std::size_t named = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const int span = 1 << (kTreeDepth - it.getDepth());
    const octomap::OcTreeKey& key = it.getKey();
    Eigen::Vector3i lo, hi;
    for (int a = 0; a < 3; ++a) {
      // A node's key is its centre's: its first voxel is span / 2 below (for span > 1).
      const int first = static_cast<int>(key[a]) - (span > 1 ? span / 2 : 0);
      lo[a] = first / kB;
      hi[a] = (first + span - 1) / kB;
    }
    const Eigen::Vector3i n = hi - lo + Eigen::Vector3i::Ones();
    named += static_cast<std::size_t>(n.x()) * n.y() * n.z();
    if (named > kMaxTableBlocks) {
      throw InputError("", "map", std::to_string(named) + " blocks",
                       "too much known space for the planning map at this resolution");
    }
    for (int z = lo.z(); z <= hi.z(); ++z) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        for (int x = lo.x(); x <= hi.x(); ++x) {
          const Eigen::Vector3i b(x, y, z);
          if (!blocks.empty() && blocks.back() == b) continue;
          // A block is an OcTree subtree, so its leaves come one after another: `blocks` holds
          // each known block once.
          if (blocks.size() >= options_.max_known_blocks) {
            throw InputError("", "map",
                             "more than " + std::to_string(options_.max_known_blocks) + " blocks",
                             "too much known space for the planning map at this resolution "
                             "(limit " + std::to_string(options_.max_known_blocks) +
                                 " blocks of 16^3 voxels, PlanningMapOptions::max_known_blocks)");
          }
          blocks.push_back(b);
        }
      }
    }
  }
  refresh(tree, std::move(blocks));
  if (!has_known_) throw InputError("", "map", "", "the OcTree is empty");
}

PlanningMap::~PlanningMap() = default;

std::unique_ptr<PlanningMap> PlanningMap::load(const std::string& bt_path,
                                               PlanningMapOptions options) {
  options.validate(bt_path);
  // Header, depth, node count and end of file checked before OctoMap builds the tree.
  const std::unique_ptr<octomap::OcTree> read = readOcTreeFile(bt_path);
  const octomap::OcTree& tree = *read;
  try {
    return std::make_unique<PlanningMap>(tree, options);
  } catch (const InputError& e) {
    throw InputError(bt_path, "", "", e.what());  // e.what() names the field and value
  }
}

void PlanningMap::update(const octomap::OcTree& tree, const std::vector<octomap::OcTreeKey>& blocks) {
  if (tree.getResolution() != resolution_m_ ||
      tree.getTreeDepth() != static_cast<unsigned>(kTreeDepth)) {
    throw InputError("", "map", std::to_string(tree.getResolution()),
                     "the tree's resolution is not the planning map's");
  }
  std::vector<Eigen::Vector3i> b;
  b.reserve(blocks.size());
  for (const octomap::OcTreeKey& k : blocks) b.emplace_back(k[0] / kB, k[1] / kB, k[2] / kB);
  refresh(tree, std::move(b));
}

void PlanningMap::setInflation(double radius_m, double margin_m) {
  // The same inflation leaves every verdict as it is (they were checked when they were set).
  if (radius_m == options_.radius_m && margin_m == options_.margin_m) return;
  PlanningMapOptions o = options_;
  o.radius_m = radius_m;
  o.margin_m = margin_m;
  o.max_distance_m = cap_m_;
  if (!std::isfinite(radius_m) || !std::isfinite(margin_m) || radius_m + margin_m >= cap_m_) {
    o.validate();  // names the field
    throw InputError("", "planning_map.radius_m", std::to_string(radius_m + margin_m),
                     "radius + margin must stay below the map's distance cap " +
                         std::to_string(cap_m_));
  }
  o.validate();
  options_.radius_m = radius_m;
  options_.margin_m = margin_m;
  inflation_m_ = radius_m + margin_m;
  // isFree's verdicts depend on the inflation: every block's are recomputed (a few ms for
  // hundreds of blocks; the blocks on the free list are refilled whole when reused).
  free_threshold_m_ = inflation_m_ + minStep(resolution_m_);
  storeVerdicts(all_zero_->data());
  storeVerdicts(all_cap_->data());
  for (Distances& block : distance_pool_) storeVerdicts(block.data());
}

std::ptrdiff_t PlanningMap::slot(const Eigen::Vector3i& block) const {
  const Eigen::Vector3i b = block - table_lo_;
  if ((b.array() < 0).any() || (b.array() >= table_n_.array()).any()) return -1;
  return b.x() + static_cast<std::ptrdiff_t>(table_n_.x()) * (b.y() + static_cast<std::ptrdiff_t>(table_n_.y()) * b.z());
}

void PlanningMap::reserveBlocks(const Eigen::Vector3i& lo_in, const Eigen::Vector3i& hi_in) {
  // The ring: clusters around a changed block reach reach_blocks_ blocks, rounded to clusters.
  const int ring = reach_blocks_ + 2;
  const int max_block = (1 << kTreeDepth) / kB - 1;
  Eigen::Vector3i lo = (lo_in.array() - ring).max(0).matrix();
  Eigen::Vector3i hi = (hi_in.array() + ring).min(max_block).matrix();
  if (table_n_.minCoeff() > 0) {
    const Eigen::Vector3i old_hi = table_lo_ + table_n_ - Eigen::Vector3i::Ones();
    if ((lo.array() >= table_lo_.array()).all() && (hi.array() <= old_hi.array()).all()) return;
    // Grow with slack, so that a map growing a block at a time is not copied at every update.
    for (int a = 0; a < 3; ++a) {
      if (lo[a] < table_lo_[a]) lo[a] = std::max(0, lo[a] - table_n_[a] / 4);
      if (hi[a] > old_hi[a]) hi[a] = std::min(max_block, hi[a] + table_n_[a] / 4);
    }
    lo = lo.cwiseMin(table_lo_);
    hi = hi.cwiseMax(old_hi);
  }
  const Eigen::Vector3i n = hi - lo + Eigen::Vector3i::Ones();
  const double entries = static_cast<double>(n.x()) * n.y() * n.z();
  if (entries > static_cast<double>(kMaxTableBlocks)) {
    throw InputError("", "map", numberText(entries) + " blocks",
                     "bounding box too large for the planning map's block table at this "
                     "resolution (limit " + std::to_string(kMaxTableBlocks) + " blocks of 16^3 "
                     "voxels)");
  }
  Mask* mask_default = options_.unknown_is_blocked ? all_blocked_.get() : all_free_.get();
  float* dist_default = options_.unknown_is_blocked ? all_zero_->data() : all_cap_->data();
  std::vector<Mask*> masks(static_cast<std::size_t>(entries), mask_default);
  std::vector<float*> distances(static_cast<std::size_t>(entries), dist_default);
  for (int z = 0; z < table_n_.z(); ++z) {
    for (int y = 0; y < table_n_.y(); ++y) {
      for (int x = 0; x < table_n_.x(); ++x) {
        const Eigen::Vector3i b = table_lo_ + Eigen::Vector3i(x, y, z) - lo;
        const std::size_t to = b.x() + static_cast<std::size_t>(n.x()) * (b.y() + static_cast<std::size_t>(n.y()) * b.z());
        const std::size_t from = x + static_cast<std::size_t>(table_n_.x()) * (y + static_cast<std::size_t>(table_n_.y()) * z);
        masks[to] = masks_[from];
        distances[to] = distances_[from];
      }
    }
  }
  masks_ = std::move(masks);
  distances_ = std::move(distances);
  table_lo_ = lo;
  table_n_ = n;
}

namespace {

// The state of one block read from the tree.
struct BlockRead {
  bool known = false;
  Eigen::Vector3i lo{kB, kB, kB}, hi{-1, -1, -1};  // known voxels, block-local
};

// Sets the voxels of the box [off, off + size)^3 of a block to a leaf's state.
template <typename MaskT>
void fillBox(MaskT& mask, BlockRead& read, const Eigen::Vector3i& off, int size, bool blocked) {
  for (int z = off.z(); z < off.z() + size; ++z) {
    for (int y = off.y(); y < off.y() + size; ++y) {
      for (int x = off.x(); x < off.x() + size; ++x) {
        const int l = localIndex(x, y, z);
        if (blocked) {
          mask.set(l);
        } else {
          mask.clear(l);
        }
      }
    }
  }
  read.known = true;
  read.lo = read.lo.cwiseMin(off);
  read.hi = read.hi.cwiseMax(off + Eigen::Vector3i::Constant(size - 1));
}

template <typename MaskT>
void walkBlock(const octomap::OcTree& tree, const octomap::OcTreeNode* node, const Eigen::Vector3i& off,
               int size, MaskT& mask, BlockRead& read) {
  if (!tree.nodeHasChildren(node)) {
    fillBox(mask, read, off, size, tree.isNodeOccupied(node));
    return;
  }
  const int half = size / 2;
  for (unsigned i = 0; i < 8; ++i) {
    if (!tree.nodeChildExists(node, i)) continue;  // unknown: the default state stays
    const Eigen::Vector3i child = off + half * Eigen::Vector3i(i & 1, (i >> 1) & 1, (i >> 2) & 1);
    walkBlock(tree, tree.getNodeChild(node, i), child, half, mask, read);
  }
}

// Reads the block whose first voxel has key `base` into `mask` (which holds the default state).
template <typename MaskT>
BlockRead readBlock(const octomap::OcTree& tree, const Eigen::Vector3i& base, MaskT& mask) {
  BlockRead read;
  const octomap::OcTreeNode* node = tree.getRoot();
  if (node == nullptr) return read;
  for (int d = 0; d < kBlockDepth; ++d) {
    if (!tree.nodeHasChildren(node)) {  // a pruned leaf holding the whole block
      fillBox(mask, read, Eigen::Vector3i::Zero(), kB, tree.isNodeOccupied(node));
      return read;
    }
    const int bit = kTreeDepth - 1 - d;
    const unsigned pos = ((base.x() >> bit) & 1) | (((base.y() >> bit) & 1) << 1) |
                         (((base.z() >> bit) & 1) << 2);
    if (!tree.nodeChildExists(node, pos)) return read;  // unknown
    node = tree.getNodeChild(node, pos);
  }
  walkBlock(tree, node, Eigen::Vector3i::Zero(), kB, mask, read);
  return read;
}

}  // namespace

void PlanningMap::refresh(const octomap::OcTree& tree, std::vector<Eigen::Vector3i> blocks) {
  std::sort(blocks.begin(), blocks.end(), zyxLess);
  blocks.erase(std::unique(blocks.begin(), blocks.end()), blocks.end());
  stats_.blocks_read = blocks.size();
  stats_.blocks_changed = 0;
  stats_.clusters_computed = 0;
  if (blocks.empty()) return;
  Eigen::Vector3i lo = blocks.front(), hi = blocks.front();
  for (const Eigen::Vector3i& b : blocks) {
    lo = lo.cwiseMin(b);
    hi = hi.cwiseMax(b);
  }
  reserveBlocks(lo, hi);
  const std::vector<Eigen::Vector3i> changed = readBlocks(tree, blocks);
  updateBounds();
  if (changed.empty()) {
    updateStats();
    return;
  }
  const std::vector<Eigen::Vector3i> clusters = clustersInReach(changed);
  stats_.clusters_computed = clusters.size();

  // Transform the clusters in batches (in parallel), then store their blocks.
  const std::size_t cluster_cells = static_cast<std::size_t>(kC) * kC * kC;
  constexpr std::size_t kClusterBatch = 16;
  std::vector<float> out(kClusterBatch * cluster_cells);
  std::vector<ConvertedCluster> converted(std::min(kClusterBatch, clusters.size()));
  tbb::enumerable_thread_specific<ClusterScratch> scratch;
  for (std::size_t first = 0; first < clusters.size(); first += kClusterBatch) {
    const std::size_t count = std::min(kClusterBatch, clusters.size() - first);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1), [&](const tbb::blocked_range<std::size_t>& rr) {
      ClusterScratch& s = scratch.local();
      for (std::size_t c = rr.begin(); c != rr.end(); ++c) {
        float* result = out.data() + c * cluster_cells;
        const bool skipped = !transformCluster(clusters[first + c], s, result);
        convertCluster(result, skipped, converted[c]);
      }
    });
    for (std::size_t c = 0; c < count; ++c) storeCluster(clusters[first + c], converted[c]);
  }
  updateStats();
}

std::vector<Eigen::Vector3i> PlanningMap::readBlocks(const octomap::OcTree& tree,
                                                     const std::vector<Eigen::Vector3i>& blocks) {
  // Read in batches (in parallel), keep those whose state changed.
  const Mask* mask_default = options_.unknown_is_blocked ? all_blocked_.get() : all_free_.get();
  std::vector<Eigen::Vector3i> changed;
  std::vector<Mask> read_masks;
  std::vector<BlockRead> reads;
  for (std::size_t first = 0; first < blocks.size(); first += kBatch) {
    const std::size_t count = std::min(kBatch, blocks.size() - first);
    read_masks.assign(count, *mask_default);
    reads.assign(count, BlockRead{});
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 16),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i) {
                          reads[i] = readBlock(tree, blocks[first + i] * kB, read_masks[i]);
                        }
                      });
    for (std::size_t i = 0; i < count; ++i) {
      const Eigen::Vector3i& b = blocks[first + i];
      const BlockRead& r = reads[i];
      if (r.known) {
        const Eigen::Vector3i klo = b * kB + r.lo, khi = b * kB + r.hi;
        if (!has_known_) {
          key_min_ = klo;
          key_max_ = khi;
          has_known_ = true;
        } else {
          key_min_ = key_min_.cwiseMin(klo);
          key_max_ = key_max_.cwiseMax(khi);
        }
      }
      const std::ptrdiff_t s = slot(b);
      const Mask& now = read_masks[i];
      Mask* current = masks_[s];
      if (*current == now) continue;
      ++stats_.blocks_changed;
      changed.push_back(b);
      const bool owned = current != all_blocked_.get() && current != all_free_.get();
      if (now == *all_blocked_ || now == *all_free_) {
        if (owned) free_masks_.push_back(current);
        masks_[s] = now == *all_blocked_ ? all_blocked_.get() : all_free_.get();
      } else if (owned) {
        *current = now;
      } else if (!free_masks_.empty()) {
        masks_[s] = free_masks_.back();
        free_masks_.pop_back();
        *masks_[s] = now;
      } else {
        masks_[s] = &mask_pool_.emplace_back(now);
      }
    }
  }
  return changed;
}

std::vector<Eigen::Vector3i> PlanningMap::clustersInReach(
    const std::vector<Eigen::Vector3i>& changed) const {
  std::vector<Eigen::Vector3i> clusters;
  const int r = reach_blocks_;
  for (const Eigen::Vector3i& b : changed) {
    const Eigen::Vector3i clo = ((b.array() - r).max(0) / 2).matrix();
    const Eigen::Vector3i chi = ((b.array() + r) / 2).matrix();
    for (int z = clo.z(); z <= chi.z(); ++z) {
      for (int y = clo.y(); y <= chi.y(); ++y) {
        for (int x = clo.x(); x <= chi.x(); ++x) clusters.emplace_back(x, y, z);
      }
    }
  }
  std::sort(clusters.begin(), clusters.end(), zyxLess);
  clusters.erase(std::unique(clusters.begin(), clusters.end()), clusters.end());
  return clusters;
}

bool PlanningMap::transformCluster(const Eigen::Vector3i& cluster, ClusterScratch& s,
                                   float* result) const {
  const Mask* mask_default = options_.unknown_is_blocked ? all_blocked_.get() : all_free_.get();
  const int P = pad_cells_, L = kC + 2 * P;
  const Eigen::Vector3i k0 = cluster * kC;  // key of the core's first voxel
  // With unknown blocked, a cluster without a free voxel is 0 throughout.
  bool skip = true;
  for (int i = 0; i < 8 && skip; ++i) {
    const std::ptrdiff_t sl = slot(cluster * 2 + Eigen::Vector3i(i & 1, (i >> 1) & 1, i >> 2));
    if (!options_.unknown_is_blocked || (sl >= 0 && masks_[sl] != all_blocked_.get())) skip = false;
  }
  if (skip) return false;
  // Pass 1, along x: the distance to the nearest blocked voxel box on the line, for the
  // core's x, on every padded (y, z) line. Layout d1[y + L (x + kC z)].
  s.d1.resize(static_cast<std::size_t>(L) * kC * L);
  // Values above the cap may as well be infinite: a line's output is at least its input, and
  // every output above the cap is stored as the cap.
  const auto capped = [&](double d2) { return d2 <= cap_cells2_ ? static_cast<float>(d2) : kFar; };
  for (int z = 0; z < L; ++z) {
    for (int y = 0; y < L; ++y) {
      const Eigen::Vector3i kl(k0.x() - P, k0.y() - P + y, k0.z() - P + z);
      // Bit x of the row: the padded line's voxel x is blocked; 16 voxels per block at once.
      std::array<std::uint64_t, 4> row{};
      bool any = false;
      const int base = localIndex(0, kl.y() % kB, kl.z() % kB);  // a multiple of 16
      for (int x = 0; x < L;) {
        const int kx = kl.x() + x;
        const int run = std::min(L - x, kB - kx % kB);
        const std::ptrdiff_t sl = slot(Eigen::Vector3i(kx / kB, kl.y() / kB, kl.z() / kB));
        const Mask* m = sl >= 0 ? masks_[sl] : mask_default;
        std::uint64_t bits = (m->bits[base >> 6] >> (base & 63)) & 0xFFFFu;
        bits = (bits >> (kx % kB)) & ((std::uint64_t{1} << run) - 1);
        if (bits != 0) {
          any = true;
          row[x >> 6] |= bits << (x & 63);
          if ((x & 63) + run > 64) row[(x >> 6) + 1] |= bits >> (64 - (x & 63));
        }
        x += run;
      }
      float* col = s.d1.data() + y;
      if (!any) {
        for (int x = 0; x < kC; ++x) col[static_cast<std::size_t>(L) * (x + kC * z)] = kFar;
        continue;
      }
      const auto blocked = [&](int x) { return ((row[x >> 6] >> (x & 63)) & 1u) != 0; };
      // Nearest blocked voxel at or before / at or after each x.
      int last = -1;
      for (int x = 0; x < P + kC; ++x) {
        if (blocked(x)) last = x;
        if (x >= P) {
          float v = kFar;
          if (last >= 0) v = last == x ? 0.0f : capped((x - last - 0.5) * (x - last - 0.5));
          col[static_cast<std::size_t>(L) * (x - P + kC * z)] = v;
        }
      }
      int next = -1;
      for (int x = L - 1; x >= P; --x) {
        if (blocked(x)) next = x;
        if (x < P + kC && next >= 0) {
          const float v = next == x ? 0.0f : capped((next - x - 0.5) * (next - x - 0.5));
          float& d = col[static_cast<std::size_t>(L) * (x - P + kC * z)];
          d = std::min(d, v);
        }
      }
    }
  }
  // Pass 2, along y, for the core's x and every padded z. Layout d2[z + L (x + kC y)].
  s.d2.resize(static_cast<std::size_t>(L) * kC * kC);
  s.line.resize(kC);
  for (int z = 0; z < L; ++z) {
    for (int x = 0; x < kC; ++x) {
      boxDistanceTransform1d(s.d1.data() + static_cast<std::size_t>(L) * (x + kC * z), L,
                             s.line.data(), P, P + kC, s.fh);
      for (int y = 0; y < kC; ++y) {
        s.d2[z + static_cast<std::size_t>(L) * (x + kC * y)] = s.line[y] <= cap_cells2_ ? s.line[y] : kFar;
      }
    }
  }
  // Pass 3, along z, for the core. Layout result[x + kC (y + kC z)], squared voxels.
  for (int y = 0; y < kC; ++y) {
    for (int x = 0; x < kC; ++x) {
      boxDistanceTransform1d(s.d2.data() + static_cast<std::size_t>(L) * (x + kC * y), L,
                             s.line.data(), P, P + kC, s.fh);
      for (int z = 0; z < kC; ++z) result[x + kC * (y + kC * z)] = s.line[z];
    }
  }
  return true;
}

// Store: metres rounded down (every stored value stays a lower bound despite float rounding),
// the cap beyond it; uniform blocks share one array.
void PlanningMap::convertCluster(const float* result, bool skipped, ConvertedCluster& out) const {
  const double h = resolution_m_;
  for (int bz = 0; bz < 2; ++bz) {
    for (int by = 0; by < 2; ++by) {
      for (int bx = 0; bx < 2; ++bx) {
        const int i = bx + 2 * (by + 2 * bz);
        Distances& block = out.blocks[i];
        bool all_zero = true, all_cap = true;
        for (int z = 0; z < kB && !skipped; ++z) {
          for (int y = 0; y < kB; ++y) {
            for (int x = 0; x < kB; ++x) {
              const float d2 = result[(bx * kB + x) + kC * ((by * kB + y) + kC * (bz * kB + z))];
              const float v = d2 <= cap_cells2_
                                  ? static_cast<float>(std::sqrt(static_cast<double>(d2)) * h * (1.0 - 1e-6))
                                  : static_cast<float>(cap_m_);
              block[localIndex(x, y, z)] = v;
              all_zero = all_zero && v == 0.0f;
              all_cap = all_cap && v == static_cast<float>(cap_m_);
            }
          }
        }
        using Kind = ConvertedCluster::Kind;
        out.kind[i] = all_zero ? Kind::kAllZero : all_cap ? Kind::kAllCap : Kind::kOwn;
        if (out.kind[i] == Kind::kOwn) storeVerdicts(block.data());
      }
    }
  }
}

void PlanningMap::storeCluster(const Eigen::Vector3i& cluster, const ConvertedCluster& in) {
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3i b = cluster * 2 + Eigen::Vector3i(i & 1, (i >> 1) & 1, i >> 2);
    const std::ptrdiff_t s = slot(b);
    if (s < 0) continue;  // beyond the table: nothing known within reach
    float* current = distances_[s];
    const bool owned = current != all_zero_->data() && current != all_cap_->data();
    if (in.kind[i] != ConvertedCluster::Kind::kOwn) {
      if (owned) free_distances_.push_back(current);
      distances_[s] = in.kind[i] == ConvertedCluster::Kind::kAllZero ? all_zero_->data()
                                                                      : all_cap_->data();
      continue;
    }
    float* dst = nullptr;
    if (owned) {
      dst = current;
    } else if (!free_distances_.empty()) {
      dst = free_distances_.back();
      free_distances_.pop_back();
    } else {
      dst = distance_pool_.emplace_back().data();
    }
    std::copy(in.blocks[i].begin(), in.blocks[i].end(), dst);
    distances_[s] = dst;
  }
}

// lowerBound(p, t, t) > t for t = free_threshold_m_, decided from e, the distance stored at p's
// cell, where lowerBound's first three tests decide it (the same arithmetic): blocked when
// e <= 0 or e + 2 half-diagonals <= t, free when e - half-diagonal > t; unsure otherwise.
void PlanningMap::storeVerdicts(float* block) const {
  auto* tail = reinterpret_cast<std::uint8_t*>(block + kBlockCells);
  std::fill(tail, tail + kBlockCells / 4, std::uint8_t{0});
  const double t = free_threshold_m_;
  for (int i = 0; i < kBlockCells; ++i) {
    const double e = block[i];
    Verdict v = kVerdictUnsure;
    if (e <= 0.0 || e + 2.0 * half_diagonal_m_ <= t) {
      v = kVerdictBlocked;
    } else if (e - half_diagonal_m_ > t) {
      v = kVerdictFree;
    }
    tail[i >> 2] = static_cast<std::uint8_t>(tail[i >> 2] | (v << (2 * (i & 3))));
  }
}

void PlanningMap::updateStats() {
  stats_.known_blocks = mask_pool_.size() - free_masks_.size();
  stats_.distance_blocks = distance_pool_.size() - free_distances_.size();
  stats_.bytes = mask_pool_.size() * sizeof(Mask) + distance_pool_.size() * sizeof(Distances) +
                 masks_.capacity() * sizeof(Mask*) + distances_.capacity() * sizeof(float*);
}

void PlanningMap::updateBounds() {
  if (!has_known_) return;
  const double h = resolution_m_;
  // octomap's keyToCoord: the centre of the key's voxel, as a float, as the tree reports it.
  Eigen::Vector3d first_centre;
  for (int a = 0; a < 3; ++a) {
    first_centre[a] = static_cast<float>((static_cast<double>(key_min_[a] - (1 << (kTreeDepth - 1))) + 0.5) * h);
  }
  const Eigen::Vector3i inner = key_max_ - key_min_ + Eigen::Vector3i::Ones();
  dims_ = inner + Eigen::Vector3i::Constant(2 * pad_);
  grid_min_m_ = first_centre - Eigen::Vector3d::Constant((pad_ + 0.5) * h);
  grid_key0_ = key_min_ - Eigen::Vector3i::Constant(pad_);
  bounds_.min_m = first_centre - Eigen::Vector3d::Constant(0.5 * h);
  bounds_.max_m = bounds_.min_m + inner.cast<double>() * h;
}

planner::Bounds PlanningMap::bounds() const { return bounds_; }

ROPE_HOT_INLINE const float* PlanningMap::blockAtKey(const Eigen::Vector3i& key) const {
  // Keys are >= 0: key >> 4 is key / kB.
  const int bx = (key.x() >> 4) - table_lo_.x(), by = (key.y() >> 4) - table_lo_.y();
  const int bz = (key.z() >> 4) - table_lo_.z();
  return distances_[bx + static_cast<std::size_t>(table_n_.x()) *
                             (by + static_cast<std::size_t>(table_n_.y()) * bz)];
}

ROPE_HOT_INLINE int PlanningMap::indexInBlock(const Eigen::Vector3i& key) {
  return localIndex(key.x() & (kB - 1), key.y() & (kB - 1), key.z() & (kB - 1));
}

ROPE_HOT_INLINE float PlanningMap::distanceAtKey(const Eigen::Vector3i& key) const {
  return blockAtKey(key)[indexInBlock(key)];
}

float PlanningMap::cellDistance_m(const octomap::OcTreeKey& key) const {
  const Eigen::Vector3i k(key[0], key[1], key[2]);
  const std::ptrdiff_t s = slot(k / kB);
  if (s < 0) return options_.unknown_is_blocked ? 0.0f : static_cast<float>(cap_m_);
  return distances_[s][localIndex(k.x() % kB, k.y() % kB, k.z() % kB)];
}

ROPE_HOT_INLINE Eigen::Vector3i PlanningMap::cellKey(const planner::Vec3& g,
                                                     Eigen::Vector3i* cell) const {
  Eigen::Vector3i c;
  for (int a = 0; a < 3; ++a) {
    c[a] = std::clamp(static_cast<int>(g[a]), pad_, dims_[a] - 1 - pad_);  // g >= 0: floor
  }
  if (cell != nullptr) *cell = c;
  return grid_key0_ + c;
}

bool PlanningMap::cellBlocked(const planner::Vec3& p) const {
  // A blocked cell's centre lies in its own box: its stored distance is 0 exactly.
  return distanceAtKey(cellKey((p - grid_min_m_) * inv_resolution_, nullptr)) <= 0.0f;
}

double PlanningMap::clearance_m(const planner::Vec3& p) const {
  return obstacleDistance_m(p) - inflation_m_;
}

double PlanningMap::clearanceAtLeast_m(const planner::Vec3& p, double enough_m) const {
  if (!p.allFinite() || !bounds_.contains(p)) return -inflation_m_;  // clearance_m's value there
  // lowerBound with floor 0 returns obstacleDistance_m or a smaller bound above its enough_m.
  return lowerBound(p, enough_m + inflation_m_, 0.0) - inflation_m_;
}

// D(p) denotes the distance from p to the union of blocked voxel boxes, and E the stored D at the
// cell centres (rounded down, and capped: E <= D at every centre, and E is 1-Lipschitz over the
// centres as the minimum of a 1-Lipschitz function and a constant). Two lower bounds, of which the
// larger is returned:
// - the cone: D is 1-Lipschitz, so D(p) >= D(c) - |p - c| >= E(c) - |p - c| for the centre c of
//   p's cell;
// - the interpolation: on the cube of the 8 centres around p, D >= r > 0 with
//   r = min(E) - half-diagonal (every point of the cube is within a half-diagonal of a corner).
//   There D is a minimum of distances to points at least r away, each of Hessian <= 1/r, so
//   D - |x|^2 / (2r) is concave and the trilinear interpolation of its corner values lies below
//   it (Jensen; trilinear weights reproduce linear functions, and are >= 0, so interpolating
//   E <= D gives less). As the interpolation of |x|^2 exceeds |x|^2 by h^2 sum_a t_a (1 - t_a),
//   D(p) >= trilinear(E)(p) - h^2 / (2r) sum_a t_a (1 - t_a).
//   This bound is continuous inside a cube and has no dip at the cell borders, where the cone
//   loses up to a half-diagonal: taut paths see a smooth wall instead of one scallop per voxel.
// Both read only centres within sqrt(3) h of c; when one of them is capped, E(c) >= cap - sqrt(3) h
// (Lipschitz), so the cone alone gives at least cap - 3 sqrt(3) h / 2: below that, both bounds are
// those of the uncapped transform.
double PlanningMap::lowerBound(const planner::Vec3& p, double enough_m, double floor_m) const {
  const Eigen::Vector3d g = (p - grid_min_m_) * inv_resolution_;  // >= 0 inside bounds_
  Eigen::Vector3i c;
  const double e = distanceAtKey(cellKey(g, &c));  // 0 exactly in blocked cells, >= h / 2 in the others
  if (e <= 0.0) return 0.0;
  // Both bounds are at most e + sqrt(3) h: the cone at most e, the interpolation at most its
  // largest corner, a centre within sqrt(3) h of this one (E is 1-Lipschitz).
  if (e + 2.0 * half_diagonal_m_ <= floor_m) return 0.0;
  if (e - half_diagonal_m_ > enough_m) return e - half_diagonal_m_;  // the cone's worst case
  double best = e - (g - c.cast<double>() - Eigen::Vector3d::Constant(0.5)).norm() * resolution_m_;
  if (best > enough_m) return best;
  Eigen::Vector3i l;
  Eigen::Vector3d t;
  for (int a = 0; a < 3; ++a) {
    const double u = g[a] - 0.5;  // >= -0.5
    l[a] = static_cast<int>(u + 1.0) - 1;  // floor
    t[a] = u - l[a];
    if (l[a] < 0 || l[a] + 1 >= dims_[a]) return std::max(0.0, best);
  }
  const Eigen::Vector3i k = grid_key0_ + l;
  double v000, v100, v010, v110, v001, v101, v011, v111;
  constexpr int kLast = kB - 1;  // a block's last cell along an axis
  if ((k.x() & kLast) != kLast && (k.y() & kLast) != kLast && (k.z() & kLast) != kLast) {
    // The 8 centres lie in one block.
    const float* v = blockAtKey(k) + indexInBlock(k);
    constexpr int sy = kB, sz = kB * kB;
    v000 = v[0], v100 = v[1], v010 = v[sy], v110 = v[sy + 1];
    v001 = v[sz], v101 = v[sz + 1], v011 = v[sz + sy], v111 = v[sz + sy + 1];
  } else {
    const auto at = [&](int dx, int dy, int dz) {
      return static_cast<double>(distanceAtKey(k + Eigen::Vector3i(dx, dy, dz)));
    };
    v000 = at(0, 0, 0), v100 = at(1, 0, 0), v010 = at(0, 1, 0), v110 = at(1, 1, 0);
    v001 = at(0, 0, 1), v101 = at(1, 0, 1), v011 = at(0, 1, 1), v111 = at(1, 1, 1);
  }
  const double r = std::min({v000, v100, v010, v110, v001, v101, v011, v111}) - half_diagonal_m_;
  if (r > 0.0) {
    const double x00 = v000 + t.x() * (v100 - v000), x10 = v010 + t.x() * (v110 - v010);
    const double x01 = v001 + t.x() * (v101 - v001), x11 = v011 + t.x() * (v111 - v011);
    const double y0 = x00 + t.y() * (x10 - x00), y1 = x01 + t.y() * (x11 - x01);
    const double interp = y0 + t.z() * (y1 - y0);
    const double spread = t.x() * (1 - t.x()) + t.y() * (1 - t.y()) + t.z() * (1 - t.z());
    best = std::max(best, interp - resolution_m_ * resolution_m_ / (2.0 * r) * spread);
  }
  return std::max(0.0, best);
}

double PlanningMap::obstacleDistance_m(const planner::Vec3& p) const {
  if (!p.allFinite() || !bounds_.contains(p)) return 0.0;
  return lowerBound(p, std::numeric_limits<double>::infinity(), 0.0);
}

bool PlanningMap::isFree(const planner::Vec3& p) const {
  if (!p.allFinite() || !bounds_.contains(p)) return false;
  // The cell's verdict settles most points without reading its distance (storeVerdicts).
  const Eigen::Vector3i key = cellKey((p - grid_min_m_) * inv_resolution_, nullptr);
  const Verdict v = verdictAt(blockAtKey(key), indexInBlock(key));
  if (v != kVerdictUnsure) return v == kVerdictFree;
  return lowerBound(p, free_threshold_m_, free_threshold_m_) > free_threshold_m_;
}

// D(c) at the cell centre c is at most e / (1 - 1e-6), as storeCluster rounded it down (and to
// a float), and D is 1-Lipschitz: D(p) <= D(c) + |p - c|. Every point y closer to p than
// inflation - D(p) has D(y) < inflation, so isFree(y) is false (lowerBound <= D) and no segment
// through y is free (isSegmentFree's steps certify D > inflation along what they pass).
double PlanningMap::blockedRadius_m(const planner::Vec3& p) const {
  if (!p.allFinite() || !bounds_.contains(p)) return 0.0;
  const Eigen::Vector3d g = (p - grid_min_m_) * inv_resolution_;
  Eigen::Vector3i c;
  const double e = distanceAtKey(cellKey(g, &c));
  if (e >= static_cast<float>(cap_m_)) return 0.0;  // at the cap: no upper bound
  const double offset_m =
      (g - c.cast<double>() - Eigen::Vector3d::Constant(0.5)).norm() * resolution_m_;
  const double upper_m = e * (1.0 + 1e-5) + 1e-9 + offset_m;
  return std::max(0.0, inflation_m_ - upper_m);
}

planner::CollisionChecker::BlockedBall PlanningMap::blockedBall(const planner::Vec3& p) const {
  if (!p.allFinite() || !bounds_.contains(p)) return {p, 0.0};
  Eigen::Vector3i c;
  const double e = distanceAtKey(cellKey((p - grid_min_m_) * inv_resolution_, &c));
  if (e >= static_cast<float>(cap_m_)) return {p, 0.0};
  // blockedRadius_m at the centre, where the offset is 0 (the same bound: D(c) <= e (1 + 1e-5)).
  const planner::Vec3 centre =
      grid_min_m_ + (c.cast<double>() + Eigen::Vector3d::Constant(0.5)) * resolution_m_;
  const double radius = inflation_m_ - (e * (1.0 + 1e-5) + 1e-9);
  if (!(radius > 0.0)) return {p, 0.0};
  return {centre, radius};
}

bool PlanningMap::isSegmentFree(const planner::Vec3& a, const planner::Vec3& b) const {
  return walkSegment(a, b, nullptr);
}

planner::CollisionChecker::SegmentVerdict PlanningMap::checkSegment(const planner::Vec3& a,
                                                                     const planner::Vec3& b) const {
  SegmentVerdict v;
  double stop = 0.0;
  v.free = walkSegment(a, b, &stop);
  if (v.free || !std::isfinite(stop)) return v;
  const double length = (b - a).norm();
  const planner::Vec3 u = length > 0.0 ? planner::Vec3((b - a) / length) : planner::Vec3::Zero();
  // The walk stopped where the segment meets the inflated obstacles; a few voxels on it is
  // usually deeper inside, with a blocked radius that proves neighbouring segments blocked.
  v.located = true;
  v.blocked_at = a + stop * u;
  double deepest = blockedRadius_m(v.blocked_at);
  for (int k = 1; k <= 5; ++k) {
    const double t = stop + k * resolution_m_;
    if (t > length) break;
    const planner::Vec3 q = a + t * u;
    const double r = blockedRadius_m(q);
    if (r > deepest) {
      deepest = r;
      v.blocked_at = q;
    }
  }
  return v;
}

// The walk of isSegmentFree; when it refuses the segment for a point of it, *stop_t (if given)
// is that point's distance from a (NaN when an end is out of bounds or not finite).
bool PlanningMap::walkSegment(const planner::Vec3& a, const planner::Vec3& b,
                              double* stop_t) const {
  if (stop_t != nullptr) *stop_t = std::numeric_limits<double>::quiet_NaN();
  if (!a.allFinite() || !b.allFinite() || !bounds_.contains(a) || !bounds_.contains(b)) return false;
  const double length = (b - a).norm();
  const planner::Vec3 u = length > 0.0 ? planner::Vec3((b - a) / length) : planner::Vec3::Zero();
  const double eps = minStep(resolution_m_);
  // Far from obstacles a cone bound is a good enough step; near them the full bound.
  const double enough = inflation_m_ + resolution_m_;
  double t = 0.0;
  while (true) {
    // Inside bounds_ (a box) like both ends.
    const double excess = lowerBound(a + t * u, enough, inflation_m_ + eps) - inflation_m_;
    if (excess <= eps) {
      if (stop_t != nullptr) *stop_t = t;
      return false;
    }
    if (t >= length) return true;
    // Every point within `excess` of a + t u keeps a clearance above the inflation.
    t = std::min(length, t + excess);
  }
}

}  // namespace rope::sim
