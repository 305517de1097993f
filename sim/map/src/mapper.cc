#include "rope/sim/map/mapper.h"

#include "rope/sim/core/atomic_file.h"
#include "rope/sim/core/errors.h"

#include "map_blocks.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <memory>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

namespace rope::sim {
namespace {

using namespace mapping;  // NOLINT(google-build-using-namespace): the mapper's own helpers

// Clips the segment [a, b] to the box [lo, hi] (slab test); false when nothing is left.
bool clipToBox(Eigen::Vector3f& a, Eigen::Vector3f& b, const Eigen::Vector3f& lo,
               const Eigen::Vector3f& hi) {
  float t0 = 0.0f, t1 = 1.0f;
  const Eigen::Vector3f d = b - a;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0f) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
      continue;
    }
    float ta = (lo[k] - a[k]) / d[k];
    float tb = (hi[k] - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  const Eigen::Vector3f start = a;
  if (t0 > 0.0f) a = start + t0 * d;
  if (t1 < 1.0f) b = start + t1 * d;
  return true;
}

}  // namespace

// The cells wholly at the free clamp, as one byte per cell over the box of cells recorded so far,
// grown as needed. A cell the grid cannot hold (beyond kMaxCells in all) is not recorded: its rays
// are traced as usual, so the cap costs speed, never correctness.
class Mapper::SaturatedCells {
 public:
  static constexpr std::size_t kMaxCells = std::size_t{1} << 26;

  [[nodiscard]] bool empty() const { return count_ == 0; }
  [[nodiscard]] bool test(int x, int y, int z) const {
    const int ix = x - lo_[0], iy = y - lo_[1], iz = z - lo_[2];
    if (ix < 0 || iy < 0 || iz < 0 || ix >= dims_[0] || iy >= dims_[1] || iz >= dims_[2])
      return false;
    return flags_[index(ix, iy, iz)] != 0;
  }
  void set(int x, int y, int z, bool saturated) {
    if (!saturated) {
      if (!test(x, y, z)) return;
      flags_[index(x - lo_[0], y - lo_[1], z - lo_[2])] = 0;
      --count_;
      return;
    }
    if (test(x, y, z)) return;
    if (!inside(x, y, z) && !grow(x, y, z)) return;
    flags_[index(x - lo_[0], y - lo_[1], z - lo_[2])] = 1;
    ++count_;
  }

 private:
  [[nodiscard]] bool inside(int x, int y, int z) const {
    return x >= lo_[0] && y >= lo_[1] && z >= lo_[2] && x < lo_[0] + dims_[0] &&
           y < lo_[1] + dims_[1] && z < lo_[2] + dims_[2];
  }
  [[nodiscard]] std::size_t index(int ix, int iy, int iz) const {
    return (static_cast<std::size_t>(iz) * static_cast<std::size_t>(dims_[1]) +
            static_cast<std::size_t>(iy)) *
               static_cast<std::size_t>(dims_[0]) +
           static_cast<std::size_t>(ix);
  }
  // Widens the box to hold (x, y, z), with a margin of 16 cells on the side it grows.
  bool grow(int x, int y, int z) {
    const std::array<int, 3> p{x, y, z};
    std::array<int, 3> lo = lo_, hi{};
    for (int k = 0; k < 3; ++k) hi[k] = lo_[k] + dims_[k];
    for (int k = 0; k < 3; ++k) {
      if (flags_.empty()) {
        lo[k] = p[k] - 16;
        hi[k] = p[k] + 17;
      } else if (p[k] < lo[k]) {
        lo[k] = p[k] - 16;
      } else if (p[k] >= hi[k]) {
        hi[k] = p[k] + 17;
      }
    }
    std::array<int, 3> dims{};
    std::size_t total = 1;
    for (int k = 0; k < 3; ++k) {
      dims[k] = hi[k] - lo[k];
      total *= static_cast<std::size_t>(dims[k]);
    }
    if (total > kMaxCells) return false;
    std::vector<std::uint8_t> flags(total, 0);
    for (int iz = 0; iz < dims_[2]; ++iz) {
      for (int iy = 0; iy < dims_[1]; ++iy) {
        for (int ix = 0; ix < dims_[0]; ++ix) {
          const std::size_t to = (static_cast<std::size_t>(iz + lo_[2] - lo[2]) * dims[1] +
                                  static_cast<std::size_t>(iy + lo_[1] - lo[1])) *
                                     dims[0] +
                                 static_cast<std::size_t>(ix + lo_[0] - lo[0]);
          flags[to] = flags_[index(ix, iy, iz)];
        }
      }
    }
    flags_ = std::move(flags);
    lo_ = lo;
    dims_ = dims;
    return true;
  }

