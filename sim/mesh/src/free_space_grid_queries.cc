// FreeSpaceGrid's queries: the cell of a point, the block-skipping ray walk, neighbours.
#include "free_space_grid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace rope::sim::detail {

using V3 = Eigen::Vector3d;

bool FreeSpaceGrid::voxelOf(const V3& p, std::array<long, 3>& v) const {
  if (!p.allFinite() || !box_.contains(p)) return false;
  for (int k = 0; k < 3; ++k) {
    v[k] = std::clamp(static_cast<long>(std::floor((p[k] - box_.min()[k]) / h_)), 0L, nv_[k] - 1);
  }
  return true;
}

FreeSpaceGrid::Cell FreeSpaceGrid::cellAt(long x, long y, long z) const {
  const std::size_t bi = blockIndex(x / kB, y / kB, z / kB);
  const std::int32_t mi = block_mixed_[bi];
  if (mi < 0) return static_cast<Cell>(block_state_[bi]);
  return static_cast<Cell>(
      mixed_[static_cast<std::size_t>(mi)][((z % kB) * kB + (y % kB)) * kB + (x % kB)]);
}

FreeSpaceGrid::Cell FreeSpaceGrid::at(const V3& p) const {
  std::array<long, 3> v{};
  if (!voxelOf(p, v)) return Cell::kRock;
  return cellAt(v[0], v[1], v[2]);
}

FreeSpaceGrid::Walk FreeSpaceGrid::firstRockAlong(const V3& o, const V3& d, double end_m) const {
  Walk out;
  out.t = end_m;
  if (!(end_m > 0.0) || !o.allFinite() || !d.allFinite()) {
    out.t = 0.0;
    return out;
  }
  const V3 lo = box_.min();
  const double bh = kB * h_;
  const double eps = 1e-6 * h_;
  // The time to leave the cell [cell_lo, cell_lo + size] from p along d.
  auto exitTime = [&](const V3& p, const V3& cell_lo, double size) {
    double t = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      if (d[k] > 0.0) t = std::min(t, (cell_lo[k] + size - p[k]) / d[k]);
      if (d[k] < 0.0) t = std::min(t, (cell_lo[k] - p[k]) / d[k]);
    }
    return std::max(0.0, t);
  };
  double t = 0.0;
  // Where the walk entered the surface band it is in (-1: not in one). A ray that reaches rock
  // through the band crossed no triangle (it would have ended there): it left the free space
  // through a crack narrower than a voxel, at the band's entry at the latest.
  double band_entry = -1.0;
  const long max_steps = 4 * (nv_[0] + nv_[1] + nv_[2]) + 64;
  for (long step = 0; step < max_steps && t < end_m; ++step) {
    const V3 p = o + t * d;
    std::array<long, 3> v{};
    for (int k = 0; k < 3; ++k) {
      v[k] = std::clamp(static_cast<long>(std::floor((p[k] - lo[k]) / h_)), 0L, nv_[k] - 1);
    }
    const long bx = v[0] / kB, by = v[1] / kB, bz = v[2] / kB;
    const std::size_t bi = blockIndex(bx, by, bz);
    const std::uint8_t state = block_state_[bi];
    Cell cell;
    if (block_mixed_[bi] < 0) {
      cell = static_cast<Cell>(state);
      if (cell == Cell::kFree) {
        band_entry = -1.0;
        const int dist = block_free_distance_[bi];
        if (dist >= 2) {
          t += (dist - 1) * bh;
        } else {
          t += exitTime(p, lo + bh * V3(bx, by, bz), bh) + eps;
        }
        continue;
      }
    } else {
      cell = cellAt(v[0], v[1], v[2]);
      if (cell == Cell::kFree || cell == Cell::kSurface) {
        if (cell == Cell::kFree) {
          band_entry = -1.0;
        } else if (band_entry < 0.0) {
          band_entry = t;
        }
        t += exitTime(p, lo + h_ * V3(v[0], v[1], v[2]), h_) + eps;
        continue;
      }
    }
    out.t = std::max(0.0, (band_entry >= 0.0 ? band_entry : t) - 2.0 * eps);
    out.leaky = cell == Cell::kLeaky;
    return out;
  }
  return out;
}

void FreeSpaceGrid::neighbours(const V3& p, int ring, std::vector<std::pair<V3, Cell>>& out) const {
  out.clear();
  std::array<long, 3> v{};
  if (!voxelOf(p, v)) return;
  for (long dz = -ring; dz <= ring; ++dz) {
    for (long dy = -ring; dy <= ring; ++dy) {
      for (long dx = -ring; dx <= ring; ++dx) {
        if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != ring) continue;
        const long x = v[0] + dx, y = v[1] + dy, z = v[2] + dz;
        if (x < 0 || y < 0 || z < 0 || x >= nv_[0] || y >= nv_[1] || z >= nv_[2]) continue;
        const Cell c = cellAt(x, y, z);
        if (c == Cell::kSurface) continue;
        out.emplace_back(box_.min() + h_ * V3(x + 0.5, y + 0.5, z + 0.5), c);
      }
    }
  }
  std::stable_sort(out.begin(), out.end(), [&](const auto& a, const auto& b) {
    return (a.first - p).squaredNorm() < (b.first - p).squaredNorm();
  });
}

}  // namespace rope::sim::detail
