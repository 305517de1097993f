#include "rope/sim/map/planning_map.h"

#include "planning_map_internal.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

// The distance transform: each cluster of changed blocks, with the blocks in reach round it,
// turned into distances to the nearest blocked voxel, and stored.

namespace rope::sim {
namespace planning_map_detail {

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

}  // namespace planning_map_detail

using namespace planning_map_detail;  // NOLINT(google-build-using-namespace): the map's helpers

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
        s.d2[z + static_cast<std::size_t>(L) * (x + kC * y)] =
            s.line[y] <= cap_cells2_ ? s.line[y] : kFar;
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
              const float v =
                  d2 <= cap_cells2_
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
      distances_[s] =
          in.kind[i] == ConvertedCluster::Kind::kAllZero ? all_zero_->data() : all_cap_->data();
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

}  // namespace rope::sim