  std::array<int, 3> lo_{}, dims_{};
  std::vector<std::uint8_t> flags_;
  std::size_t count_ = 0;
};

namespace {

// The parts of the segment a -> b (parameter t in [0, 1]) that cross cells not known to be
// saturated, found by a traversal of the cell grid (Amanatides and Woo) in key units, each widened
// by one voxel on both sides (so that the voxel traversal restarted there finds every voxel the
// whole ray crosses in those cells) and merged; a part that reaches an end of the segment keeps
// that end exactly.
template <class Cells>  // Mapper::SaturatedCells, private to the Mapper
void unsaturatedRuns(const Cells& cells, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                     double inv_res, std::vector<std::pair<float, float>>& runs) {
  runs.clear();
  constexpr double kKeyOffset = 32768.0;
  std::array<double, 3> p{}, dir{}, t_max{}, t_delta{};
  std::array<int, 3> cell{}, last{}, step{};
  double length = 0.0;
  int steps_left = 4;
  for (int k = 0; k < 3; ++k) {
    p[k] = static_cast<double>(a[k]) * inv_res + kKeyOffset;
    const double q = static_cast<double>(b[k]) * inv_res + kKeyOffset;
    dir[k] = q - p[k];
    length += dir[k] * dir[k];
    cell[k] = static_cast<int>(std::floor(p[k] / kCellVoxels));
    last[k] = static_cast<int>(std::floor(q / kCellVoxels));
    steps_left += std::abs(last[k] - cell[k]);
    if (dir[k] > 0.0) {
      step[k] = 1;
      t_max[k] = ((cell[k] + 1) * kCellVoxels - p[k]) / dir[k];
      t_delta[k] = kCellVoxels / dir[k];
    } else if (dir[k] < 0.0) {
      step[k] = -1;
      t_max[k] = (cell[k] * kCellVoxels - p[k]) / dir[k];
      t_delta[k] = -kCellVoxels / dir[k];
    } else {
      step[k] = 0;
      t_max[k] = t_delta[k] = std::numeric_limits<double>::infinity();
    }
  }
  length = std::sqrt(length);
  if (!(length > 0.0)) return;
  const double pad = 1.0 / length;  // one voxel, in t
  auto push = [&](double t0, double t1) {
    const float f0 = t0 <= 0.0 ? 0.0f : static_cast<float>(t0);
    const float f1 = t1 >= 1.0 ? 1.0f : static_cast<float>(t1);
    if (!runs.empty() && f0 <= runs.back().second) {
      runs.back().second = std::max(runs.back().second, f1);
    } else {
      runs.emplace_back(f0, f1);
    }
  };
  double t = 0.0, start = 0.0;
  bool open = false;
  while (true) {
    const bool saturated = cells.test(cell[0], cell[1], cell[2]);
    if (!saturated && !open) {
      open = true;
      start = t;
    } else if (saturated && open) {
      open = false;
      push(start - pad, t + pad);
    }
    const int dim =
        t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    if (t_max[dim] >= 1.0 || cell == last || --steps_left <= 0) break;
    t = t_max[dim];
    cell[dim] += step[dim];
    t_max[dim] += t_delta[dim];
  }
  if (open) push(start - pad, 1.0);
}

}  // namespace

