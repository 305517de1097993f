#include "free_space_grid.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <random>

namespace rope::sim::detail {
namespace {

using V3 = Eigen::Vector3d;

// Whether the triangle abc meets the axis-aligned box of the given centre and half sizes: the
// separating-axis test of Akenine-Moller (JGT 2001): the box's three axes, the triangle's normal
// and the nine cross products of edges and axes.
bool triangleMeetsBox(const V3& centre, const V3& half, V3 a, V3 b, V3 c) {
  a -= centre;
  b -= centre;
  c -= centre;
  const V3 e[3] = {b - a, c - b, a - c};
  const V3 v[3] = {a, b, c};
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      // axis = unit_k x e_i
      V3 axis = V3::Zero();
      axis[(k + 1) % 3] = -e[i][(k + 2) % 3];
      axis[(k + 2) % 3] = e[i][(k + 1) % 3];
      const double p0 = axis.dot(v[0]);
      const double p1 = axis.dot(v[1]);
      const double p2 = axis.dot(v[2]);
      const double r = half.cwiseProduct(axis.cwiseAbs()).sum();
      if (std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r) return false;
    }
  }
  for (int k = 0; k < 3; ++k) {
    if (std::min({a[k], b[k], c[k]}) > half[k] || std::max({a[k], b[k], c[k]}) < -half[k]) {
      return false;
    }
  }
  const V3 n = e[0].cross(e[1]);
  const double d = n.dot(a);
  const double r = half.cwiseProduct(n.cwiseAbs()).sum();
  return std::abs(d) <= r;
}

constexpr std::uint64_t kWhole = std::uint64_t{1} << 63;

std::uint64_t packVoxel(long x, long y, long z) {
  return static_cast<std::uint64_t>(x) | (static_cast<std::uint64_t>(y) << 21) |
         (static_cast<std::uint64_t>(z) << 42);
}

}  // namespace

