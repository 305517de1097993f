#include "rope/sim/map/planning_map.h"

#include "rope/sim/core/errors.h"
#include "rope/sim/core/limits.h"
#include "rope/sim/map/octree_file.h"

#include "planning_map_internal.h"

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

namespace rope::sim {

using namespace planning_map_detail;  // NOLINT(google-build-using-namespace): the map's helpers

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
                             "(limit " +
                                 std::to_string(options_.max_known_blocks) +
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

void PlanningMap::update(const octomap::OcTree& tree,
                         const std::vector<octomap::OcTreeKey>& blocks) {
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
    throw InputError(
        "", "planning_map.radius_m", std::to_string(radius_m + margin_m),
        "radius + margin must stay below the map's distance cap " + std::to_string(cap_m_));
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
  return b.x() + static_cast<std::ptrdiff_t>(table_n_.x()) *
                     (b.y() + static_cast<std::ptrdiff_t>(table_n_.y()) * b.z());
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
                     "resolution (limit " +
                         std::to_string(kMaxTableBlocks) +
                         " blocks of 16^3 "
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
        const std::size_t to = b.x() + static_cast<std::size_t>(n.x()) *
                                           (b.y() + static_cast<std::size_t>(n.y()) * b.z());
        const std::size_t from = x + static_cast<std::size_t>(table_n_.x()) *
                                         (y + static_cast<std::size_t>(table_n_.y()) * z);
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
void walkBlock(const octomap::OcTree& tree, const octomap::OcTreeNode* node,
               const Eigen::Vector3i& off, int size, MaskT& mask, BlockRead& read) {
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
    const unsigned pos =
        ((base.x() >> bit) & 1) | (((base.y() >> bit) & 1) << 1) | (((base.z() >> bit) & 1) << 2);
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
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1),
                      [&](const tbb::blocked_range<std::size_t>& rr) {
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
    first_centre[a] =
        static_cast<float>((static_cast<double>(key_min_[a] - (1 << (kTreeDepth - 1))) + 0.5) * h);
  }
  const Eigen::Vector3i inner = key_max_ - key_min_ + Eigen::Vector3i::Ones();
  dims_ = inner + Eigen::Vector3i::Constant(2 * pad_);
  grid_min_m_ = first_centre - Eigen::Vector3d::Constant((pad_ + 0.5) * h);
  grid_key0_ = key_min_ - Eigen::Vector3i::Constant(pad_);
  bounds_.min_m = first_centre - Eigen::Vector3d::Constant(0.5 * h);
  bounds_.max_m = bounds_.min_m + inner.cast<double>() * h;
}

planner::Bounds PlanningMap::bounds() const { return bounds_; }

}  // namespace rope::sim