void MapperOptions::validate(const std::string& where) const {
  if (!std::isfinite(resolution_m) || resolution_m <= 0.0) {
    throw InputError(where, "map.resolution_m", std::to_string(resolution_m), "must be positive");
  }
  if (!std::isfinite(max_clear_range_m) || max_clear_range_m <= 0.0) {
    throw InputError(where, "map.max_clear_range_m", std::to_string(max_clear_range_m),
                     "must be positive");
  }
  if (!std::isfinite(max_range_m) || max_range_m < 0.0) {
    throw InputError(where, "map.max_range_m", std::to_string(max_range_m),
                     "must be >= 0 (0: no cap)");
  }
  if (!std::isfinite(end_margin_m)) {
    throw InputError(where, "map.end_margin_m", std::to_string(end_margin_m), "must be finite");
  }
  if (clear_region &&
      (clear_region->isEmpty() || clear_region->min().hasNaN() || clear_region->max().hasNaN())) {
    throw InputError(where, "map.clear_region", "", "must be a non-empty box");
  }
  if (protect_voxels < 0 || protect_voxels > 4) {
    throw InputError(where, "map.protect_voxels", std::to_string(protect_voxels),
                     "must be in [0, 4]");
  }
}

Mapper::Mapper(MapperOptions options) : options_(options) {
  options_.validate();
  tree_ = std::make_unique<MapTree>(options_.resolution_m);
  saturated_ = std::make_unique<SaturatedCells>();
}

Mapper::~Mapper() = default;

const octomap::OcTree& Mapper::tree() const { return *tree_; }

void Mapper::save(const std::string& bt_path) const {
  writeFileAtomically(bt_path, [&](std::ostream& out) {
    if (!tree_->writeBinaryConst(out)) throw OutputError(bt_path, "cannot write the OctoMap file");
  });
}

std::size_t Mapper::markOccupied(const Eigen::Vector3d& centre, double radius_m) {
  if (!centre.allFinite() || !std::isfinite(radius_m) || radius_m < 0.0) return 0;
  const double h = options_.resolution_m;
  const int n = static_cast<int>(std::ceil(radius_m / h)) + 1;
  const octomap::OcTreeKey c = tree_->coordToKey(centre.x(), centre.y(), centre.z());
  std::size_t updated = 0;
  const std::uint64_t stamp = ++inserts_;  // one more map update, for blocksUpdatedSince
  for (int dz = -n; dz <= n; ++dz) {
    for (int dy = -n; dy <= n; ++dy) {
      for (int dx = -n; dx <= n; ++dx) {
        const octomap::OcTreeKey k(static_cast<octomap::key_type>(c[0] + dx),
                                   static_cast<octomap::key_type>(c[1] + dy),
                                   static_cast<octomap::key_type>(c[2] + dz));
        const octomap::point3d p = tree_->keyToCoord(k);
        const Eigen::Vector3d q(p.x(), p.y(), p.z());
        if ((q - centre).norm() > radius_m) continue;
        // Set to the upper clamp: occupied even where earlier sweeps had cleared the voxel.
        tree_->setNodeValue(k, tree_->getClampingThresMaxLog());
        block_stamps_[morton(k) >> 12] = stamp;
        saturated_->set(k[0] >> kCellBits, k[1] >> kCellBits, k[2] >> kCellBits, false);
        ++updated;
      }
    }
  }
  return updated;
}

namespace {

// The phases of Mapper::insert, in order.

// End voxel of every return (kNoKey: no return, or a return outside the key range; kFarKey: a
// return beyond max_range_m, when it is positive).
std::vector<std::uint64_t> endKeys(const Sweep& sweep, const octomap::OcTree& tree,
                                   double max_range_m, int threads) {
  const std::size_t n = sweep.rays();
  std::vector<std::uint64_t> end_key(n, kNoKey);
  const float max_range = static_cast<float>(max_range_m);
  parallelFor(threads, n, 2048, [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      if (!sweep.hasReturn(i)) continue;
      const Eigen::Vector3f p = sweep.point(i);
      if (max_range > 0.0f && (p - sweep.origin(i)).norm() > max_range) {
        end_key[i] = kFarKey;
        continue;
      }
      octomap::OcTreeKey k;
      if (tree.coordToKeyChecked(octomap::point3d(p.x(), p.y(), p.z()), k)) end_key[i] = morton(k);
    }
  });
  return end_key;
}