FreeSpaceGrid::FreeSpaceGrid(const TriangleMesh& mesh, const Eigen::AlignedBox3d& box,
                             const FastWindingNumber& winding, const Options& options)
    : box_(box) {
  // The resolution: the finest that fits the block cap.
  h_ = options.resolution_m;
  const V3 size = box_.sizes().cwiseMax(V3::Constant(1e-9));
  auto blocksAt = [&](double h) {
    double n = 1.0;
    for (int k = 0; k < 3; ++k) n *= std::ceil(std::ceil(size[k] / h) / kB);
    return n;
  };
  while (blocksAt(h_) > static_cast<double>(options.max_blocks)) h_ *= 1.25;
  for (int k = 0; k < 3; ++k) {
    nv_[k] = std::max(1L, static_cast<long>(std::ceil(size[k] / h_)));
    nb_[k] = (nv_[k] + kB - 1) / kB;
  }
  const std::size_t blocks = static_cast<std::size_t>(nb_[0] * nb_[1] * nb_[2]);
  block_state_.assign(blocks, 0);
  block_mixed_.assign(blocks, -1);
  const V3 lo = box_.min();
  const double bh = kB * h_;

  // Which blocks and voxels the surface touches. Triangles wholly outside the box are skipped.
  const auto& tris = mesh.triangles;
  auto corners = [&](std::size_t i, V3& a, V3& b, V3& c) {
    a = mesh.vertices[tris[i][0]].cast<double>();
    b = mesh.vertices[tris[i][1]].cast<double>();
    c = mesh.vertices[tris[i][2]].cast<double>();
  };
  auto rangeOf = [&](const V3& a, const V3& b, const V3& c, double cell, long count, int k,
                     long& first, long& last) {
    const double mn = std::min({a[k], b[k], c[k]}) - lo[k];
    const double mx = std::max({a[k], b[k], c[k]}) - lo[k];
    first = std::max(0L, static_cast<long>(std::floor(mn / cell - 1e-6)));
    last = std::min(count - 1, static_cast<long>(std::floor(mx / cell + 1e-6)));
  };
  for (std::size_t i = 0; i < tris.size(); ++i) {
    V3 a, b, c;
    corners(i, a, b, c);
    std::array<long, 3> f{}, l{};
    bool empty = false;
    for (int k = 0; k < 3; ++k) {
      rangeOf(a, b, c, bh, nb_[k], k, f[k], l[k]);
      empty = empty || f[k] > l[k];
    }
    if (empty) continue;
    const V3 half = V3::Constant(0.5 * bh * (1.0 + 1e-6));
    for (long z = f[2]; z <= l[2]; ++z) {
      for (long y = f[1]; y <= l[1]; ++y) {
        for (long x = f[0]; x <= l[0]; ++x) {
          const std::size_t bi = blockIndex(x, y, z);
          if (block_state_[bi] == kMixed) continue;
          const V3 centre = lo + bh * V3(x + 0.5, y + 0.5, z + 0.5);
          if (triangleMeetsBox(centre, half, a, b, c)) block_state_[bi] = kMixed;
        }
      }
    }
  }
  constexpr std::uint8_t kUnset = 0xFE;
  for (std::size_t bi = 0; bi < blocks; ++bi) {
    if (block_state_[bi] != kMixed) continue;
    block_mixed_[bi] = static_cast<std::int32_t>(mixed_.size());
    mixed_.emplace_back();
    mixed_.back().fill(kUnset);
  }
  stats_.surface_blocks = mixed_.size();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tris.size(), 256),
                    [&](const tbb::blocked_range<std::size_t>& r) {
    const V3 half = V3::Constant(0.5 * h_ * (1.0 + 1e-6));
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      V3 a, b, c;
      corners(i, a, b, c);
      std::array<long, 3> f{}, l{};
      bool empty = false;
      for (int k = 0; k < 3; ++k) {
        rangeOf(a, b, c, h_, nv_[k], k, f[k], l[k]);
        empty = empty || f[k] > l[k];
      }
      if (empty) continue;
      for (long z = f[2]; z <= l[2]; ++z) {
        for (long y = f[1]; y <= l[1]; ++y) {
          for (long x = f[0]; x <= l[0]; ++x) {
            const std::int32_t mi = block_mixed_[blockIndex(x / kB, y / kB, z / kB)];
            if (mi < 0) continue;
            const int local = static_cast<int>(((z % kB) * kB + (y % kB)) * kB + (x % kB));
            std::atomic_ref<std::uint8_t> cell(mixed_[static_cast<std::size_t>(mi)][local]);
            if (cell.load(std::memory_order_relaxed) == static_cast<std::uint8_t>(Cell::kSurface)) {
              continue;
            }
            const V3 centre = lo + h_ * V3(x + 0.5, y + 0.5, z + 0.5);
            if (triangleMeetsBox(centre, half, a, b, c)) {
              cell.store(static_cast<std::uint8_t>(Cell::kSurface), std::memory_order_relaxed);
            }
          }
        }
      }
    }
  });

  // Components of the voxels off the surface: a flood fill in which a block the surface misses
  // is one node. Labels are given in scan order, so the result does not depend on threads.
  std::vector<std::int32_t> block_label(blocks, -1);
  std::vector<std::array<std::int32_t, kBV>> mixed_label(mixed_.size());
  for (auto& m : mixed_label) m.fill(-1);
  struct Component {
    std::size_t voxels = 0;
    double front = 0.0;  // triangle area facing into it
    double back = 0.0;   // triangle area turning its back on it
    std::vector<V3> samples;
  };
  std::vector<Component> comps;
  std::vector<std::uint64_t> queue;
  constexpr std::size_t kSamples = 16;
  auto visit = [&](long x, long y, long z, std::int32_t id) {
    if (x < 0 || y < 0 || z < 0 || x >= nv_[0] || y >= nv_[1] || z >= nv_[2]) return;
    const std::size_t bi = blockIndex(x / kB, y / kB, z / kB);
    const std::int32_t mi = block_mixed_[bi];
    if (mi < 0) {
      if (block_label[bi] >= 0) return;
      block_label[bi] = id;
      queue.push_back(kWhole | bi);
      return;
    }
    const int local = static_cast<int>(((z % kB) * kB + (y % kB)) * kB + (x % kB));
    if (mixed_[static_cast<std::size_t>(mi)][local] == static_cast<std::uint8_t>(Cell::kSurface)) {
      return;
    }
    std::int32_t& label = mixed_label[static_cast<std::size_t>(mi)][local];
    if (label >= 0) return;
    label = id;
    queue.push_back(packVoxel(x, y, z));
  };
  auto flood = [&](long x0, long y0, long z0) {
    const auto id = static_cast<std::int32_t>(comps.size());
    comps.emplace_back();
    Component& comp = comps.back();
    std::mt19937_64 rng(0x9E3779B97F4A7C15ULL ^ static_cast<std::uint64_t>(id));
    std::size_t popped = 0;
    queue.clear();
    visit(x0, y0, z0, id);
    while (!queue.empty()) {
      const std::uint64_t node = queue.back();
      queue.pop_back();
      V3 centre;
      if (node & kWhole) {
        const std::size_t bi = node & ~kWhole;
        const long bx = static_cast<long>(bi % static_cast<std::size_t>(nb_[0]));
        const long by = static_cast<long>((bi / static_cast<std::size_t>(nb_[0])) %
                                          static_cast<std::size_t>(nb_[1]));
        const long bz = static_cast<long>(bi / static_cast<std::size_t>(nb_[0] * nb_[1]));
        // Voxels of a block at the grid's far end may lie past it: count the ones inside.
        const long cx = std::min<long>(kB, nv_[0] - bx * kB);
        const long cy = std::min<long>(kB, nv_[1] - by * kB);
        const long cz = std::min<long>(kB, nv_[2] - bz * kB);
        comp.voxels += static_cast<std::size_t>(cx * cy * cz);
        centre = lo + bh * V3(bx + 0.5, by + 0.5, bz + 0.5);
        // The six faces: a neighbour block the surface misses takes one visit, a mixed one a
        // visit of each voxel just across the face.
        const long base[3] = {bx * kB, by * kB, bz * kB};
        const long nbk[3] = {bx, by, bz};
        for (int axis = 0; axis < 3; ++axis) {
          for (int side = -1; side <= 1; side += 2) {
            long nbc[3] = {nbk[0], nbk[1], nbk[2]};
            nbc[axis] += side;
            if (nbc[axis] < 0 || nbc[axis] >= nb_[axis]) continue;
            const long across = side < 0 ? base[axis] - 1 : base[axis] + kB;
            if (block_mixed_[blockIndex(nbc[0], nbc[1], nbc[2])] < 0) {
              long q[3] = {base[0], base[1], base[2]};
              q[axis] = across;
              visit(q[0], q[1], q[2], id);
              continue;
            }
            const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
            for (long u = 0; u < kB; ++u) {
              for (long w = 0; w < kB; ++w) {
                long q[3];
                q[axis] = across;
                q[ua] = base[ua] + u;
                q[va] = base[va] + w;
                visit(q[0], q[1], q[2], id);
              }
            }
          }
        }
      } else {
        const long x = static_cast<long>(node & 0x1FFFFF);
        const long y = static_cast<long>((node >> 21) & 0x1FFFFF);
        const long z = static_cast<long>((node >> 42) & 0x1FFFFF);
        comp.voxels += 1;
        centre = lo + h_ * V3(x + 0.5, y + 0.5, z + 0.5);
        visit(x - 1, y, z, id);
        visit(x + 1, y, z, id);
        visit(x, y - 1, z, id);
        visit(x, y + 1, z, id);
        visit(x, y, z - 1, id);
        visit(x, y, z + 1, id);
      }
      // Reservoir sample of the component's nodes, for the winding number.
      if (comp.samples.size() < kSamples) {
        comp.samples.push_back(centre);
      } else {
        const std::size_t j = rng() % (popped + 1);
        if (j < kSamples) comp.samples[j] = centre;
      }
      ++popped;
    }
  };
  for (long bz = 0; bz < nb_[2]; ++bz) {
    for (long by = 0; by < nb_[1]; ++by) {
      for (long bx = 0; bx < nb_[0]; ++bx) {
        const std::size_t bi = blockIndex(bx, by, bz);
        const std::int32_t mi = block_mixed_[bi];
        if (mi < 0) {
          if (block_label[bi] < 0) flood(bx * kB, by * kB, bz * kB);
          continue;
        }
        for (int local = 0; local < kBV; ++local) {
          const long x = bx * kB + local % kB;
          const long y = by * kB + (local / kB) % kB;
          const long z = bz * kB + local / (kB * kB);
          if (x >= nv_[0] || y >= nv_[1] || z >= nv_[2]) continue;
          if (mixed_[static_cast<std::size_t>(mi)][local] ==
              static_cast<std::uint8_t>(Cell::kSurface)) {
            continue;
          }
          if (mixed_label[static_cast<std::size_t>(mi)][local] < 0) flood(x, y, z);
        }
      }
    }
  }

  // The label at p, or -1 on the surface band or out of the grid.
  auto labelAt = [&](const V3& p) -> std::int32_t {
    const V3 q = (p - lo) / h_;
    if (!q.allFinite()) return -1;
    const long x = static_cast<long>(std::floor(q.x()));
    const long y = static_cast<long>(std::floor(q.y()));
    const long z = static_cast<long>(std::floor(q.z()));
    if (x < 0 || y < 0 || z < 0 || x >= nv_[0] || y >= nv_[1] || z >= nv_[2]) return -1;
    const std::size_t bi = blockIndex(x / kB, y / kB, z / kB);
    const std::int32_t mi = block_mixed_[bi];
    if (mi < 0) return block_label[bi];
    return mixed_label[static_cast<std::size_t>(mi)][((z % kB) * kB + (y % kB)) * kB + (x % kB)];
  };
  // Votes: each triangle, from its centroid, for the component just in front of it and against
  // the one just behind it (the first voxel off the surface band along its normal).
  for (std::size_t i = 0; i < tris.size(); ++i) {
    V3 a, b, c;
    corners(i, a, b, c);
    V3 n = (b - a).cross(c - a);
    const double twice = n.norm();
    if (!(twice > 0.0)) continue;
    n /= twice;
    const V3 g = (a + b + c) / 3.0;
    for (int side = 0; side < 2; ++side) {
      const double s = side == 0 ? 1.0 : -1.0;
      for (int k = 1; k <= 4; ++k) {
        const std::int32_t id = labelAt(g + s * k * h_ * n);
        if (id < 0) continue;
        (side == 0 ? comps[id].front : comps[id].back) += 0.5 * twice;
        break;
      }
    }
  }

  // Classification (file comment). Pockets smaller than a UAV could ever fill, sealed off inside
  // the surface band, count as free, so that a ray passing one before it meets the wall is not cut.
  constexpr std::size_t kPocketVoxels = 64;
  // A component is called free or rock only when the surfaces round it nearly all face one way:
  // a cavity open to the rock through an opening sees fronts and backs both, and goes to the
  // winding number, as does one bounded by a mesh too noisy to say.
  constexpr double kOneSided = 0.02;
  std::vector<Cell> cls(comps.size(), Cell::kRock);
  stats_.components = comps.size();
  const double voxel_m3 = h_ * h_ * h_;
  for (std::size_t id = 0; id < comps.size(); ++id) {
    const Component& comp = comps[id];
    Cell c = Cell::kRock;
    if (comp.voxels < kPocketVoxels) {
      c = Cell::kFree;
    } else {
      double w = 0.0;
      for (const V3& p : comp.samples) w += std::abs(winding(p));
      w /= static_cast<double>(std::max<std::size_t>(1, comp.samples.size()));
      if (options.encloses_rock) {
        c = w < 0.5 ? Cell::kFree : Cell::kRock;
      } else if (comp.back <= kOneSided * (comp.front + comp.back) && comp.front > 0.0) {
        c = w >= 0.05 ? Cell::kFree : Cell::kRock;  // faced, and wrapped at least a little
      } else if (comp.front <= kOneSided * (comp.front + comp.back) && comp.back > 0.0) {
        c = w > 0.5 ? Cell::kFree : Cell::kRock;    // an inside-out cavity is still wrapped
      } else {
        c = Cell::kLeaky;
      }
    }
    cls[id] = c;
    const double vol = static_cast<double>(comp.voxels) * voxel_m3;
    if (c == Cell::kFree) {
      ++stats_.free_components;
      stats_.free_volume_m3 += vol;
    } else if (c == Cell::kRock) {
      ++stats_.rock_components;
    } else {
      ++stats_.leaky_components;
      stats_.leaky_volume_m3 += vol;
    }
  }
  for (std::size_t bi = 0; bi < blocks; ++bi) {
    const std::int32_t mi = block_mixed_[bi];
    if (mi < 0) {
      block_state_[bi] = static_cast<std::uint8_t>(cls[static_cast<std::size_t>(block_label[bi])]);
      continue;
    }
    auto& cells = mixed_[static_cast<std::size_t>(mi)];
    const auto& labels = mixed_label[static_cast<std::size_t>(mi)];
    for (int local = 0; local < kBV; ++local) {
      if (cells[local] == static_cast<std::uint8_t>(Cell::kSurface)) continue;
      cells[local] = labels[local] >= 0
                         ? static_cast<std::uint8_t>(cls[static_cast<std::size_t>(labels[local])])
                         : static_cast<std::uint8_t>(Cell::kRock);  // past the grid's far end
    }
  }

  // Chebyshev distance, in blocks, to the nearest block that is not wholly free (the grid's
  // outside counts as not free): two raster passes of the 3x3x3 mask.
  block_free_distance_.assign(blocks, 0);
  for (std::size_t bi = 0; bi < blocks; ++bi) {
    if (block_state_[bi] == static_cast<std::uint8_t>(Cell::kFree)) block_free_distance_[bi] = 255;
  }
  auto pass = [&](int dir) {
    const long z0 = dir > 0 ? 0 : nb_[2] - 1, z1 = dir > 0 ? nb_[2] : -1;
    const long y0 = dir > 0 ? 0 : nb_[1] - 1, y1 = dir > 0 ? nb_[1] : -1;
    const long x0 = dir > 0 ? 0 : nb_[0] - 1, x1 = dir > 0 ? nb_[0] : -1;
    for (long z = z0; z != z1; z += dir) {
      for (long y = y0; y != y1; y += dir) {
        for (long x = x0; x != x1; x += dir) {
          std::uint8_t& d = block_free_distance_[blockIndex(x, y, z)];
          if (d == 0) continue;
          int best = d;
          for (long dz = -1; dz <= 1; ++dz) {
            for (long dy = -1; dy <= 1; ++dy) {
              for (long dx = -1; dx <= 1; ++dx) {
                // The half of the mask already scanned in this pass's order.
                const long key = (dz * 3 + dy) * 3 + dx;
                if (dir > 0 ? key >= 0 : key <= 0) continue;
                const long nx = x + dx, ny = y + dy, nz = z + dz;
                if (nx < 0 || ny < 0 || nz < 0 || nx >= nb_[0] || ny >= nb_[1] || nz >= nb_[2]) {
                  best = std::min(best, 1);
                  continue;
                }
                best = std::min(best, block_free_distance_[blockIndex(nx, ny, nz)] + 1);
              }
            }
          }
          d = static_cast<std::uint8_t>(std::min(best, 255));
        }
      }
    }
  };
  pass(1);
  pass(-1);
}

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

void FreeSpaceGrid::neighbours(const V3& p, std::vector<std::pair<V3, Cell>>& out) const {
  out.clear();
  std::array<long, 3> v{};
  if (!voxelOf(p, v)) return;
  for (int ring = 1; ring <= 3; ++ring) {  // offsets with 1, 2, 3 non-zero coordinates
    for (long dz = -1; dz <= 1; ++dz) {
      for (long dy = -1; dy <= 1; ++dy) {
        for (long dx = -1; dx <= 1; ++dx) {
          if ((dx != 0) + (dy != 0) + (dz != 0) != ring) continue;
          const long x = v[0] + dx, y = v[1] + dy, z = v[2] + dz;
          if (x < 0 || y < 0 || z < 0 || x >= nv_[0] || y >= nv_[1] || z >= nv_[2]) continue;
          const Cell c = cellAt(x, y, z);
          if (c == Cell::kSurface) continue;
          out.emplace_back(box_.min() + h_ * V3(x + 0.5, y + 0.5, z + 0.5), c);
        }
      }
    }
  }
}

}  // namespace rope::sim::detail