// Hits, sorted and distinct; and the rays that clear free space: every ray without a return,
// and every return (or, with discretize, the first return of each end voxel).
struct RaySplit {
  std::vector<std::uint64_t> hits;
  std::vector<std::uint32_t> casts;
};

RaySplit splitRays(const Sweep& sweep, const std::vector<std::uint64_t>& end_key, bool discretize) {
  const std::size_t n = sweep.rays();
  RaySplit split;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> by_key;
  by_key.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (end_key[i] == kFarKey) {
      split.casts.push_back(static_cast<std::uint32_t>(i));
    } else if (end_key[i] != kNoKey) {
      by_key.emplace_back(end_key[i], static_cast<std::uint32_t>(i));
    } else if (!sweep.hasReturn(i)) {
      split.casts.push_back(static_cast<std::uint32_t>(i));
    }
  }
  tbb::parallel_sort(by_key.begin(), by_key.end());  // pairs are distinct: one order only
  for (std::size_t j = 0; j < by_key.size(); ++j) {
    const bool first = j == 0 || by_key[j].first != by_key[j - 1].first;
    if (first) split.hits.push_back(by_key[j].first);
    if (first || !discretize) split.casts.push_back(by_key[j].second);
  }
  return split;
}

// Free blocks of every thread, merged by OR in ascending block order.
FreeBlocks mergeBlocks(const tbb::enumerable_thread_specific<BlockSet>& locals) {
  std::vector<std::pair<std::uint64_t, const Block*>> parts;
  for (const BlockSet& local : locals) {
    for (std::size_t b = 0; b < local.keys.size(); ++b)
      parts.emplace_back(local.keys[b], &local.blocks[b]);
  }
  std::sort(parts.begin(), parts.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  FreeBlocks merged;
  for (const auto& [key, block] : parts) {
    if (merged.keys.empty() || merged.keys.back() != key) {
      merged.keys.push_back(key);
      merged.blocks.push_back(*block);
    } else {
      for (int w = 0; w < 64; ++w) merged.blocks.back().bits[w] |= block->bits[w];
    }
  }
  return merged;
}

// The voxels of the segment [origin, end], as octomap's OcTree::computeRayKeys lists them (the
// same 3-D DDA of Amanatides and Woo, the same float and double arithmetic step by step, so the
// same keys), handed to `f` one by one instead of stored. False when an end is outside the tree.
template <class F>
bool forEachRayKey(const octomap::OcTree& tree, const octomap::point3d& origin,
                   const octomap::point3d& end, F&& f) {
  octomap::OcTreeKey key_origin, key_end;
  if (!tree.coordToKeyChecked(origin, key_origin) || !tree.coordToKeyChecked(end, key_end)) {
    return false;
  }
  if (key_origin == key_end) return true;
  f(key_origin);
  octomap::point3d direction = end - origin;
  const float length = static_cast<float>(direction.norm());
  direction /= length;
  const double resolution = tree.getResolution();
  int step[3];
  double t_max[3];
  double t_delta[3];
  octomap::OcTreeKey current = key_origin;
  for (unsigned i = 0; i < 3; ++i) {
    step[i] = direction(i) > 0.0 ? 1 : direction(i) < 0.0 ? -1 : 0;
    if (step[i] != 0) {
      double border = tree.keyToCoord(current[i]);
      border += static_cast<float>(step[i] * resolution * 0.5);
      t_max[i] = (border - origin(i)) / direction(i);
      t_delta[i] = resolution / std::fabs(direction(i));
    } else {
      t_max[i] = std::numeric_limits<double>::max();
      t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  while (true) {
    unsigned dim = 0;
    if (t_max[0] < t_max[1]) {
      dim = t_max[0] < t_max[2] ? 0 : 2;
    } else {
      dim = t_max[1] < t_max[2] ? 1 : 2;
    }
    current[dim] = static_cast<octomap::key_type>(current[dim] + step[dim]);
    t_max[dim] += t_delta[dim];
    if (current == key_end) break;
    // Past the end without meeting its voxel (rounding): stop, as octomap does.
    if (std::min(std::min(t_max[0], t_max[1]), t_max[2]) > length) break;
    f(current);
  }
  return true;
}

// Casts the rays that clear free space, in parallel: each from its origin to the margin before
// its end voxel (a ray without a return: to max_clear_range_m; a return beyond max_range_m: to
// max_range_m), clipped to the region shrunk by half a voxel, not through the cells of `skip`
// (null: none) wholly at the free clamp.
template <class Cells>  // Mapper::SaturatedCells, private to the Mapper
FreeBlocks castFreeRays(const Sweep& sweep, const octomap::OcTree& tree,
                        const MapperOptions& options, const std::vector<std::uint64_t>& end_key,
                        const std::vector<std::uint32_t>& casts, const Cells* skip) {
  const double margin = options.end_margin_m < 0.0 ? options.resolution_m : options.end_margin_m;
  const bool clip = options.clear_region.has_value();
  Eigen::Vector3f clip_lo = Eigen::Vector3f::Zero(), clip_hi = Eigen::Vector3f::Zero();
  if (clip) {
    const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5 * options.resolution_m);
    clip_lo = (options.clear_region->min().cwiseMax(-1e30) + half).cast<float>();
    clip_hi = (options.clear_region->max().cwiseMin(1e30) - half).cast<float>();
  }
  const double inv_res = 1.0 / options.resolution_m;
  const double clear_range_m = options.max_range_m > 0.0
                                   ? std::min(options.max_clear_range_m, options.max_range_m)
                                   : options.max_clear_range_m;

  tbb::enumerable_thread_specific<BlockSet> locals;
  parallelFor(options.threads, casts.size(), 256, [&](const tbb::blocked_range<std::size_t>& r) {
    BlockSet& local = locals.local();
    std::vector<std::pair<float, float>> runs;
    for (std::size_t c = r.begin(); c != r.end(); ++c) {
      const std::size_t i = casts[c];
      const Eigen::Vector3f& o = sweep.origin(i);
      Eigen::Vector3f e;
      if (end_key[i] == kFarKey) {
        e = o + static_cast<float>(options.max_range_m) * sweep.directions[i];
      } else if (end_key[i] == kNoKey) {
        e = o + static_cast<float>(clear_range_m) * sweep.directions[i];
      } else {
        Eigen::Vector3f target = sweep.point(i);
        if (options.discretize) {
          const octomap::point3d centre = tree.keyToCoord(unmorton(end_key[i]));
          target = Eigen::Vector3f(centre.x(), centre.y(), centre.z());
        }
        const Eigen::Vector3f ray = target - o;
        const float length = ray.norm();
        const float clear_to = length - static_cast<float>(margin);
        if (clear_to <= 0.0f) continue;
        e = o + (clear_to / length) * ray;
      }
      Eigen::Vector3f from = o;
      if (clip && !clipToBox(from, e, clip_lo, clip_hi)) continue;
      if (skip != nullptr) {
        unsaturatedRuns(*skip, from, e, inv_res, runs);
        if (runs.empty()) continue;
      }
      if (skip == nullptr ||
          (runs.size() == 1 && runs[0].first == 0.0f && runs[0].second == 1.0f)) {
        (void)forEachRayKey(tree, octomap::point3d(from.x(), from.y(), from.z()),
                            octomap::point3d(e.x(), e.y(), e.z()),
                            [&](const octomap::OcTreeKey& k) { local.set(morton(k)); });
        continue;
      }
      // The ray crosses saturated cells: trace only the parts between them, and drop the voxels
      // of the widening that fall in a saturated cell.
      const Eigen::Vector3f span = e - from;
      for (const auto& [t0, t1] : runs) {
        const Eigen::Vector3f a = t0 == 0.0f ? from : Eigen::Vector3f(from + t0 * span);
        const Eigen::Vector3f b = t1 == 1.0f ? e : Eigen::Vector3f(from + t1 * span);
        (void)forEachRayKey(
            tree, octomap::point3d(a.x(), a.y(), a.z()), octomap::point3d(b.x(), b.y(), b.z()),
            [&](const octomap::OcTreeKey& k) {
              if (!skip->test(k[0] >> kCellBits, k[1] >> kCellBits, k[2] >> kCellBits)) {
                local.set(morton(k));
              }
            });
      }
    }
  });
  return mergeBlocks(locals);
}

// A hit voxel is never a miss; with protect_voxels = p, neither are its neighbours within p. The
// hits are split among the threads; a bit is cleared with an atomic AND, so the result does not
// depend on which thread clears it.
void guardHits(FreeBlocks& free, const std::vector<std::uint64_t>& hits, int p, int threads) {
  parallelFor(threads, hits.size(), 1024, [&](const tbb::blocked_range<std::size_t>& r) {
    std::uint64_t cached_key = kNoKey;
    Block* cached = nullptr;
    const auto clear = [](Block& block, std::uint64_t local) {
      std::uint64_t& word = block.bits[local >> 6];
      const std::uint64_t bit = 1ull << (local & 63);
      if ((std::atomic_ref<std::uint64_t>(word).load(std::memory_order_relaxed) & bit) != 0) {
        std::atomic_ref<std::uint64_t>(word).fetch_and(~bit, std::memory_order_relaxed);
      }
    };
    for (std::size_t j = r.begin(); j != r.end(); ++j) {
      const octomap::OcTreeKey k = unmorton(hits[j]);
      const int lx = k[0] & 15, ly = k[1] & 15, lz = k[2] & 15;
      if (std::min({lx, ly, lz}) >= p && std::max({lx, ly, lz}) <= 15 - p) {
        // The neighbourhood lies in the hit's own block: one look-up, local Morton codes.
        if ((hits[j] >> 12) != cached_key) {
          cached_key = hits[j] >> 12;
          cached = free.find(cached_key);
        }
        if (cached == nullptr) continue;
        for (int dz = -p; dz <= p; ++dz) {
          for (int dy = -p; dy <= p; ++dy) {
            for (int dx = -p; dx <= p; ++dx) {
              clear(*cached, kMorton.spread[lx + dx] | (kMorton.spread[ly + dy] << 1) |
                                 (kMorton.spread[lz + dz] << 2));
            }
          }
        }
        continue;
      }
      for (int dz = -p; dz <= p; ++dz) {
        for (int dy = -p; dy <= p; ++dy) {
          for (int dx = -p; dx <= p; ++dx) {
            const octomap::OcTreeKey n(static_cast<std::uint16_t>(k[0] + dx),
                                       static_cast<std::uint16_t>(k[1] + dy),
                                       static_cast<std::uint16_t>(k[2] + dz));
            const std::uint64_t nm = morton(n);
            if ((nm >> 12) != cached_key) {
              cached_key = nm >> 12;
              cached = free.find(cached_key);
            }
            if (cached != nullptr) clear(*cached, nm & 0xFFF);
          }
        }
      }
    }
  });
}

// The blocks an insert updates (a superset: some of the misses' blocks lost all their misses to
// guardHits).
std::vector<std::uint64_t> touchedBlocks(const FreeBlocks& free,
                                         const std::vector<std::uint64_t>& hits) {
  std::vector<std::uint64_t> touched = free.keys;
  for (std::size_t j = 0; j < hits.size(); ++j) {
    if (j == 0 || (hits[j] >> 12) != (hits[j - 1] >> 12)) touched.push_back(hits[j] >> 12);
  }
  return touched;
}

// Records which cells of the touched blocks are now wholly at the free clamp.
template <class Cells>  // Mapper::SaturatedCells
void markSaturated(const octomap::OcTree& tree, Cells& saturated,
                   const std::vector<std::uint64_t>& touched) {
  const float lo = tree.getClampingThresMinLog();
  constexpr int kCellDepth = 16 - kCellBits;
  // Walks the block's subtree down to the cells: a missing node is unknown space, a leaf above
  // the cells' depth holds all the cells under it.
  auto mark = [&](auto&& self, const octomap::OcTreeNode* node, int depth,
                  const octomap::OcTreeKey& first) -> void {
    const bool leaf = node == nullptr || !tree.nodeHasChildren(node);
    if (leaf || depth == kCellDepth) {
      const bool is_saturated = node != nullptr && leaf && node->getLogOdds() <= lo;
      const int n = 1 << (kCellDepth - depth);  // cells per side under this node
      for (int z = 0; z < n; ++z) {
        for (int y = 0; y < n; ++y) {
          for (int x = 0; x < n; ++x) {
            saturated.set((first[0] >> kCellBits) + x, (first[1] >> kCellBits) + y,
                          (first[2] >> kCellBits) + z, is_saturated);
          }
        }
      }
      return;
    }
    const int half = 1 << (15 - depth);  // voxels per side of a child
    for (unsigned c = 0; c < 8; ++c) {
      const octomap::OcTreeKey k(static_cast<std::uint16_t>(first[0] + ((c & 1u) ? half : 0)),
                                 static_cast<std::uint16_t>(first[1] + ((c & 2u) ? half : 0)),
                                 static_cast<std::uint16_t>(first[2] + ((c & 4u) ? half : 0)));
      self(self, tree.nodeChildExists(node, c) ? tree.getNodeChild(node, c) : nullptr, depth + 1,
           k);
    }
  };
  for (const std::uint64_t key : touched) {
    const octomap::OcTreeKey first = unmorton(key << 12);
    const octomap::OcTreeNode* node = tree.search(first, 12);
    // search() stops at a leaf above depth 12: that leaf holds the whole block.
    mark(mark, node, 12, first);
  }
}

}  // namespace

InsertStats Mapper::insert(const Sweep& sweep) {
  const std::uint64_t stamp = ++inserts_;
  InsertStats stats;
  stats.rays = sweep.rays();
  const std::vector<std::uint64_t> end_key =
      endKeys(sweep, *tree_, options_.max_range_m, options_.threads);
  const RaySplit split = splitRays(sweep, end_key, options_.discretize);
  // Cells wholly at the free clamp, skipped by the rays (read only while the rays are cast).
  const SaturatedCells* skip =
      options_.skip_saturated && !saturated_->empty() ? saturated_.get() : nullptr;
  FreeBlocks free_blocks = castFreeRays(sweep, *tree_, options_, end_key, split.casts, skip);
  guardHits(free_blocks, split.hits, options_.protect_voxels, options_.threads);
  const std::vector<std::uint64_t> touched = touchedBlocks(free_blocks, split.hits);
  for (const std::uint64_t key : touched) block_stamps_[key] = stamp;
  orderedPass(*static_cast<MapTree*>(tree_.get()), free_blocks, split.hits, options_.threads,
              stats);
  if (options_.skip_saturated) markSaturated(*tree_, *saturated_, touched);
  return stats;
}

std::vector<octomap::OcTreeKey> Mapper::blocksUpdatedSince(std::uint64_t inserts) const {
  std::vector<octomap::OcTreeKey> out;
  for (const auto& [block, stamp] : block_stamps_) {
    if (stamp > inserts) out.push_back(unmorton(block << 12));
  }
  std::sort(out.begin(), out.end(), [](const octomap::OcTreeKey& a, const octomap::OcTreeKey& b) {
    return std::tie(a[2], a[1], a[0]) < std::tie(b[2], b[1], b[0]);
  });
  return out;
}

MapVolumes mapVolumes(const octomap::OcTree& tree) {
  MapVolumes v;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const double s = it.getSize();
    if (tree.isNodeOccupied(*it)) {
      v.occupied_m3 += s * s * s;
    } else {
      v.free_m3 += s * s * s;
    }
  }
  return v;
}

}  // namespace rope::sim
